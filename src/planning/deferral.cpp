#include "mrpp/planning/deferral.hpp"

#include <algorithm>
#include <limits>
#include <queue>

namespace mrpp::planning {

const ParamDeclarations<DeferralParams>& deferral_declarations() {
  using P = DeferralParams;
  static const ParamDeclarations<P> d = [] {
    ParamDeclarations<P> t;
    t.declare_bool("deferral", &P::enabled,
                   "detect deadlocks and move a robot aside (spatial deferral)");
    t.declare_double("cycle_confirm_s", &P::cycle_confirm_s,
                     "s a wait-for cycle of idle robots must last to count as a deadlock");
    t.declare_double("stall_timeout_s", &P::stall_timeout_s,
                     "s a robot may stand behind an idle robot before that counts as a deadlock");
    t.declare_double("hold_max_s", &P::hold_max_s,
                     "s at most a deferred robot holds its side node");
    t.declare_double(
        "defer_memory_s", &P::memory_s,
        "s a deferral is remembered: the robot is not sent back to the node it was sent from");
    t.declare_bool(
        "defer_root_blocker", &P::root_blocker,
        "send aside the robot whose move frees the most waiting robots (false: the one with the "
        "nearest side node)");
    t.declare_bool(
        "defer_never_deeper", &P::never_deeper,
        "never send a robot deeper into the dead-end row it stands in, unless its goal lies there");
    t.declare_double("defer_deeper_penalty_m", &P::deeper_penalty_m,
                     "m: with defer_never_deeper, a deeper side node is still taken when it is "
                     "nearer than any other by more than this (0: never)",
                     0.0);
    t.declare_bool(
        "defer_off_all_ways", &P::keep_off_all_ways,
        "a robot sent aside never parks on any waiting robot's way (false: if it must, only off "
        "the deadlocked robots' ways)");
    t.declare_bool(
        "defer_waited_first", &P::waited_first,
        "send aside a robot nobody waits for only when no robot waited for can go, and never "
        "deeper into its own dead-end row");
    t.declare_bool(
        "hold_row_mouth", &P::hold_row_mouth,
        "a robot may not enter a dead-end row while a robot inside must come out past it: it "
        "waits short of that robot's way, or is sent aside off it");
    t.declare_bool(
        "hold_single_track", &P::hold_single_track,
        "the row-mouth hold on every single-track stretch (through rows, headland stretches), "
        "not only dead-end rows");
    t.declare_double(
        "priority_age_s", &P::priority_age_s,
        "s: the robot with the oldest task, once older than this, is planned first with its way "
        "reserved (0: off)",
        0.0);
    t.declare_double("priority_lapse_s", &P::priority_lapse_s,
                     "s: a prioritised robot that has not moved for this long loses priority "
                     "and is not given it again for as long (0: off)",
                     0.0);
    t.declare_bool(
        "reserve_way", &P::reserve_way,
        "a prioritised robot whose way is held reserves the free rest of it while it waits");
    return t;
  }();
  return d;
}

DeferralParams registry_deferral_defaults() {
  DeferralParams p;
  p.reserve_way = false;
  return p;
}

void DeferralResolver::index_dead_ends(const map::Map& m) {
  indexed_for_ = &m;
  dead_end_of_.assign(m.node_count(), -1);
  dead_end_depth_.assign(m.node_count(), 0);
  corridor_of_.assign(m.node_count(), -1);
  corridor_dead_.assign(m.corridors().size(), 0);
  zone_owner_.assign(m.node_count(), kNoRobot);
  zone_nodes_.clear();
  int rows = 0;
  for (std::size_t ci = 0; ci < m.corridors().size(); ++ci) {
    const map::Corridor& c = m.corridors()[ci];
    for (NodeId v : c.nodes) corridor_of_[v] = static_cast<int>(ci);
    // A dead-end row, but not a closed ring: it has no dead end to be deeper towards (the
    // corridor planner's tables do count one as a row).
    if (!c.dead_end_row() || c.ring()) continue;
    const bool dead_b = c.dead_at_b();  // its mouth is end_a: nodes run from the mouth
    corridor_dead_[ci] = 1;
    const int row = rows++;
    for (std::size_t k = 0; k < c.nodes.size(); ++k) {
      const std::size_t from_mouth = dead_b ? k : c.nodes.size() - 1 - k;
      dead_end_of_[c.nodes[k]] = row;
      dead_end_depth_[c.nodes[k]] = static_cast<int>(from_mouth) + 1;
    }
  }
}

std::span<const NodeId> DeferralResolver::desired_route(const RobotView& r) {
  if (!desired_ok_[r.id]) {
    desired_ok_[r.id] = 1;
    desired_[r.id] = (*desired_fn_)(r);
  }
  return desired_[r.id];
}

double DeferralResolver::idle_for(const RobotView& r) const {
  if (r.moving() || r.goal == kNoNode || r.goal == r.at || is_deferred(r.id)) return -1.0;
  return ctx_->time - r.idle_since;
}

bool DeferralResolver::deeper_in_own_dead_end(const RobotView& r, NodeId n,
                                              bool never_deeper) const {
  const int row = dead_end_of_[r.at];
  if (!params_.never_deeper && !never_deeper) return false;
  if (row < 0 || dead_end_of_[n] != row) return false;
  if (r.goal != kNoNode && dead_end_of_[r.goal] == row) return false;
  if (dead_end_depth_[n] <= dead_end_depth_[r.at]) return false;
  return never_deeper || !deeper_allowed_;
}

bool DeferralResolver::recently_left(const RobotView& r, NodeId n) const {
  if (r.id >= history_.size()) return false;
  for (const Sent& s : history_[r.id]) {
    if (ctx_->time - s.at > params_.memory_s) continue;
    if (s.from == n || (s.from == r.at && s.to == n) || (s.to == r.at && s.from == n)) return true;
  }
  return false;
}

std::pair<int, int> DeferralResolver::frees(RobotId r) const {
  // Who waits for r (direct), and who waits for r or for someone waiting for r (reverse
  // reachability in the wait-for graph).
  const std::size_t n = waits_.size();
  auto waits_for = [&](RobotId w, RobotId x) {
    return std::find(waits_[w].begin(), waits_[w].end(), x) != waits_[w].end();
  };
  int direct = 0;
  for (RobotId w = 0; w < n; ++w) direct += waits_for(w, r);
  std::vector<char> seen(n, 0);
  std::vector<RobotId> todo{r};
  seen[r] = 1;
  int through = 0;
  while (!todo.empty()) {
    const RobotId x = todo.back();
    todo.pop_back();
    for (RobotId w = 0; w < n; ++w) {
      if (seen[w] || !waits_for(w, x)) continue;
      seen[w] = 1;
      ++through;
      todo.push_back(w);
    }
  }
  return {direct, through};
}

DeferralResolver::SideNode DeferralResolver::find_side_node(const RobotView& r, bool never_deeper) {
  // Dijkstra from the robot over its sub-graph through free nodes; the first acceptable node
  // settled is the nearest.
  const map::Map& m = *ctx_->map;
  const std::vector<RobotId>& holder = *holder_;
  visited_.clear();
  using Item = std::pair<double, NodeId>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  queue.emplace(r.remaining_length, r.at);
  while (!queue.empty()) {
    auto [d, u] = queue.top();
    queue.pop();
    if (visited_.contains(u)) continue;
    visited_.insert(u);
    if (u != r.at && !avoid_.contains(u) && goal_owner_[u] == kNoRobot &&
        !deeper_in_own_dead_end(r, u, never_deeper) && !recently_left(r, u))
      return {u, d};
    for (EdgeId e : m.out_edges(u)) {
      const NodeId v = m.edge(e).to;
      if (!r.permissions->allows(e) || visited_.contains(v)) continue;
      if (holder[v] != kNoRobot && holder[v] != r.id) continue;
      queue.emplace(d + m.edge(e).length, v);
    }
  }
  return {};
}

bool DeferralResolver::done(const Deferral& d, const RobotView& r) const {
  const double t = ctx_->time;
  if (d.arrived_at < 0.0) return t - d.since > params_.give_up_s;
  if (t - d.arrived_at >= params_.hold_max_s) return true;
  // Resume once no beneficiary's way still crosses this robot's own way to its goal.
  const std::span<const NodeId> mine = desired_[r.id];
  for (RobotId b : d.beneficiaries) {
    const RobotView& bv = ctx_->robots[b];
    if (bv.task_start_time > d.since) continue;  // it has finished the task it was blocked on
    const std::span<const NodeId> theirs = desired_[b];
    for (NodeId n : theirs) {
      if (std::find(mine.begin(), mine.end(), n) != mine.end()) return false;
    }
  }
  return true;
}

void DeferralResolver::begin(const PlanningContext& ctx, const DesiredRoute& desired) {
  ctx_ = &ctx;
  desired_fn_ = &desired;
  const std::size_t n = ctx.robots.size();
  const map::Map& m = *ctx.map;
  if (indexed_for_ != &m || dead_end_of_.size() != m.node_count()) index_dead_ends(m);
  deferred_.resize(n);
  priority_.resize(n);
  history_.resize(n);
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
  for (std::vector<Sent>& h : history_) {
    std::erase_if(h, [&](const Sent& s) { return ctx.time - s.at > params_.memory_s; });
  }
}

void DeferralResolver::end_finished_deferrals() {
  const double t = ctx_->time;
  for (RobotId id = 0; id < deferred_.size(); ++id) {
    Deferral& d = deferred_[id];
    if (!d.active) continue;
    const RobotView& r = ctx_->robots[id];
    if (!r.moving() && r.at == d.side && d.arrived_at < 0.0) d.arrived_at = t;
    desired_route(r);
    for (RobotId b : d.beneficiaries) desired_route(ctx_->robots[b]);
    if (done(d, r)) d.active = false;
  }
}

void DeferralResolver::build_wait_for() {
  const std::size_t n = ctx_->robots.size();
  const std::vector<RobotId>& holder = *holder_;
  waits_.resize(n);
  for (RobotId id = 0; id < n; ++id) {
    waits_[id].clear();
    const RobotView& r = ctx_->robots[id];
    if (idle_for(r) < params_.cycle_confirm_s) continue;
    const std::span<const NodeId> route = desired_route(r);
    for (std::size_t k = 1; k < route.size(); ++k) {
      const RobotId h = holder[route[k]];
      if (h != kNoRobot && h != id &&
          std::find(waits_[id].begin(), waits_[id].end(), h) == waits_[id].end())
        waits_[id].push_back(h);
    }
  }
  handled_.assign(n, 0);
  for (RobotId id = 0; id < n; ++id) handled_[id] = is_deferred(id);
}

void DeferralResolver::resolve(const std::vector<RobotId>& group, DeadlockKind kind,
                               DeferralResult& out) {
  const PlanningContext& ctx = *ctx_;
  // Never park on a waiting robot's way, nor on the side node or route of a deferral under way.
  // First try to keep off the mover's own way too (it need not come back across its side node),
  // then allow it.
  struct Choice {
    RobotId robot = kNoRobot;
    SideNode side;
    std::pair<int, int> frees{-1, -1};
  };
  // Tiers, strictest first: off every waiting robot's way and the mover's own; off every waiting
  // robot's way; and, only where `keep_off_all_ways` is off, off the deadlock's robots' ways.
  Choice best;
  const int last_tier = params_.keep_off_all_ways ? 1 : 2;
  for (int tier = 0; tier <= last_tier && best.robot == kNoRobot; ++tier) {
    for (RobotId c : group) {
      const RobotView& cv = ctx.robots[c];
      if (cv.moving()) continue;
      avoid_.clear();
      for (const RobotView& w : ctx.robots) {
        if (w.id == c ? tier > 0 : tier == 2 || idle_for(w) <= 0.0) continue;
        for (NodeId x : desired_route(w)) avoid_.insert(x);
      }
      for (RobotId g : group) {  // the deadlock's robots are waiting however long they stood
        if (g == c) continue;
        for (NodeId x : desired_route(ctx.robots[g])) avoid_.insert(x);
      }
      for (const Deferral& d : deferred_) {
        if (d.active) avoid_.insert(d.side);
      }
      for (NodeId x : out.reserved) avoid_.insert(x);
      // A robot nobody waits for frees nobody by moving: only when no robot that is waited for
      // can make way is it sent aside, and never deeper into its own dead-end row (that only
      // lengthens its way out, and the robots entering behind it trap it for longer).
      const std::pair<int, int> waited = frees(c);
      const bool frees_nobody = params_.waited_first && waited.first == 0;
      const SideNode side = side_node_for_deadlock(cv, frees_nobody);
      if (side.node == kNoNode) continue;
      // Without root_blocker, of the robots that free somebody the nearest side node wins.
      const std::pair<int, int> f =
          params_.root_blocker ? waited : std::pair<int, int>{frees_nobody ? 0 : 1, 0};
      if (f > best.frees || (f == best.frees && side.distance < best.side.distance))
        best = {c, side, f};
    }
  }
  DeadlockReport report{
      kind, group,
      best.robot == kNoRobot ? DeadlockResolution::kNone : DeadlockResolution::kDeferral,
      best.robot == kNoRobot};
  out.deadlocks.push_back(std::move(report));
  for (RobotId g : group) handled_[g] = 1;
  if (best.robot == kNoRobot) return;
  Deferral& d = deferred_[best.robot];
  d.active = true;
  d.side = best.side.node;
  d.since = ctx.time;
  d.arrived_at = -1.0;
  d.beneficiaries.clear();
  for (RobotId g : group) {
    if (g != best.robot) d.beneficiaries.push_back(g);
  }
  if (params_.memory_s > 0.0)
    history_[best.robot].push_back({ctx.robots[best.robot].at, best.side.node, ctx.time});
  out.deferrals.emplace_back(best.robot, best.side.node);
}

bool DeferralResolver::send_aside(RobotId b, const std::vector<RobotId>& beneficiaries,
                                  DeferralResult& out) {
  const RobotView& bv = ctx_->robots[b];
  for (const Deferral& d : deferred_) {
    if (d.active) avoid_.insert(d.side);
  }
  for (NodeId x : out.reserved) avoid_.insert(x);
  const SideNode side = find_side_node(bv, true);
  if (side.node == kNoNode) return false;
  Deferral& d = deferred_[b];
  d.active = true;
  d.side = side.node;
  d.since = ctx_->time;
  d.arrived_at = -1.0;
  d.beneficiaries = beneficiaries;
  if (params_.memory_s > 0.0) history_[b].push_back({bv.at, side.node, ctx_->time});
  out.deferrals.emplace_back(b, side.node);
  handled_[b] = 1;
  return true;
}

void DeferralResolver::resolve_cycles(DeferralResult& out) {
  // Wait-for cycles among idle robots (DFS with colours).
  const std::size_t n = ctx_->robots.size();
  std::vector<int> colour(n, 0);
  std::vector<RobotId> stack;
  for (RobotId s = 0; s < n; ++s) {
    if (colour[s] || waits_[s].empty() || handled_[s]) continue;
    std::vector<std::pair<RobotId, std::size_t>> dfs{{s, 0}};
    colour[s] = 1;
    stack = {s};
    while (!dfs.empty()) {
      auto& [u, i] = dfs.back();
      if (i < waits_[u].size()) {
        const RobotId v = waits_[u][i++];
        if (handled_[v] || idle_for(ctx_->robots[v]) < params_.cycle_confirm_s) continue;
        if (colour[v] == 1) {
          auto from = std::find(stack.begin(), stack.end(), v);
          resolve(std::vector<RobotId>(from, stack.end()), DeadlockKind::kCycle, out);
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
}

void DeferralResolver::resolve_stalls_and_choose_priority(DeferralResult& out) {
  // Long stalls behind a robot that stands still (idle, or parked with nothing to do), and
  // priority for the starved.
  const PlanningContext& ctx = *ctx_;
  const std::size_t n = ctx.robots.size();
  bool priority_taken = false;
  for (RobotId id = 0; id < n; ++id) {
    Priority& p = priority_[id];
    if (p.active && (ctx.robots[id].task_start_time != p.task_start || is_deferred(id)))
      p.active = false;
  }
  lapse_priorities();
  for (RobotId id = 0; id < n; ++id) priority_taken = priority_taken || priority_[id].active;
  std::vector<RobotId> by_idle(n);
  for (RobotId id = 0; id < n; ++id) by_idle[id] = id;
  std::stable_sort(by_idle.begin(), by_idle.end(), [&](RobotId a, RobotId b) {
    return ctx.robots[a].idle_since < ctx.robots[b].idle_since;  // longest idle first
  });
  auto stands_still = [&](RobotId b) {
    const RobotView& bv = ctx.robots[b];
    const bool parked = !bv.moving() && (bv.goal == kNoNode || bv.goal == bv.at);
    return !handled_[b] && !is_deferred(b) && (parked || idle_for(bv) >= params_.cycle_confirm_s);
  };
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
    if (handled_[id] || idle_for(ctx.robots[id]) < params_.stall_timeout_s) continue;
    // A robot held at a row mouth waits by design, for a robot that is coming out.
    if (id < held_by_.size() && held_by_[id] != kNoRobot) continue;
    const bool long_wait = idle_for(ctx.robots[id]) >= 2.0 * params_.stall_timeout_s;
    // The group: the stalled robot and, through the wait-for graph, every robot standing still
    // that it waits for (only those: one that is making progress will clear the way). Any of
    // them may make way; the root blocker is chosen among them.
    std::vector<RobotId> group{id};
    for (std::size_t k = 0; k < group.size(); ++k) {
      for (RobotId b : waits_[group[k]]) {
        if (std::find(group.begin(), group.end(), b) == group.end() && stands_still(b))
          group.push_back(b);
      }
    }
    if (group.size() == 1) {
      if (waits_[id].empty() || long_wait) candidates.push_back({id, true});
      continue;
    }
    resolve(group, DeadlockKind::kStall, out);
    if (long_wait) candidates.push_back({id, false});
  }
  // One at a time: several at once would be prioritised planning in id order all over again.
  // Not a robot whose goal lies on another candidate's way: parked there after its task it would
  // trap that robot (deeper in a dead-end row, say) for as long again; the other goes first.
  std::erase_if(candidates,
                [&](const Candidate& c) { return is_deferred(c.id) || lapsed_recently(c.id); });
  if (priority_taken) return;
  // Aging: the robot with the oldest task, once older than `priority_age_s`, goes first whatever
  // the stalls, with its way reserved (newcomers must not keep filling the row it must leave).
  if (params_.priority_age_s > 0.0) {
    RobotId oldest = kNoRobot;
    for (RobotId id = 0; id < n; ++id) {
      const RobotView& r = ctx.robots[id];
      if (r.goal == kNoNode || r.goal == r.at || is_deferred(id)) continue;
      if (ctx.time - r.task_start_time < params_.priority_age_s) continue;
      if (oldest == kNoRobot || r.task_start_time < ctx.robots[oldest].task_start_time) oldest = id;
    }
    if (oldest != kNoRobot) {
      priority_[oldest] = {true, ctx.robots[oldest].task_start_time, true, ctx.time,
                           priority_[oldest].lapsed_at};
      out.prioritised.push_back(oldest);
      return;
    }
  }
  if (candidates.empty()) return;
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
  priority_[chosen.id] = {true, ctx.robots[chosen.id].task_start_time, false, ctx.time,
                          priority_[chosen.id].lapsed_at};
  if (chosen.starved)
    out.deadlocks.push_back(
        {DeadlockKind::kStarved, {chosen.id}, DeadlockResolution::kPriority, false});
  out.prioritised.push_back(chosen.id);
}

void DeferralResolver::route_first(routing::RouteSearch& search, DeferralResult& out) {
  // Deferred robots, then prioritised ones: no goal for the planner; routed first (to the side
  // node, or to the goal), and that route is reserved against everyone else.
  const PlanningContext& ctx = *ctx_;
  const std::size_t n = ctx.robots.size();
  std::vector<RobotId> first;
  for (RobotId id = 0; id < n; ++id) {
    if (is_deferred(id)) first.push_back(id);
  }
  for (RobotId id = 0; id < n; ++id) {
    if (priority_[id].active) first.push_back(id);
  }
  for (RobotId id : first) {
    const NodeId target = is_deferred(id) ? deferred_[id].side : ctx.robots[id].goal;
    RobotView& e = out.effective[id];
    e.goal = kNoNode;
    if (e.at == target || target == kNoNode) continue;
    avoid_.clear();
    for (NodeId x : out.reserved) avoid_.insert(x);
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
      out.reserved.insert(out.reserved.end(), route->nodes.begin(), route->nodes.end());
      out.paths.emplace_back(id, std::move(route->nodes));
    } else if (!is_deferred(id) && (params_.reserve_way || priority_[id].aged)) {
      // A prioritised robot whose way is held right now waits, but newcomers must not take the
      // free rest of it meanwhile (the holders may still leave it: their own nodes stay free).
      for (NodeId x : desired_route(ctx.robots[id])) {
        if (!avoid_.contains(x)) out.reserved.push_back(x);
      }
    }
  }
}

DeferralResult DeferralResolver::update(const PlanningContext& ctx,
                                        const std::vector<RobotId>& holder,
                                        routing::RouteSearch& search, const DesiredRoute& desired) {
  DeferralResult out;
  out.effective.assign(ctx.robots.begin(), ctx.robots.end());
  if (!params_.enabled) return out;
  holder_ = &holder;
  begin(ctx, desired);
  end_finished_deferrals();
  build_wait_for();
  // Before the deadlocks: a robot held at a row mouth waits by design, not in a deadlock.
  if (params_.hold_row_mouth || params_.hold_single_track) hold_at_mouths(out);
  resolve_cycles(out);
  resolve_stalls_and_choose_priority(out);
  route_first(search, out);
  ctx_ = nullptr;
  holder_ = nullptr;
  desired_fn_ = nullptr;
  return out;
}

}  // namespace mrpp::planning
