// `mrpp simulate`: one lifelong simulation run.
#include <fmt/format.h>

#include <iostream>
#include <optional>

#include "commands.hpp"
#include "map_loading.hpp"
#include "mrpp/core/error.hpp"
#include "mrpp/core/text.hpp"
#include "mrpp/io/files.hpp"
#include "mrpp/planning/planner.hpp"
#include "mrpp/sim/simulator.hpp"
#include "mrpp/viewer/replay.hpp"
#include "noise_options.hpp"
#include "validators.hpp"

namespace mrpp::cli {

namespace {

std::map<std::string, std::string> parse_params(const std::vector<std::string>& items) {
  std::map<std::string, std::string> out;
  for (const std::string& item : items) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0)
      throw ConfigError(fmt::format("--param {}: expected NAME=VALUE", text::quoted(item)));
    out[item.substr(0, eq)] = item.substr(eq + 1);
  }
  return out;
}

void print_metrics(std::FILE* to, const sim::SimulationResult& r, const sim::SimulationConfig& c) {
  const metrics::RunMetrics& m = r.metrics;
  int tmin = 0, tmax = 0;
  if (!m.tasks_per_robot.empty()) {
    tmin = *std::min_element(m.tasks_per_robot.begin(), m.tasks_per_robot.end());
    tmax = *std::max_element(m.tasks_per_robot.begin(), m.tasks_per_robot.end());
  }
  fmt::print(to, "planner              {}\n", r.planner);
  fmt::print(to, "map                  {}\n", text::one_line(c.map->name(), 200));
  fmt::print(to, "robots               {}\n", r.robots);
  fmt::print(to, "duration             {} s, seed {}\n", c.duration, c.seed);
  fmt::print(to, "throughput           {} tasks ({:.1f} per hour)\n", m.throughput,
             m.throughput * 3600.0 / c.duration);
  fmt::print(to, "POE task / avg       {:.3f} / {:.3f}\n", m.poe_task, m.poe_avg);
  fmt::print(to, "tasks per robot      {} to {}\n", tmin, tmax);
  fmt::print(to, "waiting share        {:.1f} %\n", 100.0 * m.waiting_share);
  // Stuck: no closer to the goal (route distance) for 300 s; see docs/experiments.md, Liveness.
  fmt::print(to, "longest stuck        {:.1f} s ({} robots stuck at the end)\n", m.longest_stuck_s,
             m.robots_stuck_at_end);
  fmt::print(to, "longest task         {:.1f} s ({:.1f} x optimal), p95 {:.1f} s\n",
             m.longest_task_s, m.longest_task_x_optimal, m.task_p95_s);
  fmt::print(to, "open at the end      oldest {:.1f} s, {} open over 600 s\n", m.oldest_open_task_s,
             m.tasks_open_over_600s);
  fmt::print(to, "deadlocks            {} detected, {} resolved (all its robots progressed)\n",
             m.deadlocks_detected, m.deadlocks_resolved);
  fmt::print(to, "collisions           {} node, {} edge, {} crossing\n", m.collisions_node,
             m.collisions_edge, m.collisions_crossing);
  fmt::print(to, "planning instances   {} (p50 {:.0f} us, p95 {:.0f} us, max {:.0f} us)\n",
             m.plan_calls, m.plan_us_p50, m.plan_us_p95, m.plan_us_max);
  if (c.noise.enabled()) {
    const sim::NoiseMetrics& n = r.noise;
    fmt::print(to, "noise                {}\n", c.noise.label());
    fmt::print(to, "  delays             {} traversals, {:.1f} s lost\n", n.delays, n.delay_time_s);
    fmt::print(to, "  dwell              {} stops, {:.1f} s\n", n.dwells, n.dwell_time_s);
    fmt::print(to, "  breakdowns         {} ({} permanent), {} tasks lost, {:.1f} s broken\n",
               n.breakdowns, n.permanent_failures, n.tasks_lost, n.repair_time_s);
    fmt::print(to, "  waiting for late   {:.1f} s\n", n.late_wait_s);
  }
  fmt::print(to, "wall time            {:.3f} s ({:.0f} simulated s per wall s)\n", r.wall_s,
             c.duration / std::max(r.wall_s, 1e-9));
}

}  // namespace

