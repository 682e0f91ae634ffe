#include "mrpp/planning/base_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

namespace mrpp::planning {

Plan BasePlanner::plan(const PlanningContext& ctx) {
  begin_instance(ctx);
  Plan plan;
  plan.paths.resize(ctx.robots.size());
  const DeferralResolver::DesiredRoute desired = [this](const RobotView& r) {
    return empty_map_route(r);
  };
  deferral_.update(ctx, holder_, *search_, desired, effective_, deferral_reserved_, plan);
  const PlanningContext effective{ctx.map, ctx.time, effective_};
  ctx_ = &effective;
  pieces_ready_ = sealed_ready_ = false;  // the reserved nodes are known only now
  log_freed_nodes();
  plan_core(effective, plan);
  ctx_ = nullptr;
  return plan;
}

void BasePlanner::begin_instance(const PlanningContext& ctx) {
  ctx_ = &ctx;
  pieces_ready_ = sealed_ready_ = false;
  instance_logged_ = false;
  ++instance_;
  const map::Map& m = *ctx.map;
  if (sized_for_ != &m || holder_.size() != m.node_count()) {
    sized_for_ = &m;
    search_.emplace(m);
    holder_.assign(m.node_count(), kNoRobot);
    held_.resize(m.node_count());
    held_list_.clear();
    filtered_.clear();
    freed_log_.clear();
    sealed_list_.clear();
  }
  for (NodeId n : held_list_) holder_[n] = kNoRobot;
  held_list_.clear();
  for (const RobotView& r : ctx.robots) {
    for (NodeId n : {r.at, r.leaving}) {
      if (n == kNoNode) continue;
      if (holder_[n] == kNoRobot) held_list_.push_back(n);
      holder_[n] = r.id;
    }
  }
  goal_distance_.assign(ctx.robots.size(), std::numeric_limits<double>::quiet_NaN());
  if (name_rank_.size() != ctx.robots.size()) {
    std::vector<RobotId> ids(ctx.robots.size());
    std::iota(ids.begin(), ids.end(), RobotId{0});
    std::sort(ids.begin(), ids.end(),
              [&](RobotId a, RobotId b) { return *ctx.robots[a].name < *ctx.robots[b].name; });
    name_rank_.assign(ids.size(), 0);
    for (std::size_t i = 0; i < ids.size(); ++i) name_rank_[ids[i]] = i;
  }
}

Groups BasePlanner::get_groups(const PlanningContext& ctx) const {
  Groups g;
  for (const RobotView& r : ctx.robots) {
    if (r.goal == kNoNode || (r.goal == r.at && !r.moving())) {
      g.inactive.push_back(r.id);
    } else if (!r.planned_for_task) {
      g.new_active.push_back(r.id);
    } else {
      g.active.push_back(r.id);
    }
  }
  return g;
}

bool BasePlanner::allow_routing(const RobotView& r) const {
  const std::size_t n = map().node_count();
  if (r.goal == kNoNode) return false;
  if (r.at == r.goal) return false;
  return r.at < n && r.goal < n;
}

std::optional<std::size_t> BasePlanner::optimal_route_from(const RobotView& r) {
  if (optimal_.size() != ctx_->robots.size()) optimal_.assign(ctx_->robots.size(), {});
  OptimalRoute& o = optimal_[r.id];
  if (o.goal == r.goal) {
    auto here = std::find(o.nodes.begin(), o.nodes.end(), r.at);
    if (here != o.nodes.end()) return static_cast<std::size_t>(here - o.nodes.begin());
  }
  o.goal = r.goal;
  o.nodes.clear();
  routing::SearchOptions so;
  so.permissions = r.permissions;
  so.speed = r.speed();
  if (auto route = search_->shortest(r.at, r.goal, so)) {
    o.nodes = std::move(route->nodes);
    return 0;
  }
  return std::nullopt;
}

std::span<const NodeId> BasePlanner::empty_map_route(const RobotView& r) {
  if (r.goal == kNoNode || r.goal == r.at) return {};
  const std::optional<std::size_t> from = optimal_route_from(r);
  if (!from) return {};
  return std::span<const NodeId>(optimal_[r.id].nodes).subspan(*from);
}

std::optional<routing::Route> BasePlanner::route_for_active(const RobotView& r,
                                                            const routing::NodeSet* blocked) {
  if (!allow_routing(r)) return std::nullopt;
  const std::optional<std::size_t> found = optimal_route_from(r);
  if (!found) return std::nullopt;  // unreachable even on the empty map
  const std::size_t from = *found;
  const std::vector<NodeId>& opt = optimal_[r.id].nodes;
  bool clear = true;
  if (blocked) {
    for (std::size_t i = from + 1; i < opt.size() && clear; ++i) clear = !blocked->contains(opt[i]);
  }
  if (clear) {
    routing::Route route;
    route.nodes.assign(opt.begin() + static_cast<std::ptrdiff_t>(from), opt.end());
    route.length = routing::route_length(map(), route.nodes);
    return route;
  }
  const bool plain = blocked == &held_ && !held_has_extra_ && instance_logged_;
  if (plain) {
    routing::Route reused;
    if (reuse_filtered(r, *blocked, reused)) return reused;
  }
  if (blocked == &held_ && !may_reach(r)) return std::nullopt;
  routing::SearchOptions so;
  so.metric = routing::CostMetric::kDistance;
  so.speed = r.speed();
  so.permissions = r.permissions;
  so.blocked = blocked;
  auto route = search_->shortest(r.at, r.goal, so);
  if (plain && route) remember_filtered(r, *route);
  return route;
}

void BasePlanner::log_freed_nodes() {
  instance_logged_ = true;
  const routing::NodeSet& now = sealed();
  for (NodeId v : sealed_list_) {
    if (!now.contains(v)) freed_log_.push_back({instance_, v});
  }
  sealed_list_.assign(held_list_.begin(), held_list_.end());
  sealed_list_.insert(sealed_list_.end(), deferral_reserved_.begin(), deferral_reserved_.end());
  auto old = std::find_if(freed_log_.begin(), freed_log_.end(),
                          [&](const Freed& f) { return f.instance + kFreedWindow > instance_; });
  freed_log_.erase(freed_log_.begin(), old);
}

bool BasePlanner::reuse_filtered(const RobotView& r, const routing::NodeSet& blocked,
                                 routing::Route& out) {
  if (filtered_.size() != ctx_->robots.size()) filtered_.assign(ctx_->robots.size(), {});
  FilteredRoute& c = filtered_[r.id];
  if (!c.valid || c.goal != r.goal || c.instance + kFreedWindow <= instance_) return false;
  // The robot must still be on the route; the node it is leaving, if any, must have been free
  // for it then (on the route, or its own node).
  const auto here = std::find(c.nodes.begin(), c.nodes.end(), r.at);
  if (here == c.nodes.end()) return false;
  if (r.leaving != kNoNode && r.leaving != c.own_at && r.leaving != c.own_leaving &&
      std::find(c.nodes.begin(), c.nodes.end(), r.leaving) == c.nodes.end())
    return false;
  const std::size_t from = static_cast<std::size_t>(here - c.nodes.begin());
  for (std::size_t i = from + 1; i < c.nodes.size(); ++i) {
    if (blocked.contains(c.nodes[i])) return false;  // blocked since
  }
  // Nodes have only been removed from the filtered map, or freed where they cannot help: the
  // route from here is still a shortest one (a route through a freed node f is at least
  // LB(at, f) + LB(f, goal) long).
  const double rest = c.length_to.back() - c.length_to[from];
  const map::Map& m = map();
  for (const Freed& f : freed_log_) {
    if (f.instance <= c.instance || f.node == c.own_at || f.node == c.own_leaving) continue;
    if (routing::distance_lower_bound(m, r.at, f.node) +
            routing::distance_lower_bound(m, f.node, r.goal) <
        rest - 1e-9)
      return false;
  }
  ++reused_filtered_;
  c.instance = instance_;  // shortest on this instance's map too
  c.own_at = r.at;
  c.own_leaving = r.leaving;
  out.nodes.assign(here, c.nodes.end());
  out.length = rest;
  return true;
}

void BasePlanner::remember_filtered(const RobotView& r, const routing::Route& route) {
  if (filtered_.size() != ctx_->robots.size()) filtered_.assign(ctx_->robots.size(), {});
  FilteredRoute& c = filtered_[r.id];
  c.valid = true;
  c.goal = r.goal;
  c.instance = instance_;
  c.own_at = r.at;
  c.own_leaving = r.leaving;
  c.nodes = route.nodes;
  c.length_to.assign(route.nodes.size(), 0.0);
  const map::Map& m = map();
  for (std::size_t i = 1; i < route.nodes.size(); ++i) {
    c.length_to[i] =
        c.length_to[i - 1] + m.edge(*m.find_edge(route.nodes[i - 1], route.nodes[i])).length;
  }
}

bool BasePlanner::may_reach(const RobotView& r) {
  const map::Map& m = map();
  if (!pieces_ready_) label_free_pieces();
  if (r.goal == r.at || r.goal == r.leaving) return true;
  const std::int32_t goal_piece = piece_[r.goal];
  if (goal_piece < 0) return false;  // held by another robot or reserved: blocked for r
  // Any route leaves r's own nodes into a piece next to them, and stays in it.
  for (NodeId own : {r.at, r.leaving}) {
    if (own == kNoNode) continue;
    for (NodeId nb : m.neighbours(own)) {
      if (piece_[nb] == goal_piece) return true;
    }
  }
  return false;
}

const routing::NodeSet& BasePlanner::sealed() {
  if (!sealed_ready_) {
    sealed_ready_ = true;
    const std::size_t n = map().node_count();
    if (sealed_.capacity() != n) sealed_.resize(n);
    sealed_.clear();
    for (NodeId v : held_list_) sealed_.insert(v);
    for (NodeId v : deferral_reserved_) sealed_.insert(v);
  }
  return sealed_;
}

void BasePlanner::label_free_pieces() {
  const map::Map& m = map();
  pieces_ready_ = true;
  piece_.assign(m.node_count(), -1);
  const routing::NodeSet& sealed_now = sealed();
  std::int32_t pieces = 0;
  std::vector<NodeId>& queue = piece_queue_;
  for (NodeId s = 0; s < m.node_count(); ++s) {
    if (piece_[s] >= 0 || sealed_now.contains(s)) continue;
    queue.assign(1, s);
    piece_[s] = pieces;
    for (std::size_t i = 0; i < queue.size(); ++i) {
      for (NodeId v : m.neighbours(queue[i])) {
        if (piece_[v] >= 0 || sealed_now.contains(v)) continue;
        piece_[v] = pieces;
        queue.push_back(v);
      }
    }
    ++pieces;
  }
}

const routing::NodeSet& BasePlanner::held_by_others(RobotId self, std::span<const NodeId> extra) {
  held_.clear();
  held_has_extra_ = !extra.empty();
  for (NodeId n : held_list_) {
    if (holder_[n] != self) held_.insert(n);
  }
  // With colliding planners two robots may hold one node; the robot's own nodes never block it.
  const RobotView& r = ctx_->robots[self];
  for (NodeId n : deferral_reserved_) held_.insert(n);
  for (NodeId n : extra) held_.insert(n);
  if (r.at != kNoNode) held_.erase(r.at);
  if (r.leaving != kNoNode) held_.erase(r.leaving);
  return held_;
}

double BasePlanner::distance_to_goal(const RobotView& r) {
  double& d = goal_distance_[r.id];
  if (std::isnan(d)) {
    d = std::numeric_limits<double>::infinity();
    if (r.goal != kNoNode) {
      if (const std::optional<std::size_t> from = optimal_route_from(r)) {
        const auto& nodes = optimal_[r.id].nodes;
        d = routing::route_length(map(), std::span<const NodeId>(nodes).subspan(*from)) +
            r.remaining_length;
      }
    }
  }
  return d;
}

std::vector<RobotId> BasePlanner::get_priorities(std::span<const RobotId> robots, Heuristic h,
                                                 const std::vector<std::vector<NodeId>>* routes,
                                                 NodeId target) {
  std::vector<std::pair<double, RobotId>> score;
  score.reserve(robots.size());
  for (RobotId id : robots) {
    const RobotView& r = ctx_->robots[id];
    double s = 0.0;
    switch (h) {
      case Heuristic::kName:
        s = static_cast<double>(name_rank_[id]);
        break;
      case Heuristic::kTaskStartTime:
        s = r.task_start_time;
        break;
      case Heuristic::kClosestFirst:
        s = distance_to_goal(r);
        break;
      case Heuristic::kDistanceToNode:
      case Heuristic::kTimeToNode: {
        const std::vector<NodeId>& route = (*routes)[id];
        if (h == Heuristic::kDistanceToNode) {
          s = routing::route_prefix_distance(map(), route, target) + r.remaining_length;
        } else {
          // max(eps, speed) as in the paper; per-edge limits make this a true arrival time.
          s = routing::route_prefix_time(map(), route, target, std::max(1e-6, r.speed())) +
              r.remaining_time;
        }
        break;
      }
    }
    score.emplace_back(s, id);
  }
  std::stable_sort(score.begin(), score.end(), [&](const auto& a, const auto& b) {
    if (a.first != b.first) return a.first < b.first;
    return name_rank_[a.second] < name_rank_[b.second];
  });
  std::vector<RobotId> out;
  out.reserve(score.size());
  for (auto& [s, id] : score) out.push_back(id);
  return out;
}

}  // namespace mrpp::planning
