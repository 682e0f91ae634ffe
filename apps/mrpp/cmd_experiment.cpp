// `mrpp experiment`: the paper's evaluation grid on one map, in parallel, with the table and the
// figures; `mrpp trial`: one cell of that grid, as emitted by `experiment --emit-jobs`.
#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>

#include "commands.hpp"
#include "map_loading.hpp"
#include "mrpp/core/error.hpp"
#include "mrpp/experiment/aggregate.hpp"
#include "mrpp/experiment/runner.hpp"
#include "mrpp/planning/planner.hpp"
#include "output_file.hpp"
#include "validators.hpp"

namespace mrpp::cli {

namespace {

struct GridOptions {
  std::string map_file, planners = "all", robots = "5-10", seeds = "1-3";
  double duration = 3600.0, speed = 0.8;
};

void add_grid_options(CLI::App* cmd, GridOptions& g) {
  cmd->add_option("--map", g.map_file, "map file (default: the embedded default map)");
  cmd->add_option("--planners", g.planners, "'all' or a comma list of planner names")
      ->capture_default_str();
  cmd->add_option("--robots", g.robots, "fleet sizes, e.g. 5-10 or 5,10")->capture_default_str();
  cmd->add_option("--seeds", g.seeds, "seeds, e.g. 1-10")->capture_default_str();
  cmd->add_option("--duration", g.duration, "simulated seconds per trial")
      ->capture_default_str()
      ->check(positive_number());
  cmd->add_option("--speed", g.speed, "robot speed, m/s")
      ->capture_default_str()
      ->check(positive_number());
}

experiment::ExperimentSpec make_spec(const GridOptions& g) {
  experiment::ExperimentSpec s;
  s.map = load_map(g.map_file);
  s.map_file = g.map_file;
  if (g.planners == "all") {
    for (const auto& p : planning::planner_registry()) s.planners.push_back(p.name);
  } else {
    std::string_view rest(g.planners);
    while (!rest.empty()) {
      const auto comma = rest.find(',');
      s.planners.emplace_back(rest.substr(0, comma));
      rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
    }
  }
  for (auto v : experiment::parse_number_list(g.robots, "--robots"))
    s.robots.push_back(static_cast<int>(v));
  for (auto v : experiment::parse_number_list(g.seeds, "--seeds")) {
    if (v < 0) throw ConfigError("--seeds: seeds must not be negative");
    s.seeds.push_back(static_cast<std::uint64_t>(v));
  }
  s.duration_s = g.duration;
  s.speed = g.speed;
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
  cmd->add_option("--jobs", opt->jobs, "trials run at once")
      ->capture_default_str()
      ->check(positive_number());
  cmd->add_option("--out", opt->out, "output folder")->capture_default_str();
  cmd->add_flag("--no-plots", opt->no_plots, "skip the figures");
  cmd->add_option("--emit-jobs", opt->emit_jobs,
                  "write one shell command per trial to this file instead of running them (for "
                  "GNU parallel or a Slurm array; then `mrpp aggregate OUT/trials`)");
  cmd->callback([opt] {
    experiment::ExperimentSpec spec = make_spec(opt->grid);
    spec.jobs = opt->jobs;
    experiment::validate_spec(spec);
    if (!opt->emit_jobs.empty()) {
      const auto self = std::filesystem::canonical("/proc/self/exe");
      const auto lines = experiment::trial_commands(spec, self, opt->out);
      std::filesystem::create_directories(std::filesystem::path(opt->out) / "trials");
      AtomicOutput out(opt->emit_jobs);
      for (const auto& l : lines) out.stream() << l << "\n";
      out.commit();
      std::printf(
          "wrote %zu trial commands to %s; run them, then: mrpp aggregate %s/trials --out %s\n",
          lines.size(), opt->emit_jobs.c_str(), opt->out.c_str(), opt->out.c_str());
      return;
    }
    ProgressBar bar;
    const auto results = experiment::run_experiment(
        spec, [&](std::size_t done, std::size_t total) { bar.update(done, total); });
    // Stage the trials outside OUT, then let aggregate write every output atomically.
    const auto staging = std::filesystem::temp_directory_path() /
                         fmt::format("mrpp-experiment-{}", static_cast<long>(getpid()));
    std::filesystem::create_directories(staging);
    {
      std::ofstream csv(staging / "trials.csv");
      experiment::write_trials_csv(csv, results);
    }
    experiment::AggregateOptions a;
    a.inputs = {staging};
    a.out_dir = opt->out;
    a.plots = !opt->no_plots;
    experiment::AggregateReport report;
    try {
      report = experiment::aggregate(a);
    } catch (...) {
      std::filesystem::remove_all(staging);
      throw;
    }
    std::filesystem::remove_all(staging);
    std::cout << experiment::render_summary_md(report.summary);
    std::printf("\nwrote %s/{trials.csv,summary.md,summary.json%s}\n", opt->out.c_str(),
                a.plots ? ",fig_*.png,fig_*.svg" : "");
  });
}

void add_trial_command(CLI::App& app) {
  struct Options {
    GridOptions grid;
    std::string planner, out;
    int robots = 10;
    std::uint64_t seed = 1;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd =
      app.add_subcommand("trial", "Run one experiment trial and write its result as JSON");
  cmd->add_option("--map", opt->grid.map_file, "map file (default: the embedded default map)");
  cmd->add_option("--planner", opt->planner, "planner name")->required();
  cmd->add_option("--robots", opt->robots, "fleet size")->required()->check(positive_number());
  cmd->add_option("--seed", opt->seed, "seed")->required();
  cmd->add_option("--duration", opt->grid.duration, "simulated seconds")
      ->capture_default_str()
      ->check(positive_number());
  cmd->add_option("--speed", opt->grid.speed, "robot speed, m/s")
      ->capture_default_str()
      ->check(positive_number());
  cmd->add_option("--out", opt->out, "trial JSON file to write")->required();
  cmd->callback([opt] {
    experiment::ExperimentSpec spec;
    spec.map = load_map(opt->grid.map_file);
    spec.map_file = opt->grid.map_file;
    spec.planners = {opt->planner};
    spec.robots = {opt->robots};
    spec.seeds = {opt->seed};
    spec.duration_s = opt->grid.duration;
    spec.speed = opt->grid.speed;
    experiment::validate_spec(spec);
    const experiment::TrialResult t =
        experiment::run_trial(spec, {opt->planner, opt->robots, opt->seed});
    nlohmann::json j;
    experiment::to_json(j, t);
    const std::filesystem::path out(opt->out);
    if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
    AtomicOutput file(out);
    file.stream() << j.dump(2) << "\n";
    file.commit();
  });
}

}  // namespace mrpp::cli
