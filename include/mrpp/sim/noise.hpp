#pragma once
// Execution noise: real robots are late. Per-traversal delays, speed noise, dwell (service time)
// at task nodes and breakdowns, all drawn from random streams of their own (seeded from the run's
// seed and the robot), so the task sequence is the one the run has without noise, two planners
// see the same breakdown times, and the same seed and settings give the same bytes.
//
// The simulator asks the model at each departure how long the traversal takes, at each completed
// task how long the robot dwells, and keeps breakdown and repair times per robot here. The planner
// is told nothing of it: it plans with the nominal times, and the executor keeps the robots safe.

#include <algorithm>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace mrpp::sim {

struct NoiseConfig {
  /// Per traversal: with this probability the edge takes longer.
  double delay_p = 0.0;
  /// A delayed traversal takes a factor drawn uniformly from [1, delay_factor] times its time...
  double delay_factor = 3.0;
  /// ... or, when this is above 0, a fixed pause of this many seconds longer.
  double delay_pause_s = 0.0;
  /// Relative spread of the speed of each traversal: speed = nominal * (1 + speed_noise * z), z
  /// standard normal, kept within [0.25, 1] of nominal (a robot never exceeds its rated speed).
  double speed_noise = 0.0;
  /// Service time at each reached goal before the next task: fixed + uniform [0, dwell_random_s].
  double dwell_s = 0.0, dwell_random_s = 0.0;
  /// Breakdowns per robot-hour of running time; repair times are exponential with this mean.
  double breakdown_rate = 0.0;
  double repair_mean_s = 120.0;
  /// The share of breakdowns that are permanent: the robot stays where it is until the end.
  double permanent_share = 0.0;
  /// Scripted permanent failures: robot name -> when it fails for good (s). For tests and
  /// hand-made scenarios; an unknown robot name is a ConfigError.
  std::map<std::string, double> fail_at;

  bool delays() const { return delay_p > 0.0 || speed_noise > 0.0; }
  bool enabled() const {
    return delays() || dwell_s > 0.0 || dwell_random_s > 0.0 || breakdown_rate > 0.0 ||
           !fail_at.empty();
  }
  /// Short text naming the settings that are on, e.g. "delay-p=0.01,dwell=5"; "none" when off.
  std::string label() const;
};

/// One numeric setting: its CLI flag, its member, its bounds and its help text.
struct NoiseSetting {
  const char* flag;
  double NoiseConfig::*member;
  double lo, hi;
  const char* help;
};

/// The numeric settings, in the order the CLI lists them: the one home of their flags and bounds
/// (validate_noise, noise_cli_args and the CLI's options read it).
inline constexpr NoiseSetting kNoiseSettings[] = {
    {"--delay-p", &NoiseConfig::delay_p, 0.0, 1.0, "per-traversal delay probability (0 to 1)"},
    {"--delay-factor", &NoiseConfig::delay_factor, 1.0, 100.0,
     "a delayed traversal takes a uniform factor from 1 to this times longer (1 to 100)"},
    {"--delay-pause", &NoiseConfig::delay_pause_s, 0.0, 3600.0,
     "s: a delay is this fixed pause instead of a factor (0: off; at most 3600)"},
    {"--speed-noise", &NoiseConfig::speed_noise, 0.0, 1.0,
     "relative spread of each traversal's speed, never above nominal (0 to 1)"},
    {"--dwell", &NoiseConfig::dwell_s, 0.0, 3600.0,
     "s of service at each reached goal (0 to 3600)"},
    {"--dwell-random", &NoiseConfig::dwell_random_s, 0.0, 3600.0,
     "s: plus a uniform random service time up to this (0 to 3600)"},
    {"--breakdown-rate", &NoiseConfig::breakdown_rate, 0.0, 100.0,
     "breakdowns per robot-hour (0 to 100)"},
    {"--repair-time", &NoiseConfig::repair_mean_s, 1.0, 86400.0,
     "mean repair time, s, exponential (1 to 86400)"},
    {"--permanent-share", &NoiseConfig::permanent_share, 0.0, 1.0,
     "share of breakdowns that last until the end (0 to 1)"},
};

