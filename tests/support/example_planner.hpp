#pragma once
// The example planner of docs/planners.md ("Add a planner"), registered only in the test binary
// that runs the conformance suite.

namespace mrpp::test {

/// Registers "example-id-order" once (later calls do nothing).
void register_example_planner();

}  // namespace mrpp::test
