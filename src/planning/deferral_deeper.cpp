// Where "never deeper" gives way (DeferralParams::deeper_exception).
//
// Never sending a robot deeper into its own dead-end row keeps it from being trapped for longer
// by the robots behind it, but where the deadlock's robots have no other side node they then
// wait: measured over the farm family, that costs throughput at 20 robots (docs/planners.md). A
// deeper move is what traps a robot when the row-mouth hold is emptying its row (a newcomer is
// held out until the robots inside have left); elsewhere it is a cheap way to let a robot by.

#include "mrpp/planning/deferral.hpp"

namespace mrpp::planning {

bool DeferralResolver::row_held(int row) const {
  for (RobotId b = 0; b < held_by_.size(); ++b) {
    const RobotId a = held_by_[b];
    if (a != kNoRobot && dead_end_of_[ctx_->robots[a].at] == row) return true;
  }
  return false;
}

bool DeferralResolver::deeper_as_last_resort() const {
  return params_.never_deeper && (params_.deeper_exception == DeeperException::kLastResort ||
                                  params_.deeper_exception == DeeperException::kLastResortUnheld);
}

bool DeferralResolver::deeper_excepted(const RobotView& r, int row) const {
  if (deeper_allowed_) return true;
  switch (params_.deeper_exception) {
    case DeeperException::kNone:
      return false;
    case DeeperException::kLastResort:
      return last_resort_;
    case DeeperException::kUnheld:
      return !row_held(row);
    case DeeperException::kLastResortUnheld:
      return last_resort_ && !row_held(row);
    case DeeperException::kWaited:
      return frees(r.id).first > 0;
    case DeeperException::kWaitedUnheld:
      return frees(r.id).first > 0 && !row_held(row);
  }
  return false;
}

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
