#pragma once
// A simulation run with its trace kept in memory, for tests that read both.

#include <sstream>
#include <string>

#include "mrpp/sim/simulator.hpp"

namespace mrpp::test {

struct TracedRun {
  std::string trace;
  sim::SimulationResult result;
};

/// Runs `c` (its own trace stream, if any, replaced by one in memory).
inline TracedRun run_traced(sim::SimulationConfig c) {
  std::ostringstream out;
  c.trace = &out;
  TracedRun r;
  r.result = sim::run_simulation(c);
  r.trace = out.str();
  return r;
}

}  // namespace mrpp::test
