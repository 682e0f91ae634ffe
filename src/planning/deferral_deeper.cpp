// Where "never deeper" gives way (DeferralParams::deeper_penalty_m).
//
// Never sending a robot deeper into its own dead-end row keeps it from being trapped for longer
// by the robots behind it, but the other robots of the deadlock may then have to make way from
// far off (out of the whole row, across a busy headland), or nobody moves: measured over the farm
// family, that costs throughput at 20 robots (docs/planners.md). With a penalty, a deeper node is
// still taken when it is that much nearer than any other: a step or two deeper instead of a long
// way back.

#include "mrpp/planning/deferral.hpp"

namespace mrpp::planning {

DeferralResolver::SideNode DeferralResolver::side_node_for_deadlock(const RobotView& r,
                                                                    bool never_deeper) {
  const SideNode side = find_side_node(r, never_deeper);
  if (never_deeper || !params_.never_deeper || params_.deeper_penalty_m <= 0.0) return side;
  deeper_allowed_ = true;
  SideNode any = find_side_node(r, false);
  deeper_allowed_ = false;
  // Any other node `any` settled first would have been `side`: a different one is deeper.
  if (any.node == kNoNode || any.node == side.node) return side;
  any.distance += params_.deeper_penalty_m;
  return side.node == kNoNode || any.distance < side.distance ? any : side;
}

}  // namespace mrpp::planning