/// Bounds of every setting (kNoiseSettings). Throws ConfigError naming the setting.
void validate_noise(const NoiseConfig& c);

/// The CLI options that give these settings, for `mrpp trial` command lines ("" when off).
std::string noise_cli_args(const NoiseConfig& c);

/// What the noise cost in one run.
struct NoiseMetrics {
  int delays = 0;             ///< traversals that took longer than nominal
  double delay_time_s = 0.0;  ///< sum of (actual - nominal) over those traversals
  int dwells = 0;             ///< service stops at reached goals
  double dwell_time_s = 0.0;  ///< time spent in them (up to the end of the run)
  int breakdowns = 0;         ///< of which permanent:
  int permanent_failures = 0;
  int tasks_lost = 0;          ///< open tasks of robots that broke down
  double repair_time_s = 0.0;  ///< time robots stood broken (up to the end of the run)
  /// Time robots with a goal stood waiting because a late robot (on an edge past its nominal
  /// arrival time, dwelling or broken) held the next node they were released, the next node of
  /// their direct route, or a crossing edge. Waits further down a chain are not counted.
  double late_wait_s = 0.0;
};

/// Calls fn(name, value) for each NoiseMetrics field, in the order of the trace summary's "noise"
/// object and of noise.csv's columns: the one list of them.
template <class Fn>
void for_each_noise_field(const NoiseMetrics& m, Fn&& fn) {
  fn("delays", m.delays);
  fn("delay_time_s", m.delay_time_s);
  fn("dwells", m.dwells);
  fn("dwell_time_s", m.dwell_time_s);
  fn("breakdowns", m.breakdowns);
  fn("permanent_failures", m.permanent_failures);
  fn("tasks_lost", m.tasks_lost);
  fn("repair_time_s", m.repair_time_s);
  fn("late_wait_s", m.late_wait_s);
}

/// The trace summary's "noise" object (docs/trace-format.md).
nlohmann::ordered_json noise_json(const NoiseMetrics& m);

namespace detail {

/// The per-robot random streams and state of the noise model.
class NoiseModel {
 public:
  NoiseModel(const NoiseConfig& c, std::uint64_t seed, std::size_t robots);
  bool enabled() const { return cfg_.enabled(); }
  const NoiseConfig& config() const { return cfg_; }

  struct Traversal {
    double time = 0.0;     ///< s, actual
    bool delayed = false;  ///< the delay draw hit
    double speed_factor = 1.0;
  };
  /// How long robot `r` takes over an edge whose nominal time is `nominal`.
  Traversal traversal(std::size_t r, double nominal);
  /// Service time for robot `r` at a reached goal (0 when dwell is off).
  double dwell(std::size_t r);

  static constexpr double kNever = std::numeric_limits<double>::infinity();
  /// When robot `r` next breaks down (kNever when breakdowns are off). Draws on the first call
  /// and after each repair.
  double next_breakdown(std::size_t r) const {
    return std::min(next_breakdown_[r], scheduled_failure_[r]);
  }
  /// Robot `r` fails for good at `t` (NoiseConfig::fail_at).
  void schedule_failure(std::size_t r, double t) { scheduled_failure_[r] = t; }
  /// Robot `r` breaks down at `t`: returns when it is repaired (kNever: permanent); its next
  /// breakdown is drawn only once it is repaired.
  double break_down(std::size_t r, double t);
  /// Robot `r` is repaired at `t`: its next breakdown is drawn.
  void repaired(std::size_t r, double t);

 private:
  struct Stream {
    std::uint64_t state;
    double uniform();  // [0, 1)
  };
  double exponential(Stream& s, double mean);
  NoiseConfig cfg_;
  std::vector<Stream> travel_, dwell_, breakdown_;
  std::vector<double> next_breakdown_, scheduled_failure_;
};

}  // namespace detail

}  // namespace mrpp::sim
