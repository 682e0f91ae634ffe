// `mrpp experiment`: the paper's evaluation grid on one map, in parallel, with the table and the
// figures (its cells, as `experiment --emit-jobs` lists them, run with `mrpp trial`).
#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "commands.hpp"
#include "map_loading.hpp"
#include "mrpp/core/error.hpp"
#include "mrpp/core/number_list.hpp"
#include "mrpp/core/text.hpp"
#include "mrpp/experiment/aggregate.hpp"
#include "mrpp/experiment/noise_table.hpp"
#include "mrpp/experiment/planner_names.hpp"
#include "mrpp/experiment/runner.hpp"
#include "mrpp/io/files.hpp"
#include "mrpp/planners/registry.hpp"
#include "mrpp/planning/planner.hpp"
#include "noise_options.hpp"
#include "validators.hpp"

namespace mrpp::cli {

namespace {

struct GridOptions {
  std::string map_file, planners = "all", robots = "5-10", seeds = "1-3";
  double duration = 3600.0, speed = 0.8;
  sim::NoiseConfig noise;
  std::string delay_ps;  // experiment: the delay-probability axis, a comma list
};

void add_grid_options(CLI::App* cmd, GridOptions& g) {
  cmd->add_option("--map", g.map_file, "map file (default: the embedded default map)");
  cmd->add_option("--planners", g.planners, "'all' or a comma list of planner names")
      ->capture_default_str();
  cmd->add_option("--robots", g.robots, "fleet sizes from 1 to 10000, e.g. 5-10 or 5,10")
      ->capture_default_str();
  cmd->add_option("--seeds", g.seeds, "seeds from 0 to 2^63-1, e.g. 1-10")->capture_default_str();
  add_duration_option(cmd, g.duration, "simulated seconds per trial (above 0, at most 1000000)");
  add_speed_option(cmd, g.speed);
  add_noise_options(cmd, g.noise, &g.delay_ps);
}

experiment::ExperimentSpec make_spec(const GridOptions& g) {
  experiment::ExperimentSpec s;
  s.map = load_map(g.map_file);
  s.map_file = g.map_file;
  if (g.planners == "all") {
    for (const auto& p : planners::planner_registry()) s.planners.push_back(p.name);
  } else {
    std::string_view rest(g.planners);
    while (!rest.empty()) {
      const auto comma = rest.find(',');
      s.planners.emplace_back(rest.substr(0, comma));
      rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
    }
  }
  for (auto v : text::parse_number_list(g.robots, "--robots", 1, kMaxRobots))
    s.robots.push_back(static_cast<int>(v));
  for (auto v : text::parse_number_list(g.seeds, "--seeds", 0))
    s.seeds.push_back(static_cast<std::uint64_t>(v));
  s.duration_s = g.duration;
  s.speed = g.speed;
  s.noise.clear();
  if (g.delay_ps.empty()) {
    s.noise.push_back(g.noise);
  } else {
    for (double p : experiment::parse_probability_list(g.delay_ps, "--delay-p")) {
      sim::NoiseConfig n = g.noise;
      n.delay_p = p;
      s.noise.push_back(n);
    }
  }
  return s;
}

// Progress on stderr: a bar redrawn in place on a terminal, a line per tenth otherwise.
class ProgressBar {
 public:
  ProgressBar() : start_(std::chrono::steady_clock::now()), tty_(isatty(fileno(stderr)) != 0) {}
  void update(std::size_t done, std::size_t total) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double eta = done ? elapsed * static_cast<double>(total - done) / done : 0.0;
    const int width = 30;
    const int filled = static_cast<int>(width * done / std::max<std::size_t>(total, 1));
    const std::string line =
        fmt::format("[{}{}] {}/{} trials, {:.1f} s elapsed, ETA {:.1f} s", std::string(filled, '#'),
                    std::string(width - filled, '.'), done, total, elapsed, eta);
    if (tty_) {
      std::fprintf(stderr, "\r%s%s", line.c_str(), done == total ? "\n" : "");
    } else if (done == total || done * 10 / total != (done - 1) * 10 / total) {
      std::fprintf(stderr, "%s\n", line.c_str());
    }
    std::fflush(stderr);
  }

 private:
  std::chrono::steady_clock::time_point start_;
  bool tty_;
};

}  // namespace

