#include "mrpp/planning/base_planner.hpp"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "base_planner_state.hpp"

namespace mrpp::planning {

BasePlanner::BasePlanner(DeferralParams deferral) : s_(std::make_unique<State>(deferral)) {}

void BasePlanner::set_stall_timeout(double s) {
  s_->deferral.set_stall_timeout(s);
}
double BasePlanner::stall_timeout() const {
  return s_->deferral.stall_timeout();
}
void BasePlanner::set_hold_max(double s) {
  s_->deferral.set_hold_max(s);
}
double BasePlanner::hold_max() const {
  return s_->deferral.hold_max();
}
BasePlanner::~BasePlanner() = default;

std::size_t BasePlanner::reused_filtered_routes() const {
  return s_->reused_filtered;
}
std::size_t BasePlanner::repeated_searches() const {
  return s_->repeated;
}
void BasePlanner::set_incremental(bool on) {
  s_->incremental = on;
  s_->memo.clear();
}
RobotId BasePlanner::holder(NodeId n) const {
  return s_->holder[n];
}
const PlanningContext& BasePlanner::ctx() const {
  return *s_->ctx;
}
routing::RouteSearch& BasePlanner::search() {
  return *s_->search;
}

void BasePlanner::State::clear_caches() {
  optimal.clear();
  filtered.clear();
  memo.clear();
  freed_log.clear();
  changed_log.clear();
  sealed_list.clear();
}

void BasePlanner::reset() {
  s_->deferral.reset();
  s_->clear_caches();
}

namespace {
thread_local std::vector<double>* cpu_times = nullptr;
double thread_cpu_us() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e6 + static_cast<double>(t.tv_nsec) * 1e-3;
}
}  // namespace

void BasePlanner::record_cpu_times(std::vector<double>* out) {
  cpu_times = out;
}

Plan BasePlanner::plan(const PlanningContext& ctx) {
  if (cpu_times) {
    std::vector<double>* out = cpu_times;
    const double t0 = thread_cpu_us();
    cpu_times = nullptr;
    Plan p = plan(ctx);
    cpu_times = out;
    out->push_back(thread_cpu_us() - t0);
    return p;
  }
  State& s = *s_;
  begin_instance(ctx);
  Plan plan;
  plan.paths.resize(ctx.robots.size());
  const DeferralResolver::DesiredRoute desired = [this](const RobotView& r) {
    return empty_map_route(r);
  };
  s.screened.assign(ctx.robots.begin(), ctx.robots.end());
  PlanningContext screened = ctx;
  if (screen(ctx, s.screened)) screened.robots = s.screened;
  DeferralResult deferred = s.deferral.update(screened, s.holder, *s.search, desired);
  s.effective = std::move(deferred.effective);
  s.deferral_reserved = std::move(deferred.reserved);
  for (auto& [id, path] : deferred.paths) plan.paths[id] = std::move(path);
  plan.deadlocks = std::move(deferred.deadlocks);
  plan.deferrals = std::move(deferred.deferrals);
  plan.prioritised = std::move(deferred.prioritised);
  const PlanningContext effective{ctx.map, ctx.time, s.effective};
  s.ctx = &effective;
  // The reserved nodes are known only now.
  s.pieces_ready = s.sealed_ready = s.held_base_ready = false;
  s.log_changes();
  plan_core(effective, plan);
  s.ctx = nullptr;
  return plan;
}

bool BasePlanner::screen(const PlanningContext&, std::vector<RobotView>&) {
  return false;
}

