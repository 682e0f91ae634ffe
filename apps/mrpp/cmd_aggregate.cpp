// mrpp aggregate DIR... [--out DIR] [--no-plots]: merges per-trial results into trials.csv,
// summary.md, summary.json and the paper's figures.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "commands.hpp"
#include "mrpp/core/text.hpp"
#include "mrpp/experiment/aggregate.hpp"
#include "mrpp/experiment/planner_names.hpp"
#include "mrpp/io/files.hpp"

namespace mrpp::cli {

void add_aggregate_command(CLI::App& app) {
  struct Options {
    std::vector<std::string> inputs;
    std::string out;
    bool no_plots = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "aggregate",
      "Merge per-trial results (*.json trial files, trials.csv) into OUT/trials.csv, "
      "OUT/summary.md, OUT/summary.json and the paper's figures");
  cmd->add_option("DIR", opt->inputs,
                  "Directories searched recursively for trial JSON files and trials.csv files "
                  "(or such files themselves)")
      ->required();
  cmd->add_option("--out", opt->out, "Output directory (default: the first DIR)");
  cmd->add_flag("--no-plots", opt->no_plots, "Skip the figures (no python3/matplotlib needed)");
  cmd->callback([opt]() {
    experiment::AggregateOptions a;
    for (const auto& in : opt->inputs) a.inputs.emplace_back(in);
    a.out_dir = opt->out.empty() ? a.inputs.front() : std::filesystem::path(opt->out);
    a.plots = !opt->no_plots;
    // A file named as an input may not be one of the outputs (folders are searched, and the
    // outputs inside them skipped).
    std::vector<files::NamedPath> inputs, outputs;
    for (const auto& in : opt->inputs) inputs.push_back({"DIR", in});
    for (const char* f : {"trials.csv", "summary.md", "summary.json"})
      outputs.push_back({"--out", a.out_dir / f});
    outputs.push_back({"--out", a.out_dir / files::kManifestName});
    if (a.plots) {
      for (std::string_view f : experiment::kFigureFiles)
        outputs.push_back({"--out", a.out_dir / f});
    }
    files::check_distinct(inputs, outputs);
    const auto report = experiment::aggregate(a, [](std::string_view msg) {
      std::fprintf(stderr, "mrpp aggregate: %s\n", text::one_line(msg).c_str());
    });
    for (const auto& p : report.collected.files_ignored) {
      std::fprintf(stderr, "mrpp aggregate: ignored %s (not a trial file)\n",
                   text::one_line(p.string()).c_str());
    }
    const auto& tot = report.summary.totals;
    if (!tot.collision_trials.empty()) {
      std::fprintf(stderr,
                   "mrpp aggregate: WARNING: %lld COLLISIONS in %zu trial(s) of non-naive "
                   "planners (they must be 0):\n",
                   tot.collisions_other, tot.collision_trials.size());
      for (const auto& t : tot.collision_trials) {
        std::fprintf(stderr, "  %s, %s, %d robots, seed %llu: %d node, %d edge, %d crossing\n",
                     text::one_line(t.map, 200).c_str(), text::one_line(t.planner, 200).c_str(),
                     t.robots, static_cast<unsigned long long>(t.seed), t.collisions_node,
                     t.collisions_edge, t.collisions_crossing);
      }
    }
    if (!tot.unresolved_trials.empty()) {
      std::fprintf(stderr,
                   "mrpp aggregate: warning: %zu trial(s) ended with unresolved deadlocks\n",
                   tot.unresolved_trials.size());
    }
    std::printf("%s\n",
                fmt::format("aggregated {} trials ({} planners, fleet sizes {}, {} seeds) "
                            "into {}",
                            tot.trials, tot.planners.size(), fmt::join(tot.fleet_sizes, ","),
                            tot.seeds.size(), text::one_line(a.out_dir.string()))
                    .c_str());
  });
}

}  // namespace mrpp::cli
