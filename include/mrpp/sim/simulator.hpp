#pragma once
// The lifelong simulator (paper Section IV): continuous time, discrete events. Every robot always
// has a goal; on reaching it, it gets the next, drawn at random from the free nodes. A planning
// instance runs whenever a robot arrives at a node or gets a new task (events at one time are
// coalesced into one instance), and every `replan_interval` seconds while some robot waits.

#include <functional>
#include <iosfwd>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "mrpp/map/map.hpp"
#include "mrpp/metrics/metrics.hpp"
#include "mrpp/sim/fleet.hpp"
#include "mrpp/sim/noise.hpp"

namespace mrpp::sim {

struct SimulationConfig {
  std::shared_ptr<const map::Map> map;
  std::vector<RobotSpec> fleet;
  std::string planner = "fragment-space-time";
  std::map<std::string, std::string> planner_params;
  double duration = 3600.0;  ///< s, simulated
  std::uint64_t seed = 1;
  /// s: while a robot waits and nothing else happens, plan again this often.
  double replan_interval = 1.0;
  std::ostream* trace = nullptr;  ///< mrpp-trace/1 JSON Lines, if set
  bool trace_timing = false;      ///< add wall_us to plan events (breaks byte-for-byte identity)
  NoiseConfig noise;              ///< execution noise (docs/noise.md); off by default
};

struct SimulationResult {
  metrics::RunMetrics metrics;
  std::string planner;
  std::size_t robots = 0;
  double wall_s = 0.0;  ///< wall-clock time of the whole run
  NoiseMetrics noise;   ///< all zero without noise
};

/// Runs one simulation. Throws ConfigError / UnknownNameError for bad configurations (unknown
/// planner or node, more robots than nodes, a robot that fits no edge, a bad duration), before
/// writing anything to the trace.
SimulationResult run_simulation(const SimulationConfig& config);

}  // namespace mrpp::sim
