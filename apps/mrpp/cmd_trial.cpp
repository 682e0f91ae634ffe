// `mrpp trial`: one cell of the experiment grid, as `mrpp experiment --emit-jobs` lists them,
// written as a trial JSON file.
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "commands.hpp"
#include "map_loading.hpp"
#include "mrpp/experiment/runner.hpp"
#include "mrpp/experiment/trials.hpp"
#include "mrpp/io/files.hpp"
#include "mrpp/sim/noise.hpp"
#include "noise_options.hpp"
#include "validators.hpp"

namespace mrpp::cli {

void add_trial_command(CLI::App& app) {
  struct Options {
    std::string map_file, planner, out;
    double duration = 3600.0, speed = 0.8;
    int robots = 10;
    std::uint64_t seed = 1;
    sim::NoiseConfig noise;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd =
      app.add_subcommand("trial", "Run one experiment trial and write its result as JSON");
  cmd->add_option("--map", opt->map_file, "map file (default: the embedded default map)");
  cmd->add_option("--planner", opt->planner, "planner name")->required();
  cmd->add_option("--robots", opt->robots, "fleet size (1 to 10000)")
      ->required()
      ->check(whole_number(1, kMaxRobots));
  cmd->add_option("--seed", opt->seed, "seed (0 to 2^64-1)")->required()->check(seed_number());
  add_duration_option(cmd, opt->duration);
  add_speed_option(cmd, opt->speed);
  cmd->add_option("--out", opt->out, "trial JSON file to write")->required();
  add_noise_options(cmd, opt->noise);
  cmd->callback([opt] {
    files::check_distinct({{"--map", opt->map_file}}, {{"--out", opt->out}});
    const std::filesystem::path out(opt->out);
    if (out.has_parent_path()) files::make_folders(out.parent_path());
    files::OutputFile file(out, "trial file");
    experiment::ExperimentSpec spec;
    spec.map = load_map(opt->map_file);
    spec.map_file = opt->map_file;
    spec.planners = {opt->planner};
    spec.robots = {opt->robots};
    spec.seeds = {opt->seed};
    spec.duration_s = opt->duration;
    spec.speed = opt->speed;
    spec.noise = {opt->noise};
    experiment::validate_spec(spec);
    sim::NoiseMetrics noise;
    const experiment::TrialResult t =
        experiment::run_trial(spec, {opt->planner, opt->robots, opt->seed, 0}, &noise);
    nlohmann::json j;
    experiment::to_json(j, t);
    if (opt->noise.enabled()) {  // extra keys: trial readers ignore them
      j["noise"] = opt->noise.label();
      j["noise_metrics"] = sim::noise_json(noise);
    }
    file.stream() << j.dump(2) << "\n";
    file.commit();
  });
}

}  // namespace mrpp::cli