void add_experiment_command(CLI::App& app) {
  struct Options {
    GridOptions grid;
    int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    std::string out = "out/experiment", emit_jobs;
    bool no_plots = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "experiment", "Run the paper's evaluation: every planner x fleet size x seed, in parallel");
  add_grid_options(cmd, opt->grid);
  cmd->add_option("--jobs", opt->jobs, "trials run at once (1 to 256)")
      ->capture_default_str()
      ->check(whole_number(1, 256));
  cmd->add_option("--out", opt->out, "output folder")->capture_default_str();
  cmd->add_flag("--no-plots", opt->no_plots, "skip the figures");
  cmd->add_option("--emit-jobs", opt->emit_jobs,
                  "write one shell command per trial to this file instead of running them (for "
                  "GNU parallel or a Slurm array; then `mrpp aggregate OUT/trials`)");
  cmd->callback([opt] {
    namespace fs = std::filesystem;
    const fs::path out_dir(opt->out);
    // Before any work: the outputs are neither the map nor each other, and can be written.
    std::vector<files::NamedPath> outputs{{"--emit-jobs", opt->emit_jobs}};
    if (opt->emit_jobs.empty()) {
      for (const char* f : {"trials.csv", "summary.md", "summary.json"}) {
        outputs.push_back({"--out", out_dir / f});
      }
      outputs.push_back({"--out", out_dir / files::kManifestName});
      outputs.push_back({"--out", out_dir / "noise.csv"});
      if (!opt->no_plots) {
        for (std::string_view f : experiment::kFigureFiles)
          outputs.push_back({"--out", out_dir / f});
      }
    }
    files::check_distinct({{"--map", opt->grid.map_file}}, outputs);
    experiment::ExperimentSpec spec = make_spec(opt->grid);
    spec.jobs = opt->jobs;
    experiment::validate_spec(spec);
    if (!opt->emit_jobs.empty()) {
      const auto lines = experiment::trial_commands(spec, files::running_executable(), out_dir);
      files::OutputFile out(opt->emit_jobs, "job list");
      files::make_folders(out_dir / "trials");
      for (const auto& l : lines) out.stream() << l << "\n";
      out.commit();
      std::printf(
          "wrote %zu trial commands to %s; run them, then: mrpp aggregate %s/trials --out %s\n",
          lines.size(), text::one_line(opt->emit_jobs).c_str(), text::one_line(opt->out).c_str(),
          text::one_line(opt->out).c_str());
      return;
    }
    // OUT and a private staging folder in it exist before the first trial, so a read-only or
    // impossible --out stops the run now, not after every trial has run.
    std::error_code ec;
    const bool made_out = !fs::exists(out_dir, ec);
    files::make_folders(out_dir);
    struct RemoveIfEmpty {  // a failed run leaves no empty OUT behind
      const fs::path& dir;
      bool active;
      ~RemoveIfEmpty() {
        std::error_code ignored;
        if (active && fs::is_empty(dir, ignored)) fs::remove(dir, ignored);
      }
    } cleanup{out_dir, made_out};
    for (const files::NamedPath& o : outputs) {
      if (!o.path.empty()) files::check_writable(o.path, "output");
    }
    files::StagingDir staging(out_dir, "mrpp-experiment");

    ProgressBar bar;
    std::vector<sim::NoiseMetrics> noise;
    const auto results = experiment::run_experiment(
        spec, [&](std::size_t done, std::size_t total) { bar.update(done, total); }, &noise);
    const bool any_noise = std::any_of(spec.noise.begin(), spec.noise.end(),
                                       [](const sim::NoiseConfig& n) { return n.enabled(); });
    // The trials in memory are summarised once and written once (no CSV read back).
    const bool plots = !opt->no_plots;
    std::vector<experiment::ExtraOutput> extra;
    if (any_noise) {  // noise.csv is committed with the trials, under the same manifest
      std::ostringstream noise_csv;
      experiment::write_noise_csv(noise_csv, spec, results, noise);
      extra.push_back({"noise.csv", noise_csv.str()});
    }
    const experiment::AggregateReport report =
        experiment::write_outputs(results, out_dir, plots, {}, extra);
    cleanup.active = false;
    std::cout << experiment::render_summary_md(report.summary);
    // The advice a fleet-size question needs, last so it is seen without scrolling; summary.md
    // has the same numbers in its "Fleet size" table.
    for (const experiment::FleetKnee& k : experiment::fleet_knees(report.summary.groups)) {
      std::cout << fmt::format(
          "knee: {} on {}: {} robots ({:.1f} tasks/h, >= {:.0f} % of best {:.1f} at {} robots)\n",
          experiment::display_name(k.planner), text::one_line(k.map, 200), k.knee_robots,
          k.knee_tasks_per_hour, 100.0 * experiment::kKneeFraction, k.best_tasks_per_hour,
          k.best_robots);
    }
    std::printf("\nwrote %s/{trials.csv,summary.md,summary.json,manifest.json%s%s}\n",
                text::one_line(opt->out).c_str(), any_noise ? ",noise.csv" : "",
                plots ? ",fig_*.png,fig_*.svg" : "");
  });
}

}  // namespace mrpp::cli
