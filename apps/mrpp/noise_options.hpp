#pragma once
// The execution-noise options shared by `simulate`, `trial` and `experiment` (docs/experiments.md
// lists them). Every one is bounded; the bounds are those of sim::validate_noise.

#include <CLI/CLI.hpp>

#include "mrpp/sim/noise.hpp"
#include "validators.hpp"

namespace mrpp::cli {

/// Adds the noise options writing into `n`. Without `delay_p_list`, --delay-p is one number;
/// with it, --delay-p is written there as text (experiment: a comma list, one grid axis).
inline void add_noise_options(CLI::App* cmd, sim::NoiseConfig& n,
                              std::string* delay_p_list = nullptr) {
  if (delay_p_list) {
    cmd->add_option("--delay-p", *delay_p_list,
                    "per-traversal delay probabilities, a comma list from 0 to 1 (a grid axis, "
                    "e.g. 0,0.01,0.05)");
  } else {
    cmd->add_option("--delay-p", n.delay_p, "per-traversal delay probability (0 to 1)")
        ->capture_default_str()
        ->check(number_in(0.0, 1.0, false));
  }
  cmd->add_option("--delay-factor", n.delay_factor,
                  "a delayed traversal takes a uniform factor from 1 to this times longer (1 to "
                  "100)")
      ->capture_default_str()
      ->check(number_in(1.0, 100.0, false));
  cmd->add_option("--delay-pause", n.delay_pause_s,
                  "s: a delay is this fixed pause instead of a factor (0: off; at most 3600)")
      ->capture_default_str()
      ->check(number_in(0.0, 3600.0, false));
  cmd->add_option("--speed-noise", n.speed_noise,
                  "relative spread of each traversal's speed, never above nominal (0 to 1)")
      ->capture_default_str()
      ->check(number_in(0.0, 1.0, false));
  cmd->add_option("--dwell", n.dwell_s, "s of service at each reached goal (0 to 3600)")
      ->capture_default_str()
      ->check(number_in(0.0, 3600.0, false));
  cmd->add_option("--dwell-random", n.dwell_random_s,
                  "s: plus a uniform random service time up to this (0 to 3600)")
      ->capture_default_str()
      ->check(number_in(0.0, 3600.0, false));
  cmd->add_option("--breakdown-rate", n.breakdown_rate, "breakdowns per robot-hour (0 to 100)")
      ->capture_default_str()
      ->check(number_in(0.0, 100.0, false));
  cmd->add_option("--repair-time", n.repair_mean_s, "mean repair time, s, exponential (1 to 86400)")
      ->capture_default_str()
      ->check(number_in(1.0, 86400.0, false));
  cmd->add_option("--permanent-share", n.permanent_share,
                  "share of breakdowns that last until the end (0 to 1)")
      ->capture_default_str()
      ->check(number_in(0.0, 1.0, false));
}

}  // namespace mrpp::cli