void BasePlanner::begin_instance(const PlanningContext& ctx) {
  State& s = *s_;
  s.ctx = &ctx;
  s.pieces_ready = s.sealed_ready = s.held_base_ready = false;
  s.instance_logged = false;
  ++s.instance;
  const map::Map& m = *ctx.map;
  if (s.sized_for != &m || s.holder.size() != m.node_count()) {
    s.sized_for = &m;
    s.search.emplace(m);
    s.holder.assign(m.node_count(), kNoRobot);
    s.held.resize(m.node_count());
    s.held_list.clear();
    s.filtered.clear();
    s.memo.clear();
    s.freed_log.clear();
    s.changed_log.clear();
    s.sealed_list.clear();
  }
  for (NodeId n : s.held_list) s.holder[n] = kNoRobot;
  s.held_list.clear();
  for (const RobotView& r : ctx.robots) {
    for (NodeId n : {r.at, r.leaving}) {
      if (n == kNoNode) continue;
      if (s.holder[n] == kNoRobot) s.held_list.push_back(n);
      s.holder[n] = r.id;
    }
  }
  s.goal_distance.assign(ctx.robots.size(), std::numeric_limits<double>::quiet_NaN());
  if (s.name_rank.size() != ctx.robots.size()) {
    std::vector<RobotId> ids(ctx.robots.size());
    std::iota(ids.begin(), ids.end(), RobotId{0});
    std::sort(ids.begin(), ids.end(),
              [&](RobotId a, RobotId b) { return *ctx.robots[a].name < *ctx.robots[b].name; });
    s.name_rank.assign(ids.size(), 0);
    for (std::size_t i = 0; i < ids.size(); ++i) s.name_rank[ids[i]] = i;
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

std::optional<std::size_t> BasePlanner::State::optimal_route_from(const RobotView& r) {
  if (optimal.size() != ctx->robots.size()) optimal.assign(ctx->robots.size(), {});
  OptimalRoute& o = optimal[r.id];
  if (o.goal == r.goal) {
    auto here = std::find(o.nodes.begin(), o.nodes.end(), r.at);
    if (here != o.nodes.end()) return static_cast<std::size_t>(here - o.nodes.begin());
  }
  o.goal = r.goal;
  o.nodes.clear();
  o.edges.clear();
  o.steps.clear();
  routing::SearchOptions so;
  so.permissions = r.permissions;
  so.speed = r.speed();
  if (auto route = search->shortest(r.at, r.goal, so)) {
    o.nodes = std::move(route->nodes);
    o.edges = std::move(route->edges);
    const map::Map& m = map();
    for (EdgeId e : o.edges) o.steps.push_back(m.edge(e).length);
    return 0;
  }
  return std::nullopt;
}

double BasePlanner::State::optimal_length_from(RobotId r, std::size_t from) const {
  double d = 0.0;  // summed from `from` on, as routing::route_length sums
  for (std::size_t i = from; i < optimal[r].steps.size(); ++i) d += optimal[r].steps[i];
  return d;
}

std::span<const NodeId> BasePlanner::empty_map_route(const RobotView& r) {
  if (r.goal == kNoNode || r.goal == r.at) return {};
  const std::optional<std::size_t> from = s_->optimal_route_from(r);
  if (!from) return {};
  return std::span<const NodeId>(s_->optimal[r.id].nodes).subspan(*from);
}

std::optional<routing::Route> BasePlanner::route_for_active(const RobotView& r,
                                                            const routing::NodeSet* blocked) {
  State& s = *s_;
  if (!allow_routing(r)) return std::nullopt;
  const std::optional<std::size_t> found = s.optimal_route_from(r);
  if (!found) return std::nullopt;  // unreachable even on the empty map
  const std::size_t from = *found;
  const State::OptimalRoute& opt = s.optimal[r.id];
  bool clear = true;
  if (blocked) {
    for (std::size_t i = from + 1; i < opt.nodes.size() && clear; ++i)
      clear = !blocked->contains(opt.nodes[i]);
  }
  if (clear) {
    routing::Route route;
    const auto at = static_cast<std::ptrdiff_t>(from);
    route.nodes.assign(opt.nodes.begin() + at, opt.nodes.end());
    route.edges.assign(opt.edges.begin() + at, opt.edges.end());
    route.length = s.optimal_length_from(r.id, from);
    return route;
  }
  const bool plain = blocked == &s.held && !s.held_has_extra && s.instance_logged;
  s.open_route = {};
  if (plain) {
    routing::Route reused;
    if (s.reuse_filtered(r, *blocked, reused)) return reused;
  }
  if (blocked == &s.held && !s.may_reach(r)) return std::nullopt;
  const bool memoised = plain && s.incremental;
  if (memoised) {
    if (const State::SearchMemo* hit = s.repeat_search(r)) {
      if (hit->answer) s.remember_filtered(r, *hit->answer);
      return hit->answer;
    }
  }
  routing::SearchOptions so;
  so.metric = routing::CostMetric::kDistance;
  so.speed = r.speed();
  so.permissions = r.permissions;
  so.blocked = blocked;
  if (!s.open_route.empty()) {
    so.upper_bound = s.open_route_length;
    so.bound_route = s.open_route;
  }
  State::SearchMemo* memo = nullptr;
  if (memoised) {
    if (s.memo.size() != ctx().robots.size()) s.memo.assign(ctx().robots.size(), {});
    memo = &s.memo[r.id];
    so.touched = &memo->touched;
  }
  auto route = s.search->shortest(r.at, r.goal, so);
  if (memo) {
    memo->valid = true;
    memo->instance = s.instance;
    memo->at = r.at;
    memo->leaving = r.leaving;
    memo->goal = r.goal;
    memo->permissions = r.permissions;
    memo->speed = r.speed();
    memo->answer = route;
  }
  if (plain && route) s.remember_filtered(r, *route);
  return route;
}

const BasePlanner::State::SearchMemo* BasePlanner::State::repeat_search(const RobotView& r) {
  if (r.id >= memo.size()) return nullptr;
  SearchMemo& c = memo[r.id];
  if (!c.valid || c.at != r.at || c.leaving != r.leaving || c.goal != r.goal ||
      c.permissions != r.permissions || c.speed != r.speed() || c.instance + kWindow <= instance)
    return nullptr;
  // Every node that entered or left the held-and-reserved set since: if the search read it, its
  // answer may differ now. The robot's own nodes are never blocked for it.
  auto since = std::upper_bound(changed_log.begin(), changed_log.end(), c.instance,
                                [](std::uint64_t i, const Change& ch) { return i < ch.instance; });
  for (auto it = since; it != changed_log.end(); ++it) {
    const NodeId v = it->node;
    if (v == r.at || v == r.leaving) continue;
    if ((c.touched[v >> 6] >> (v & 63)) & 1) {
      c.valid = false;
      return nullptr;
    }
  }
  c.instance = instance;
  ++repeated;
  return &c;
}

void BasePlanner::State::log_changes() {
  instance_logged = true;
  const routing::NodeSet& now = sealed();
  const std::size_t n = map().node_count();
  if (was_sealed.capacity() != n) was_sealed.resize(n);
  was_sealed.clear();
  for (NodeId v : sealed_list) {
    was_sealed.insert(v);
    if (!now.contains(v)) {
      freed_log.push_back({instance, v});
      changed_log.push_back({instance, v});
    }
  }
  sealed_list.assign(held_list.begin(), held_list.end());
  sealed_list.insert(sealed_list.end(), deferral_reserved.begin(), deferral_reserved.end());
  for (NodeId v : sealed_list) {
    if (!was_sealed.contains(v)) changed_log.push_back({instance, v});
  }
  for (std::vector<Change>* log : {&freed_log, &changed_log}) {
    auto old = std::find_if(log->begin(), log->end(),
                            [&](const Change& c) { return c.instance + kWindow > instance; });
    log->erase(log->begin(), old);
  }
}

bool BasePlanner::State::passable(NodeId f, const routing::NodeSet& blocked) const {
  // A route passes through f only from one unblocked neighbour to another (a shortest route is
  // simple): a freed node that is blocked again, or whose row is held on one side, is no way.
  if (blocked.contains(f)) return false;
  int open = 0;
  for (NodeId nb : map().neighbours(f)) {
    if (!blocked.contains(nb) && ++open == 2) return true;
  }
  return false;
}

bool BasePlanner::State::reuse_filtered(const RobotView& r, const routing::NodeSet& blocked,
                                        routing::Route& out) {
  if (filtered.size() != ctx->robots.size()) filtered.assign(ctx->robots.size(), {});
  FilteredRoute& c = filtered[r.id];
  if (!c.valid || c.goal != r.goal || c.instance + kWindow <= instance) return false;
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
  for (const Change& f : freed_log) {
    if (f.instance <= c.instance || f.node == c.own_at || f.node == c.own_leaving) continue;
    if (f.node != r.goal && !passable(f.node, blocked)) continue;
    if (routing::distance_lower_bound(m, r.at, f.node) +
            routing::distance_lower_bound(m, f.node, r.goal) <
        rest - 1e-9) {
      // Still open, so still an upper bound for the search that decides.
      open_route_length = rest;
      open_route = std::span<const NodeId>(c.nodes).subspan(from);
      return false;
    }
  }
  ++reused_filtered;
  c.instance = instance;  // shortest on this instance's map too
  c.own_at = r.at;
  c.own_leaving = r.leaving;
  out.nodes.assign(here, c.nodes.end());
  out.edges.assign(c.edges.begin() + static_cast<std::ptrdiff_t>(from), c.edges.end());
  out.length = rest;
  return true;
}

void BasePlanner::State::remember_filtered(const RobotView& r, const routing::Route& route) {
  if (filtered.size() != ctx->robots.size()) filtered.assign(ctx->robots.size(), {});
  FilteredRoute& c = filtered[r.id];
  c.valid = true;
  c.goal = r.goal;
  c.instance = instance;
  c.own_at = r.at;
  c.own_leaving = r.leaving;
  c.nodes = route.nodes;
  c.edges = route.edges;
  c.length_to.assign(route.nodes.size(), 0.0);
  const map::Map& m = map();
  for (std::size_t i = 1; i < route.nodes.size(); ++i)
    c.length_to[i] = c.length_to[i - 1] + m.edge(route.edges[i - 1]).length;
}

bool BasePlanner::State::may_reach(const RobotView& r) {
  const map::Map& m = map();
  if (!pieces_ready) label_free_pieces();
  if (r.goal == r.at || r.goal == r.leaving) return true;
  const std::int32_t goal_piece = piece[r.goal];
  if (goal_piece < 0) return false;  // held by another robot or reserved: blocked for r
  // Any route leaves r's own nodes into a piece next to them, and stays in it.
  for (NodeId own : {r.at, r.leaving}) {
    if (own == kNoNode) continue;
    for (NodeId nb : m.neighbours(own)) {
      if (piece[nb] == goal_piece) return true;
    }
  }
  return false;
}

const routing::NodeSet& BasePlanner::State::sealed() {
  if (!sealed_ready) {
    sealed_ready = true;
    const std::size_t n = map().node_count();
    if (sealed_set.capacity() != n) sealed_set.resize(n);
    sealed_set.clear();
    for (NodeId v : held_list) sealed_set.insert(v);
    for (NodeId v : deferral_reserved) sealed_set.insert(v);
  }
  return sealed_set;
}

void BasePlanner::State::label_free_pieces() {
  const map::Map& m = map();
  pieces_ready = true;
  piece.assign(m.node_count(), -1);
  const routing::NodeSet& sealed_now = sealed();
  std::int32_t pieces = 0;
  std::vector<NodeId>& queue = piece_queue;
  for (NodeId s = 0; s < m.node_count(); ++s) {
    if (piece[s] >= 0 || sealed_now.contains(s)) continue;
    queue.assign(1, s);
    piece[s] = pieces;
    for (std::size_t i = 0; i < queue.size(); ++i) {
      for (NodeId v : m.neighbours(queue[i])) {
        if (piece[v] >= 0 || sealed_now.contains(v)) continue;
        piece[v] = pieces;
        queue.push_back(v);
      }
    }
    ++pieces;
  }
}

const routing::NodeSet& BasePlanner::held_by_others(RobotId self, std::span<const NodeId> extra) {
  return s_->held_by_others(self, extra);
}

const routing::NodeSet& BasePlanner::State::held_by_others(RobotId self,
                                                           std::span<const NodeId> extra) {
  // The set is built once per instance (every held and reserved node) and each call only undoes
  // the last call's extra and own nodes and applies its own: not a rebuild per robot. A node
  // held by `self` alone is one of its own nodes, which are taken out anyway.
  if (!held_base_ready) {
    held_base_ready = true;
    held.clear();
    for (NodeId n : held_list) held.insert(n);
    for (NodeId n : deferral_reserved) held.insert(n);
  } else {
    for (NodeId n : held_removed) held.insert(n);
    for (NodeId n : held_added) held.erase(n);
  }
  held_added.clear();
  held_removed.clear();
  held_has_extra = !extra.empty();
  for (NodeId n : extra) {
    if (!held.contains(n)) {
      held.insert(n);
      held_added.push_back(n);
    }
  }
  // With colliding planners two robots may hold one node; the robot's own nodes never block it.
  const RobotView& r = ctx->robots[self];
  for (NodeId n : {r.at, r.leaving}) {
    if (n != kNoNode && held.contains(n)) {
      held.erase(n);
      held_removed.push_back(n);
    }
  }
  return held;
}

double BasePlanner::distance_to_goal(const RobotView& r) {
  State& s = *s_;
  double& d = s.goal_distance[r.id];
  if (std::isnan(d)) {
    d = std::numeric_limits<double>::infinity();
    if (r.goal != kNoNode) {
      if (const std::optional<std::size_t> from = s.optimal_route_from(r))
        d = s.optimal_length_from(r.id, *from) + r.remaining_length;
    }
  }
  return d;
}

std::vector<RobotId> BasePlanner::get_priorities(std::span<const RobotId> robots, Heuristic h,
                                                 const std::vector<std::vector<NodeId>>* routes,
                                                 NodeId target) {
  const std::vector<std::size_t>& name_rank = s_->name_rank;
  std::vector<std::pair<double, RobotId>> score;
  score.reserve(robots.size());
  for (RobotId id : robots) {
    const RobotView& r = ctx().robots[id];
    double s = 0.0;
    switch (h) {
      case Heuristic::kName:
        s = static_cast<double>(name_rank[id]);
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
    return name_rank[a.second] < name_rank[b.second];
  });
  std::vector<RobotId> out;
  out.reserve(score.size());
  for (auto& [s, id] : score) out.push_back(id);
  return out;
}

}  // namespace mrpp::planning