void add_simulate_command(CLI::App& app) {
  struct Options {
    std::string map_file, planner = "fragment-space-time", fleet_file, trace, metrics_json;
    int robots = 10;
    double duration = 3600.0, speed = 0.8, width = 0.0, replan = 1.0;
    std::uint64_t seed = 1;
    bool timing = false, view = false;
    std::vector<std::string> params;
    sim::NoiseConfig noise;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("simulate", "Run one lifelong multi-robot simulation");
  cmd->add_option("--map", opt->map_file, "map file (default: the embedded default map)");
  cmd->add_option("--planner", opt->planner, "planner name (see `mrpp planners`)")
      ->capture_default_str();
  cmd->add_option("--robots", opt->robots, "number of identical robots (1 to 10000)")
      ->capture_default_str()
      ->check(whole_number(1, kMaxRobots));
  cmd->add_option("--fleet", opt->fleet_file,
                  "fleet file (YAML/JSON list of robots: name, speed, width, type, start)");
  add_speed_option(cmd, opt->speed, "robot speed for --robots, m/s");
  cmd->add_option("--width", opt->width, "robot footprint width for --robots, m")
      ->capture_default_str()
      ->check(non_negative_number());
  add_duration_option(cmd, opt->duration);
  cmd->add_option("--seed", opt->seed, "random seed (starts and tasks), 0 to 2^64-1")
      ->capture_default_str()
      ->check(seed_number());
  cmd->add_option("--replan-interval", opt->replan,
                  "s between planning instances while a robot waits (0.01 to 3600)")
      ->capture_default_str()
      ->check(number_in(kMinReplanInterval, kMaxReplanInterval, false));
  cmd->add_option("--param", opt->params, "planner parameter NAME=VALUE (repeatable)");
  cmd->add_option("--trace", opt->trace,
                  "write the mrpp-trace/1 JSON Lines trace here ('-': standard output)");
  cmd->add_flag("--trace-timing", opt->timing, "record planning compute times in the trace");
  cmd->add_option("--metrics-json", opt->metrics_json,
                  "write the summary object here ('-': standard output)");
  cmd->add_flag("--view", opt->view, "also write the replay viewer page next to the trace");
  add_noise_options(cmd, opt->noise);
  cmd->callback([opt] {
    namespace fs = std::filesystem;
    if (opt->view && opt->trace.empty()) throw ConfigError("--view needs --trace FILE");
    fs::path page;
    if (opt->view) {
      // The page is made from the trace file once it is written, so that must be a file.
      if (files::is_stdout(opt->trace)) throw ConfigError("--view needs --trace FILE, not '-'");
      std::error_code ec;
      const auto status = fs::status(files::resolve_links(opt->trace), ec);
      if (fs::exists(status) && !fs::is_regular_file(status)) {
        throw ConfigError(fmt::format("--view needs --trace to be a regular file, not {}",
                                      text::quoted(opt->trace)));
      }
      page = fs::path(opt->trace).replace_extension(".html");
    }
    // Before any work: no output may be an input or another output.
    files::check_distinct(
        {{"--map", opt->map_file}, {"--fleet", opt->fleet_file}},
        {{"--trace", opt->trace}, {"--metrics-json", opt->metrics_json}, {"--view (page)", page}});
    sim::SimulationConfig c;
    c.map = load_map(opt->map_file);
    c.fleet = opt->fleet_file.empty() ? sim::uniform_fleet(opt->robots, opt->speed, opt->width)
                                      : sim::read_fleet_file(opt->fleet_file);
    c.planner = opt->planner;
    c.planner_params = parse_params(opt->params);
    c.duration = opt->duration;
    c.seed = opt->seed;
    c.replan_interval = opt->replan;
    c.trace_timing = opt->timing;
    c.noise = opt->noise;
    // Opened before the run, so an output that cannot be written stops it early; committed only
    // after it, so a failed or interrupted run leaves nothing behind.
    std::optional<files::OutputFile> trace, metrics;
    if (!opt->trace.empty()) {
      trace.emplace(opt->trace, "trace");
      c.trace = &trace->stream();
    }
    if (!opt->metrics_json.empty()) metrics.emplace(opt->metrics_json, "metrics file");
    const sim::SimulationResult r = sim::run_simulation(c);
    if (metrics) {
      auto j = metrics::summary_json(r.metrics, true);
      if (c.noise.enabled()) {  // what the noise cost, as the trace summary's "noise" object
        j["noise"] = sim::noise_json(r.noise);
        j["noise"]["label"] = c.noise.label();
      }
      metrics->stream() << j.dump(2) << "\n";
      metrics->commit();
    }
    if (trace) trace->commit();
    if (opt->view) viewer::write_replay_html(opt->trace, page);
    // With an output on standard output, the report goes to standard error.
    const bool stdout_taken = files::is_stdout(opt->trace) || files::is_stdout(opt->metrics_json);
    print_metrics(stdout_taken ? stderr : stdout, r, c);
  });
}

}  // namespace mrpp::cli
