// `mrpp simulate`: one lifelong simulation run; `mrpp planners`: what can be run.
#include <fmt/format.h>

#include <iostream>
#include <optional>

#include "commands.hpp"
#include "map_loading.hpp"
#include "mrpp/core/error.hpp"
#include "mrpp/planning/planner.hpp"
#include "mrpp/sim/simulator.hpp"
#include "mrpp/viewer/replay.hpp"
#include "output_file.hpp"
#include "validators.hpp"

namespace mrpp::cli {

namespace {

std::map<std::string, std::string> parse_params(const std::vector<std::string>& items) {
  std::map<std::string, std::string> out;
  for (const std::string& item : items) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0)
      throw ConfigError(fmt::format("--param '{}': expected NAME=VALUE", item));
    out[item.substr(0, eq)] = item.substr(eq + 1);
  }
  return out;
}

void print_metrics(const sim::SimulationResult& r, const sim::SimulationConfig& c) {
  const metrics::RunMetrics& m = r.metrics;
  int tmin = 0, tmax = 0;
  if (!m.tasks_per_robot.empty()) {
    tmin = *std::min_element(m.tasks_per_robot.begin(), m.tasks_per_robot.end());
    tmax = *std::max_element(m.tasks_per_robot.begin(), m.tasks_per_robot.end());
  }
  fmt::print("planner              {}\n", r.planner);
  fmt::print("map                  {}\n", c.map->name());
  fmt::print("robots               {}\n", r.robots);
  fmt::print("duration             {} s, seed {}\n", c.duration, c.seed);
  fmt::print("throughput           {} tasks ({:.1f} per hour)\n", m.throughput,
             m.throughput * 3600.0 / c.duration);
  fmt::print("POE task / avg       {:.3f} / {:.3f}\n", m.poe_task, m.poe_avg);
  fmt::print("tasks per robot      {} to {}\n", tmin, tmax);
  fmt::print("waiting share        {:.1f} %\n", 100.0 * m.waiting_share);
  fmt::print("longest stuck        {:.1f} s ({} robots stuck at the end)\n", m.longest_stuck_s,
             m.robots_stuck_at_end);
  fmt::print("deadlocks            {} detected, {} robots moved aside\n", m.deadlocks_detected,
             m.deadlocks_resolved);
  fmt::print("collisions           {} node, {} edge, {} crossing\n", m.collisions_node,
             m.collisions_edge, m.collisions_crossing);
  fmt::print("planning instances   {} (p50 {:.0f} us, p95 {:.0f} us, max {:.0f} us)\n",
             m.plan_calls, m.plan_us_p50, m.plan_us_p95, m.plan_us_max);
  fmt::print("wall time            {:.3f} s ({:.0f} simulated s per wall s)\n", r.wall_s,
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
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("simulate", "Run one lifelong multi-robot simulation");
  cmd->add_option("--map", opt->map_file, "map file (default: the embedded default map)");
  cmd->add_option("--planner", opt->planner, "planner name (see `mrpp planners`)")
      ->capture_default_str();
  cmd->add_option("--robots", opt->robots, "number of identical robots")
      ->capture_default_str()
      ->check(positive_number());
  cmd->add_option("--fleet", opt->fleet_file,
                  "fleet file (YAML/JSON list of robots: name, speed, width, type, start)");
  cmd->add_option("--speed", opt->speed, "robot speed for --robots, m/s")
      ->capture_default_str()
      ->check(positive_number());
  cmd->add_option("--width", opt->width, "robot footprint width for --robots, m")
      ->capture_default_str()
      ->check(non_negative_number());
  cmd->add_option("--duration", opt->duration, "simulated seconds")
      ->capture_default_str()
      ->check(positive_number());
  cmd->add_option("--seed", opt->seed, "random seed (starts and tasks)")->capture_default_str();
  cmd->add_option("--replan-interval", opt->replan,
                  "s between planning instances while a robot waits")
      ->capture_default_str()
      ->check(positive_number());
  cmd->add_option("--param", opt->params, "planner parameter NAME=VALUE (repeatable)");
  cmd->add_option("--trace", opt->trace, "write the mrpp-trace/1 JSON Lines trace here");
  cmd->add_flag("--trace-timing", opt->timing, "record planning compute times in the trace");
  cmd->add_option("--metrics-json", opt->metrics_json, "write the summary object here");
  cmd->add_flag("--view", opt->view, "also write the replay viewer page next to the trace");
  cmd->callback([opt] {
    if (opt->view && opt->trace.empty()) throw ConfigError("--view needs --trace FILE");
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
    std::optional<AtomicOutput> trace;
    if (!opt->trace.empty()) {
      trace.emplace(opt->trace);
      c.trace = &trace->stream();
    }
    const sim::SimulationResult r = sim::run_simulation(c);
    if (!opt->metrics_json.empty()) {
      AtomicOutput out(opt->metrics_json);
      out.stream() << metrics::summary_json(r.metrics, true).dump(2) << "\n";
      out.commit();
    }
    if (trace) trace->commit();
    if (opt->view) {
      const std::filesystem::path page =
          std::filesystem::path(opt->trace).replace_extension(".html");
      viewer::write_replay_html(opt->trace, page);
    }
    print_metrics(r, c);
  });
}

void add_planners_command(CLI::App& app) {
  CLI::App* cmd =
      app.add_subcommand("planners", "List the registered planners and their parameters");
  cmd->callback([] {
    for (const planning::PlannerInfo& p : planning::planner_registry()) {
      fmt::print("{:<22} {}\n", p.name, p.description);
      for (const planning::ParamSpec& s : p.params) {
        std::string choices;
        for (const auto& c : s.choices) choices += (choices.empty() ? " {" : "|") + c;
        if (!choices.empty()) choices += "}";
        fmt::print("    --param {}={}{}  {}\n", s.name, s.default_value, choices, s.description);
      }
    }
  });
}

}  // namespace mrpp::cli
