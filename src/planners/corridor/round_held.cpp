// Driving round a corridor held against the robot (mrpp/planners/corridor.hpp,
// CorridorOptions::round_slack_m).
//
// A through row granted to a convoy going the other way stays closed until the convoy's last
// robot is out: at row speeds that is minutes. Where rows lie side by side (open rows off two
// headlands) the next row over is a way round costing a few metres, so waiting at the mouth is
// the dearer choice; railway dispatchers do the same with a parallel line. Only corridors the
// robot enters within its time window count: one further ahead may well be free when it gets
// there. The goal's own corridor and the one the robot stands in cannot be avoided.

#include <algorithm>

#include "mrpp/planners/corridor.hpp"
#include "mrpp/planners/corridor_time_windows.hpp"

namespace mrpp::planners {

std::optional<routing::Route> CorridorPlanner::route_round_held(const planning::RobotView& r,
                                                                std::span<const NodeId> route) {
  if (opt_.round_slack_m <= 0 || route.size() < 3) return std::nullopt;
  const int here = table_.corridor_of(r.at);
  const int goal = table_.corridor_of(route.back());
  const std::size_t window = window_prefix(map(), r, route, opt_.horizon_s, 2);
  bool any = false;
  for (std::size_t k = 1; k < window; ++k) {
    const int c = table_.corridor_of(route[k]);
    if (c < 0 || c == here || c == goal || safety_.holds(r.id, c)) continue;
    if (table_.corridor_of(route[k - 1]) == c) continue;  // only where the route enters it
    if (safety_.compatible(r.id, c, table_.step_direction(c, route[k - 1], route[k]))) continue;
    if (!any) {
      if (round_.capacity() != map().node_count()) round_.resize(map().node_count());
      round_.clear();
      any = true;
    }
    for (NodeId v : map().corridors()[static_cast<std::size_t>(c)].nodes) round_.insert(v);
  }
  if (!any) return std::nullopt;
  std::optional<routing::Route> detour = route_for_active(r, &round_);
  if (!detour || detour->nodes.size() < 2 ||
      detour->length > distance_to_goal(r) + opt_.round_slack_m)
    return std::nullopt;
  return detour;
}

}  // namespace mrpp::planners
