// The row-mouth hold: spatial deferral's guard against trapping a robot in a single-track stretch.
//
// Not in the paper. Its planners send a robot into a dead-end row whenever its goal lies there,
// also while another robot inside must still come out through the same mouth: the newcomer parks
// on its goal (or meets the other head-on) and the robot inside is trapped until someone makes
// way, which inside a dead end means deeper in. Here, before a robot is routed into such a
// stretch, we check whether someone inside has to come out past it; if so, the newcomer waits
// short of that robot's way out (or, if it already stands on it, is sent aside off it) until the
// robot inside has left the stretch.

#include <algorithm>

#include "mrpp/planning/deferral.hpp"

namespace mrpp::planning {

void DeferralResolver::hold_at_mouths(DeferralResult& out) {
  const PlanningContext& ctx = *ctx_;
  const std::size_t n = ctx.robots.size();
  for (NodeId v : zone_nodes_) zone_owner_[v] = kNoRobot;
  zone_nodes_.clear();
  held_by_.assign(n, kNoRobot);
  auto stretch_of = [&](NodeId v) {
    const int c = v == kNoNode ? -1 : corridor_of_[v];
    if (c < 0) return -1;
    return corridor_dead_[c] || params_.hold_single_track ? c : -1;
  };
  // The zone of a robot inside a stretch whose way leaves it: the stretch's nodes it must still
  // drive, from where it stands to the last one before the way leaves.
  auto zone_end = [&](RobotId a) -> std::size_t {
    const RobotView& r = ctx.robots[a];
    const int c = stretch_of(r.at);
    if (c < 0) return 0;
    const std::span<const NodeId> way = desired_route(r);
    for (std::size_t i = 1; i < way.size(); ++i) {
      if (corridor_of_[way[i]] != c) return i;
    }
    return 0;  // its goal lies in the stretch: it need not come out
  };
  // The first node of `way` (after its first) in an active zone, other than self's and not in
  // the stretch the robot stands in (robots inside are not held: they cannot wait outside).
  auto enters = [&](RobotId self) -> std::pair<std::size_t, RobotId> {
    const RobotView& r = ctx.robots[self];
    const int own = corridor_of_[r.at];
    const std::span<const NodeId> way = desired_route(r);
    for (std::size_t k = 1; k < way.size(); ++k) {
      const RobotId o = zone_owner_[way[k]];
      if (o != kNoRobot && o != self && (own < 0 || corridor_of_[way[k]] != own)) return {k, o};
    }
    return {0, kNoRobot};
  };
  // Zones are activated oldest task first; a robot that an active zone holds has none, and a zone
  // that would hold an active owner is not activated: no two robots hold each other.
  std::vector<RobotId> owners;
  std::vector<std::size_t> ends(n, 0);
  // A robot inside that has itself stood still for stall_timeout_s is not coming out soon:
  // holding newcomers for it would only spread its jam onto the headland (measured: it costs
  // throughput at 20 robots on single-lane dead-end farms); the deadlock rules deal with it.
  for (RobotId a = 0; a < n; ++a) {
    if (idle_for(ctx.robots[a]) >= params_.stall_timeout_s) continue;
    if ((ends[a] = zone_end(a)) > 0) owners.push_back(a);
  }
  std::stable_sort(owners.begin(), owners.end(), [&](RobotId x, RobotId y) {
    return ctx.robots[x].task_start_time < ctx.robots[y].task_start_time;
  });
  // Nodes an active robot's way enters as enters() reads them. No active robot's way enters a
  // zone (it would not have been activated, nor would a zone it enters), so a new zone holds
  // one exactly where it covers such a node: no need to walk every active way per candidate.
  on_active_way_.resize(zone_owner_.size(), 0);
  std::vector<RobotId> active;
  for (RobotId a : owners) {
    if (enters(a).second != kNoRobot) continue;
    const std::span<const NodeId> way = desired_route(ctx.robots[a]);
    const std::size_t before = zone_nodes_.size();
    for (std::size_t i = 0; i < ends[a]; ++i) {
      if (zone_owner_[way[i]] != kNoRobot) continue;
      zone_owner_[way[i]] = a;
      zone_nodes_.push_back(way[i]);
    }
    const bool holds_active =
        std::any_of(zone_nodes_.begin() + static_cast<std::ptrdiff_t>(before), zone_nodes_.end(),
                    [&](NodeId v) { return on_active_way_[v] != 0; });
    if (holds_active) {
      for (std::size_t i = before; i < zone_nodes_.size(); ++i)
        zone_owner_[zone_nodes_[i]] = kNoRobot;
      zone_nodes_.resize(before);
      continue;
    }
    active.push_back(a);
    const int own = corridor_of_[ctx.robots[a].at];
    for (std::size_t k = 1; k < way.size(); ++k)
      if (own < 0 || corridor_of_[way[k]] != own) on_active_way_[way[k]] = 1;
  }
  for (RobotId a : active)
    for (NodeId v : desired_route(ctx.robots[a])) on_active_way_[v] = 0;
  if (active.empty()) return;
  std::vector<char> is_active(n, 0);
  for (RobotId a : active) is_active[a] = 1;
  for (RobotId b = 0; b < n; ++b) {
    const RobotView& bv = ctx.robots[b];
    if (is_active[b] || bv.goal == kNoNode || bv.goal == bv.at) continue;
    const auto [k, a] = enters(b);
    if (a == kNoRobot) continue;
    held_by_[b] = a;  // deferred or prioritised too: it is not stalled in a deadlock
    if (is_deferred(b) || priority_[b].active) continue;
    // Wait short of the robot's way out: at the node before the first one on it.
    const std::span<const NodeId> mine = desired_route(bv);
    const std::span<const NodeId> theirs = desired_route(ctx.robots[a]);
    auto on_their_way = [&](NodeId v) {
      return std::find(theirs.begin(), theirs.end(), v) != theirs.end();
    };
    std::size_t stop = 0;
    while (stop + 1 < k && !on_their_way(mine[stop + 1])) ++stop;
    if (stop == 0 && on_their_way(bv.at) && !bv.moving()) {
      // It stands on the way out: off it, and off every waiting robot's way.
      avoid_.clear();
      for (NodeId x : theirs) avoid_.insert(x);
      for (const RobotView& w : ctx.robots) {
        if (w.id != b && idle_for(w) > 0.0)
          for (NodeId x : desired_route(w)) avoid_.insert(x);
      }
      for (NodeId x : zone_nodes_) avoid_.insert(x);
      if (send_aside(b, {a}, out)) {
        out.effective[b].goal = kNoNode;  // routed first, to its side node
        continue;
      }
    }
    out.effective[b].goal = stop == 0 ? kNoNode : mine[stop];
  }
}

}  // namespace mrpp::planning
