#pragma once
// Held robots that step deeper (beyond the paper; docs/planners.md, "Corridor Planner",
// admission). A held robot standing in a dead-end row on the way of an admitted robot going into
// that row used to be admitted over the cap: it had to come out of the row, head on against the
// robot going in, and one of them backed out again (a cycle of waiting for deferral to break).
// When every admitted way through its node ends in the row short of a free node deeper in, the
// held robot instead drives on into the row ahead of the admitted robot, as the first wagon of a
// convoy going the same way, to the deepest node it can reach over free nodes, beyond the end of
// every admitted way; it stays held (it does not count against the cap), and the admitted robot
// follows it in and comes out first.

#include <vector>

#include "mrpp/core/ids.hpp"

namespace mrpp::planners {

/// The node a held robot standing (or arriving) at `at` steps deeper to: walking towards the dead
/// end over `deeper` (per node its next node deeper in its dead-end row, kNoNode: none) while no
/// robot stands on the next node (`at_node`, kNoRobot: free), the deepest node reached, if it is
/// deeper than `at` and on no admitted way (`on_way`). kNoNode otherwise (no free node beyond the
/// ways, or not in a dead-end row).
NodeId step_deeper_target(NodeId at, const std::vector<NodeId>& deeper,
                          const std::vector<RobotId>& at_node, const std::vector<char>& on_way);

}  // namespace mrpp::planners
