#pragma once
// The paper's evaluation grid (Section IV): every (planner, fleet size, seed) trial of one map,
// run in parallel on the machine's cores, or written out as one self-contained command per trial
// for GNU parallel or a Slurm job array.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "mrpp/experiment/trials.hpp"
#include "mrpp/map/map.hpp"
#include "mrpp/sim/noise.hpp"

namespace mrpp::experiment {

struct ExperimentSpec {
  std::shared_ptr<const map::Map> map;
  std::string map_file;  ///< the file `map` came from; empty: the embedded default map
  std::vector<std::string> planners;
  std::vector<int> robots;
  std::vector<std::uint64_t> seeds;
  double duration_s = 3600.0;
  double speed = 0.8;  ///< m/s, every robot
  int jobs = 1;        ///< worker threads
  /// Execution-noise levels, a grid axis (outermost); the default is one level, noise off. A
  /// trial with noise on reports its map as "MAP@LABEL" (NoiseConfig::label) in trials.csv.
  std::vector<sim::NoiseConfig> noise{sim::NoiseConfig{}};
};

/// One cell of the grid.
struct TrialSpec {
  std::string planner;
  int robots = 0;
  std::uint64_t seed = 0;
  std::size_t noise = 0;  ///< index into ExperimentSpec::noise
};

/// The grid in a fixed order: noise levels, then planners as given, then fleet size, then seed.
std::vector<TrialSpec> expand_trials(const ExperimentSpec& spec);

/// Runs one trial (one simulation) and reports it; what noise cost goes to `noise`, if given.
TrialResult run_trial(const ExperimentSpec& spec, const TrialSpec& trial,
                      sim::NoiseMetrics* noise = nullptr);

/// Called after each finished trial with (done, total). From worker threads, serialised.
using TrialProgressFn = std::function<void(std::size_t done, std::size_t total)>;

/// Runs every trial on `spec.jobs` threads; results come back in expand_trials order, whatever
/// the order they finished in. Throws the first trial's error, if any.
std::vector<TrialResult> run_experiment(const ExperimentSpec& spec,
                                        const TrialProgressFn& progress = {},
                                        std::vector<sim::NoiseMetrics>* noise = nullptr);

/// One shell command per trial, running `mrpp trial ... --out OUT_DIR/trials/NAME.json` with the
/// given mrpp executable; each line is self-contained (absolute paths, all options spelled out).
std::vector<std::string> trial_commands(const ExperimentSpec& spec,
                                        const std::filesystem::path& mrpp_binary,
                                        const std::filesystem::path& out_dir);

/// Checks a spec before anything runs: known planners, positive sizes, fleets that fit the map,
/// no fleet size, seed or planner given twice, a map name that trials.csv can hold.
/// Throws ConfigError / UnknownNameError.
void validate_spec(const ExperimentSpec& spec);

}  // namespace mrpp::experiment
