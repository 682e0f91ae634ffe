// Held robots that step deeper (mrpp/planners/corridor_step_deeper.hpp).

#include "mrpp/planners/corridor_step_deeper.hpp"

namespace mrpp::planners {

NodeId step_deeper_target(NodeId at, const std::vector<NodeId>& deeper,
                          const std::vector<RobotId>& at_node, const std::vector<char>& on_way) {
  if (at >= deeper.size()) return kNoNode;
  NodeId v = at;
  for (NodeId next = deeper[v]; next != kNoNode; next = deeper[v]) {
    if (at_node[next] != kNoRobot) break;
    v = next;
  }
  // Short of the end of an admitted way (a robot deeper in is coming out, or the row is full up
  // to a way's end): no room beyond the ways.
  if (v == at || on_way[v]) return kNoNode;
  return v;
}

}  // namespace mrpp::planners
