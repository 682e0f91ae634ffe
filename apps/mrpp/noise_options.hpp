#pragma once
// The execution-noise options shared by `simulate`, `trial` and `experiment` (docs/experiments.md
// lists them). Every one is bounded; flags, bounds and help are sim::kNoiseSettings.

#include <CLI/CLI.hpp>

#include "mrpp/sim/noise.hpp"
#include "validators.hpp"

namespace mrpp::cli {

/// Adds the noise options writing into `n`. Without `delay_p_list`, --delay-p is one number;
/// with it, --delay-p is written there as text (experiment: a comma list, one grid axis).
inline void add_noise_options(CLI::App* cmd, sim::NoiseConfig& n,
                              std::string* delay_p_list = nullptr) {
  for (const sim::NoiseSetting& s : sim::kNoiseSettings) {
    if (delay_p_list && s.member == &sim::NoiseConfig::delay_p) {
      cmd->add_option(s.flag, *delay_p_list,
                      "per-traversal delay probabilities, a comma list from 0 to 1 (a grid axis, "
                      "e.g. 0,0.01,0.05)");
      continue;
    }
    cmd->add_option(s.flag, n.*s.member, s.help)
        ->capture_default_str()
        ->check(number_in(s.lo, s.hi, false));
  }
}

}  // namespace mrpp::cli
