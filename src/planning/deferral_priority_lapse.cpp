// Priority lapses for a robot that cannot use it (DeferralParams::priority_lapse_s).
//
// Priority goes to one robot at a time (several at once would be prioritised planning in id order
// again), and lasts until its task is done. A prioritised robot whose way another robot holds
// for good (deep in a dead-end row, behind one that has nowhere to go) then holds the only
// priority while standing still, and every other starved robot waits for it. So priority lapses
// once its robot has not moved for `priority_lapse_s`, and that robot is not given it again for
// as long: the next candidate gets its turn.

#include <algorithm>

#include "mrpp/planning/deferral.hpp"

namespace mrpp::planning {

void DeferralResolver::lapse_priorities() {
  if (params_.priority_lapse_s <= 0.0) return;
  const PlanningContext& ctx = *ctx_;
  for (RobotId id = 0; id < priority_.size(); ++id) {
    Priority& p = priority_[id];
    const RobotView& r = ctx.robots[id];
    if (!p.active || r.moving()) continue;
    const double still_since = std::max(p.given_at, r.idle_since);
    if (ctx.time - still_since < params_.priority_lapse_s) continue;
    p.active = false;
    p.lapsed_at = ctx.time;
  }
}

bool DeferralResolver::lapsed_recently(RobotId r) const {
  return params_.priority_lapse_s > 0.0 && r < priority_.size() &&
         ctx_->time - priority_[r].lapsed_at < params_.priority_lapse_s;
}

}  // namespace mrpp::planning
