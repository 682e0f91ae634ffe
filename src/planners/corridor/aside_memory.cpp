// Remembering where a robot stepped aside from (mrpp/planners/corridor.hpp,
// CorridorOptions::aside_memory).
//
// Traced on open farms with one headland lane (open-1lane-8x3-short, 20 robots, seed 1): every
// headland node is a branching node (a row ends at each), so the headland holds no corridor and
// robots going opposite ways along it meet head on. The one that is not completable steps aside
// one node into a row; from there it is completable, and at the next instance its stop check
// finds the node it came from completable again for a moment (the others have not moved yet) and
// sends it straight back, where the same cycle closes and it steps aside again: 2797 step-asides
// in the hour, most of them the same robots between the same two nodes (c9 -> c8 -> c9), each
// 2 x 2.5 m of driving and a node held on the others' way while it drives. So a robot that has
// stepped aside from node X may stop again only beyond X on its claim: it goes back past X when
// it can go on, not to stand where the cycle was. The memory is forgotten once X is no longer
// ahead on its route (it passed it, or its task or route changed) and, so that it never keeps a
// robot waiting for good, after deferral's stall timeout (the time the planner already counts a
// robot standing still as stalled).

#include <algorithm>

#include "mrpp/planners/corridor.hpp"

namespace mrpp::planners {

void CorridorPlanner::remember_aside(const planning::RobotView& r) {
  if (!opt_.aside_memory) return;
  aside_from_[r.id] = r.at;
  aside_since_[r.id] = ctx().time;
  aside_task_[r.id] = r.task_start_time;
}

void CorridorPlanner::forget_stale_asides(const planning::PlanningContext& ctx) {
  aside_from_.resize(ctx.robots.size(), kNoNode);
  aside_since_.resize(ctx.robots.size(), 0.0);
  aside_task_.resize(ctx.robots.size(), 0.0);
  for (const planning::RobotView& r : ctx.robots) {
    NodeId& x = aside_from_[r.id];
    if (x == kNoNode) continue;
    const std::vector<NodeId>& claim = claims_[r.id];
    const auto route_end = claim.begin() + static_cast<std::ptrdiff_t>(route_len_[r.id]);
    const bool ahead = r.at != x && std::find(claim.begin(), route_end, x) != route_end;
    if (!ahead || r.task_start_time != aside_task_[r.id] ||
        ctx.time - aside_since_[r.id] >= stall_timeout())
      x = kNoNode;
  }
}

std::size_t CorridorPlanner::first_stop_allowed(RobotId r) const {
  if (r >= aside_from_.size() || aside_from_[r] == kNoNode) return 1;
  const std::vector<NodeId>& claim = claims_[r];
  const auto route_end = claim.begin() + static_cast<std::ptrdiff_t>(route_len_[r]);
  const auto x = std::find(claim.begin(), route_end, aside_from_[r]);
  if (x == route_end) return 1;
  return static_cast<std::size_t>(x - claim.begin()) + 1;
}

}  // namespace mrpp::planners
