#pragma once
// noise.csv: what execution noise cost in each trial of an experiment with a noise axis, one row
// per trial, beside trials.csv (which carries the headline noise fields of the trial record).
// Columns in docs/noise.md; the throughput loss is against the same seed without noise
// (run_experiment pairs every noisy trial with one).

#include <iosfwd>
#include <vector>

#include "mrpp/experiment/runner.hpp"

namespace mrpp::experiment {

/// The delay probabilities in `text` ("0,0.01,0.05"), each from 0 to 1, none twice; throws
/// ConfigError naming `what`.
std::vector<double> parse_probability_list(const std::string& text, const std::string& what);

/// Writes the header and one row per trial (in expand_trials order, as run_experiment returns).
void write_noise_csv(std::ostream& out, const ExperimentSpec& spec,
                     const std::vector<TrialResult>& results,
                     const std::vector<sim::NoiseMetrics>& noise);

}  // namespace mrpp::experiment
