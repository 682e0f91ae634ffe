#include "mrpp/planning/deferral.hpp"

#include <algorithm>
#include <limits>
#include <queue>

namespace mrpp::planning {

std::vector<ParamSpec> deferral_param_specs(bool reserve_way_default) {
  return {
      {"deferral",
       ParamType::kBool,
       "true",
       "detect deadlocks and move a robot aside (spatial deferral)",
       {}},
      {"cycle_confirm_s",
       ParamType::kDouble,
       "5",
       "s a wait-for cycle of idle robots must last to count as a deadlock",
       {}},
      {"stall_timeout_s",
       ParamType::kDouble,
       "60",
       "s a robot may stand behind an idle robot before that counts as a deadlock",
       {}},
      {"hold_max_s",
       ParamType::kDouble,
       "60",
       "s at most a deferred robot holds its side node",
       {}},
      {"reserve_way",
       ParamType::kBool,
       reserve_way_default ? "true" : "false",
       "a prioritised robot whose way is held reserves the free rest of it while it waits",
       {}},
  };
}

DeferralParams deferral_params_from(const ParamValues& v) {
  DeferralParams p;
  p.enabled = v.get_bool("deferral");
  p.cycle_confirm_s = v.get_double("cycle_confirm_s");
  p.stall_timeout_s = v.get_double("stall_timeout_s");
  p.hold_max_s = v.get_double("hold_max_s");
  p.reserve_way = v.get_bool("reserve_way");
  return p;
}

std::span<const NodeId> DeferralResolver::desired_route(const RobotView& r) {
  if (!desired_ok_[r.id]) {
    desired_ok_[r.id] = 1;
    desired_[r.id] = (*desired_fn_)(r);
  }
  return desired_[r.id];
}

NodeId DeferralResolver::find_side_node(const RobotView& r, const std::vector<RobotId>& holder,
                                        const routing::NodeSet& avoid, const PlanningContext& ctx,
                                        double& distance) {
  // Dijkstra from the robot over its sub-graph through free nodes; the first acceptable node
  // settled is the nearest.
  const map::Map& m = *ctx.map;
  visited_.clear();
  using Item = std::pair<double, NodeId>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  queue.emplace(r.remaining_length, r.at);
  while (!queue.empty()) {
    auto [d, u] = queue.top();
    queue.pop();
    if (visited_.contains(u)) continue;
    visited_.insert(u);
    if (u != r.at && !avoid.contains(u) && goal_owner_[u] == kNoRobot) {
      distance = d;
      return u;
    }
    for (EdgeId e : m.out_edges(u)) {
      const NodeId v = m.edge(e).to;
      if (!r.permissions->allows(e) || visited_.contains(v)) continue;
      if (holder[v] != kNoRobot && holder[v] != r.id) continue;
      queue.emplace(d + m.edge(e).length, v);
    }
  }
  return kNoNode;
}

bool DeferralResolver::done(const Deferral& d, const RobotView& r,
                            const PlanningContext& ctx) const {
  if (d.arrived_at < 0.0) return ctx.time - d.since > params_.give_up_s;
  if (ctx.time - d.arrived_at >= params_.hold_max_s) return true;
  // Resume once no beneficiary's way still crosses this robot's own way to its goal.
  const std::span<const NodeId> mine = desired_[r.id];
  for (RobotId b : d.beneficiaries) {
    const RobotView& bv = ctx.robots[b];
    if (bv.task_start_time > d.since) continue;  // it has finished the task it was blocked on
    const std::span<const NodeId> theirs = desired_[b];
    for (NodeId n : theirs) {
      if (std::find(mine.begin(), mine.end(), n) != mine.end()) return false;
    }
  }
  return true;
}

void DeferralResolver::update(const PlanningContext& ctx, const std::vector<RobotId>& holder,
                              routing::RouteSearch& search, const DesiredRoute& desired,
                              std::vector<RobotView>& effective, std::vector<NodeId>& reserved,
                              Plan& plan) {
  desired_fn_ = &desired;
  const std::size_t n = ctx.robots.size();
  const map::Map& m = *ctx.map;
  const double t = ctx.time;
  effective.assign(ctx.robots.begin(), ctx.robots.end());
  reserved.clear();
  if (!params_.enabled) return;
  deferred_.resize(n);
  priority_.resize(n);
  desired_.resize(n);
  desired_ok_.assign(n, 0);
  if (avoid_.capacity() != m.node_count()) {
    avoid_.resize(m.node_count());
    visited_.resize(m.node_count());
  }
  goal_owner_.assign(m.node_count(), kNoRobot);
  for (const RobotView& r : ctx.robots) {
    if (r.goal != kNoNode) goal_owner_[r.goal] = r.id;
  }

  // 1. Deferrals under way: note arrival at the side node; end the finished ones.
  for (RobotId id = 0; id < n; ++id) {
    Deferral& d = deferred_[id];
    if (!d.active) continue;
    const RobotView& r = ctx.robots[id];
    if (!r.moving() && r.at == d.side && d.arrived_at < 0.0) d.arrived_at = t;
    desired_route(r);
    for (RobotId b : d.beneficiaries) desired_route(ctx.robots[b]);
    if (done(d, r, ctx)) d.active = false;
  }

  // 2. Detection: idle robots and whom they wait for.
  auto idle_for = [&](const RobotView& r) {
    if (r.moving() || r.goal == kNoNode || r.goal == r.at || is_deferred(r.id)) return -1.0;
    return t - r.idle_since;
  };
  std::vector<std::vector<RobotId>> waits(n);
  for (RobotId id = 0; id < n; ++id) {
    const RobotView& r = ctx.robots[id];
    if (idle_for(r) < params_.cycle_confirm_s) continue;
    const std::span<const NodeId> route = desired_route(r);
    for (std::size_t k = 1; k < route.size(); ++k) {
      const RobotId h = holder[route[k]];
      if (h != kNoRobot && h != id &&
          std::find(waits[id].begin(), waits[id].end(), h) == waits[id].end())
        waits[id].push_back(h);
    }
  }
  std::vector<char> handled(n, 0);
  for (RobotId id = 0; id < n; ++id) handled[id] = is_deferred(id);

  auto resolve = [&](const std::vector<RobotId>& group, const std::vector<RobotId>& candidates,
                     const char* kind) {
    // Avoid every group member's way, the nodes others hold, and everybody's goals.
    NodeId best_side = kNoNode;
    RobotId best = kNoRobot;
    for (int strict = 1; strict >= 0 && best == kNoRobot; --strict) {
      double best_d = std::numeric_limits<double>::infinity();
      for (RobotId c : candidates) {
        const RobotView& cv = ctx.robots[c];
        if (cv.moving()) continue;
        avoid_.clear();
        for (RobotId g : group) {
          if (!strict && g == c) continue;  // relaxed: only the others' ways
          for (NodeId x : desired_route(ctx.robots[g])) avoid_.insert(x);
        }
        double d = 0.0;
        const NodeId side = find_side_node(cv, holder, avoid_, ctx, d);
        if (side != kNoNode && d < best_d) {
          best_d = d;
          best = c;
          best_side = side;
        }
      }
    }
    DeadlockReport report{kind, group, best == kNoRobot ? "" : "deferral"};
    plan.deadlocks.push_back(report);
    for (RobotId g : group) handled[g] = 1;
    if (best == kNoRobot) return;
    Deferral& d = deferred_[best];
    d.active = true;
    d.side = best_side;
    d.since = t;
    d.arrived_at = -1.0;
    d.beneficiaries.clear();
    for (RobotId g : group) {
      if (g != best) d.beneficiaries.push_back(g);
    }
    plan.deferrals.emplace_back(best, best_side);
  };

  // Wait-for cycles among idle robots (DFS with colours).
  std::vector<int> colour(n, 0);
  std::vector<RobotId> stack;
  for (RobotId s = 0; s < n; ++s) {
    if (colour[s] || waits[s].empty() || handled[s]) continue;
    std::vector<std::pair<RobotId, std::size_t>> dfs{{s, 0}};
    colour[s] = 1;
    stack = {s};
    while (!dfs.empty()) {
      auto& [u, i] = dfs.back();
      if (i < waits[u].size()) {
        const RobotId v = waits[u][i++];
        if (handled[v] || idle_for(ctx.robots[v]) < params_.cycle_confirm_s) continue;
        if (colour[v] == 1) {
          auto from = std::find(stack.begin(), stack.end(), v);
          std::vector<RobotId> cycle(from, stack.end());
          resolve(cycle, cycle, "cycle");
          break;
        }
        if (colour[v] == 0) {
          colour[v] = 1;
          stack.push_back(v);
          dfs.emplace_back(v, 0);
        }
      } else {
        colour[u] = 2;
        stack.pop_back();
        dfs.pop_back();
      }
    }
  }
  // Long stalls behind a robot that stands still (idle, or parked with nothing to do), and
  // priority for the starved.
  bool priority_taken = false;
  for (RobotId id = 0; id < n; ++id) {
    Priority& p = priority_[id];
    if (p.active && (ctx.robots[id].task_start_time != p.task_start || is_deferred(id)))
      p.active = false;
    priority_taken = priority_taken || p.active;
  }
  std::vector<RobotId> by_idle(n);
  for (RobotId id = 0; id < n; ++id) by_idle[id] = id;
  std::stable_sort(by_idle.begin(), by_idle.end(), [&](RobotId a, RobotId b) {
    return ctx.robots[a].idle_since < ctx.robots[b].idle_since;  // longest idle first
  });
  // Candidates for priority, longest idle first: starved robots (nobody stands in their way, yet
  // the others' routes keep taking it), robots that have waited twice the timeout behind robots
  // that keep moving, and robots still stalled after twice the timeout (newcomers whose goals lie
  // in the dead-end row it is trapped in keep taking its way).
  struct Candidate {
    RobotId id;
    bool starved;
  };
  std::vector<Candidate> candidates;
  for (RobotId id : by_idle) {
    if (handled[id] || idle_for(ctx.robots[id]) < params_.stall_timeout_s) continue;
    const bool long_wait = idle_for(ctx.robots[id]) >= 2.0 * params_.stall_timeout_s;
    // Only robots that stand still themselves: one that is making progress will clear the way.
    std::vector<RobotId> blockers;
    for (RobotId b : waits[id]) {
      const RobotView& bv = ctx.robots[b];
      const bool parked = !bv.moving() && (bv.goal == kNoNode || bv.goal == bv.at);
      if (handled[b] || is_deferred(b)) continue;
      if (parked || idle_for(bv) >= params_.cycle_confirm_s) blockers.push_back(b);
    }
    if (blockers.empty()) {
      if (waits[id].empty() || long_wait) candidates.push_back({id, true});
      continue;
    }
    std::vector<RobotId> group{id};
    group.insert(group.end(), blockers.begin(), blockers.end());
    // Any of them may make way, the stalled robot too: sending it aside also clears whatever
    // else it stands in the way of (measured: better than moving blockers only).
    resolve(group, group, "stall");
    if (long_wait) candidates.push_back({id, false});
  }
  // One at a time: several at once would be prioritised planning in id order all over again.
  // Not a robot whose goal lies on another candidate's way: parked there after its task it would
  // trap that robot (deeper in a dead-end row, say) for as long again; the other goes first.
  std::erase_if(candidates, [&](const Candidate& c) { return is_deferred(c.id); });
  if (!priority_taken && !candidates.empty()) {
    auto traps_another = [&](RobotId x) {
      for (const Candidate& c : candidates) {
        if (c.id == x) continue;
        const std::span<const NodeId> way = desired_route(ctx.robots[c.id]);
        if (std::find(way.begin(), way.end(), ctx.robots[x].goal) != way.end()) return true;
      }
      return false;
    };
    Candidate chosen = candidates.front();
    for (const Candidate& c : candidates) {
      if (!traps_another(c.id)) {
        chosen = c;
        break;
      }
    }
    priority_[chosen.id] = {true, ctx.robots[chosen.id].task_start_time};
    if (chosen.starved) plan.deadlocks.push_back({"starved", {chosen.id}, "priority"});
    plan.prioritised.push_back(chosen.id);
  }

  // 3. Deferred robots, then starved ones: no goal for the planner; routed first (to the side
  // node, or to the goal), and that route is reserved against everyone else.
  std::vector<RobotId> first;
  for (RobotId id = 0; id < n; ++id) {
    if (is_deferred(id)) first.push_back(id);
  }
  for (RobotId id = 0; id < n; ++id) {
    if (priority_[id].active) first.push_back(id);
  }
  for (RobotId id : first) {
    const NodeId target = is_deferred(id) ? deferred_[id].side : ctx.robots[id].goal;
    RobotView& e = effective[id];
    e.goal = kNoNode;
    if (e.at == target || target == kNoNode) continue;
    avoid_.clear();
    for (NodeId x : reserved) avoid_.insert(x);
    for (RobotId o = 0; o < n; ++o) {
      if (o == id) continue;
      for (NodeId x : {ctx.robots[o].at, ctx.robots[o].leaving}) {
        if (x != kNoNode) avoid_.insert(x);
      }
    }
    routing::SearchOptions so;
    so.permissions = e.permissions;
    so.blocked = &avoid_;
    if (auto route = search.shortest(e.at, target, so)) {
      reserved.insert(reserved.end(), route->nodes.begin(), route->nodes.end());
      plan.paths[id] = std::move(route->nodes);
    } else if (!is_deferred(id) && params_.reserve_way) {
      // A prioritised robot whose way is held right now waits, but newcomers must not take the
      // free rest of it meanwhile (the holders may still leave it: their own nodes stay free).
      for (NodeId x : desired_route(ctx.robots[id])) {
        if (!avoid_.contains(x)) reserved.push_back(x);
      }
    }
  }
}

}  // namespace mrpp::planning
