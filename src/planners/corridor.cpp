#include "mrpp/planners/corridor.hpp"

#include <algorithm>

#include "mrpp/planners/corridor_metered_holds.hpp"
#include "mrpp/planners/corridor_time_windows.hpp"

namespace mrpp::planners {

void CorridorPlanner::build_claim(const planning::RobotView& r, std::vector<NodeId>& claim) {
  claim.clear();
  std::span<const NodeId> route = empty_map_route(r);
  // A robot standing with no goal on the way (broken down, or in service at its last goal) may
  // stand there long: the claim goes round it where the map allows.
  const auto parked = [&](NodeId n) {
    const RobotId h = holder(n);
    if (h == kNoRobot || h == r.id) return false;
    const planning::RobotView& o = ctx().robots[h];
    return !o.moving() && o.goal == kNoNode;
  };
  std::optional<routing::Route> detour;
  if (route.size() > 1 && std::any_of(route.begin() + 1, route.end(), parked)) {
    if (parked_.capacity() != map().node_count()) parked_.resize(map().node_count());
    parked_.clear();
    for (const planning::RobotView& o : ctx().robots)
      if (o.id != r.id && !o.moving() && o.goal == kNoNode) parked_.insert(o.at);
    detour = route_for_active(r, &parked_);
    if (detour && detour->nodes.size() > 1) route = detour->nodes;
  }
  // A robot standing on a wide place (a branching node: headland ladder, junction) a few nodes
  // ahead is passed where the map has a way round it costing at most pass_slack_m more: that
  // is what wide places are for.
  const auto standing_wide = [&](NodeId n) {
    const RobotId h = holder(n);
    return h != kNoRobot && h != r.id && !ctx().robots[h].moving() && table_.corridor_of(n) < 0;
  };
  if (!detour && opt_.pass_slack_m > 0 && route.size() > 2) {
    const auto near = static_cast<std::ptrdiff_t>(std::min<std::size_t>(route.size() - 2, 4));
    if (std::any_of(route.begin() + 1, route.begin() + 1 + near, standing_wide)) {
      detour = route_for_active(r, &held_by_others(r.id));
      if (detour && detour->nodes.size() > 1 &&
          detour->length <= distance_to_goal(r) + opt_.pass_slack_m)
        route = detour->nodes;
    }
  }
  if (!detour) {  // round a corridor held against it, just ahead (corridor/round_held.cpp)
    detour = route_round_held(r, route);
    if (detour) route = detour->nodes;
  }
  if (route.empty()) {
    claim.push_back(r.at);
    route_len_[r.id] = 1;
    return;
  }
  claim.assign(route.begin(), route.end());
  route_len_[r.id] = claim.size();
  // A goal in a dead end: the claim goes on back out to the mouth (in and back out).
  const int c = table_.corridor_of(route.back());
  if (c < 0 || !table_.exclusive(c) || table_.mouth(c) == kNoNode) return;
  const map::Corridor& k = map().corridors()[static_cast<std::size_t>(c)];
  const auto here = static_cast<std::ptrdiff_t>(
      std::find(k.nodes.begin(), k.nodes.end(), route.back()) - k.nodes.begin());
  const auto n = static_cast<std::ptrdiff_t>(k.nodes.size());
  // Towards end_a when the mouth is there (or, for a loop, when that side is shorter).
  const bool towards_a = table_.mouth(c) == k.end_a && (k.end_a != k.end_b || here < n - 1 - here);
  if (towards_a) {
    for (std::ptrdiff_t i = here - 1; i >= 0; --i)
      claim.push_back(k.nodes[static_cast<std::size_t>(i)]);
  } else {
    for (std::ptrdiff_t i = here + 1; i < n; ++i)
      claim.push_back(k.nodes[static_cast<std::size_t>(i)]);
  }
  claim.push_back(table_.mouth(c));
}

void CorridorPlanner::release_finished_grants(const planning::PlanningContext& ctx) {
  std::vector<int> held;
  for (const planning::RobotView& r : ctx.robots) {
    held = safety_.grants_of(r.id);
    const std::vector<NodeId>& claim = claims_[r.id];
    for (int c : held) {
      const bool inside = table_.corridor_of(r.at) == c ||
                          (r.leaving != kNoNode && table_.corridor_of(r.leaving) == c);
      const std::vector<NodeId>& commit = commit_[r.id];
      const bool entering = (claim.size() > 1 && table_.corridor_of(claim[1]) == c) ||
                            std::any_of(commit.begin(), commit.end(),
                                        [&](NodeId v) { return table_.corridor_of(v) == c; });
      if (!inside && !entering) {
        safety_.release(r.id, c);
        continue;
      }
      // A robot alone in a through corridor may turn (its new task lies behind it).
      if (!table_.exclusive(c) && safety_.holders(c).size() == 1) {
        const int d = table_.way_direction(c, claim);
        if (d != 0 && d != safety_.direction(r.id, c)) {
          safety_.release(r.id, c);
          safety_.grant(r.id, c, d);
        }
      }
    }
  }
}

void CorridorPlanner::take(RobotId r, std::span<const NodeId> nodes) {
  for (NodeId v : nodes) {
    if (taken_[v] == kNoRobot) taken_list_.push_back(v);
    taken_[v] = r;
  }
}

void CorridorPlanner::assign(const planning::RobotView& r, planning::Plan& plan) {
  if (!allow_routing(r)) return;
  const std::vector<NodeId>& claim = claims_[r.id];
  const std::size_t route_len = route_len_[r.id];
  if (route_len < 2) return;
  const routing::NodeSet& held = held_by_others(r.id);
  auto blocked = [&](NodeId v) {
    return held.contains(v) || (taken_[v] != kNoRobot && taken_[v] != r.id);
  };
  // The rest of the path given at an earlier instance is kept: its stop was checked then, and
  // the robot must not be left standing on a node it only meant to pass.
  const std::vector<NodeId>& commit = commit_[r.id];
  std::size_t committed = 0;  // index of the committed stop along the claim
  if (commit.size() >= 2) {
    const bool on_claim =
        commit.size() <= route_len && std::equal(commit.begin(), commit.end(), claim.begin());
    if (!on_claim) {  // a step aside: keep it, claiming the way back
      side_claim_.assign(commit.rbegin(), commit.rend());
      side_claim_.insert(side_claim_.end(), claim.begin() + 1, claim.end());
      safety_.set_claim(r.id, side_claim_);
      plan.paths[r.id] = commit;
      if (opt_.lowest_yields) stepped_.push_back(r.id);  // still making way
      return;
    }
    committed = commit.size() - 1;
  }
  // Time window: beyond what it keeps, the robot reserves only what it reaches soon.
  const std::size_t window =
      window_prefix(map(), r, std::span<const NodeId>(claim).first(route_len), opt_.horizon_s, 2);
  path_.assign(1, r.at);
  new_grants_.clear();
  grants_needed_.assign(1, 0);
  for (std::size_t k = 1; k < route_len; ++k) {
    const NodeId v = claim[k];
    if (k > committed && (k >= window || blocked(v))) break;
    const int c = table_.corridor_of(v);
    const bool have = c < 0 || safety_.holds(r.id, c) ||
                      std::any_of(new_grants_.begin(), new_grants_.end(),
                                  [&](const auto& g) { return g.first == c; });
    if (!have) {
      const int dir = table_.step_direction(c, claim[k - 1], v);
      if (k > committed && !safety_.compatible(r.id, c, dir)) {  // waits for the corridor
        queued_.emplace_back(c, r.id);
        break;
      }
      new_grants_.emplace_back(c, dir);
    }
    path_.push_back(v);
    grants_needed_.push_back(new_grants_.size());
  }
  // Where to stop: the furthest place from which the robot can still finish (the state stays
  // safe). Stopping earlier is always possible: the nodes before are its own path.
  const std::size_t furthest = path_.size() - 1;
  std::size_t stop = committed;
  const std::size_t tries = static_cast<std::size_t>(std::max(1, opt_.stop_candidates));
  const std::size_t first_stop = first_stop_allowed(r.id);  // beyond where it stepped aside from
  for (std::size_t k = furthest; k > committed && k >= first_stop && furthest - k < tries; --k) {
    safety_.set_claim(r.id, std::span<const NodeId>(claim).subspan(k));
    for (std::size_t g = 0; g < grants_needed_[k]; ++g)
      safety_.grant(r.id, new_grants_[g].first, new_grants_[g].second);
    // Robots wait off the others' ways: a stop on another robot's claim is taken only at the
    // goal, or behind a robot going the same way in a through corridor (a convoy).
    const int c = table_.corridor_of(claim[k]);
    const bool may_wait = k + 1 == route_len || !opt_.wait_off_claims ||
                          (c >= 0 && !table_.exclusive(c)) ||
                          !safety_.on_claim_of_other(r.id, claim[k]);
    if (may_wait && safety_.completable(r.id)) {
      stop = k;
      break;
    }
    for (std::size_t g = 0; g < grants_needed_[k]; ++g) safety_.release(r.id, new_grants_[g].first);
  }
  if (stop == 0) {
    safety_.set_claim(r.id, claim);
    // Standing where it is, the robot closes a cycle of waiting (typically: it waits on the way
    // out of a corridor whose holder waits for it). Then it steps aside, if it can, to the
    // nearest place from which it can finish.
    if (!r.moving() && opt_.aside_nodes > 0 && opt_.lowest_yields) {
      stuck_.push_back(r.id);  // steps aside after the others, if still needed
      return;
    }
    if (!r.moving() && opt_.aside_nodes > 0 && !safety_.completable(r.id) && !outside_yields(r))
      step_aside(r, plan);
    return;
  }
  if (stop == committed) {
    safety_.set_claim(r.id, std::span<const NodeId>(claim).subspan(stop));
    for (std::size_t g = 0; g < grants_needed_[stop]; ++g)
      safety_.grant(r.id, new_grants_[g].first, new_grants_[g].second);
  }
  path_.resize(stop + 1);
  take(r.id, path_);
  plan.paths[r.id] = path_;
}

bool CorridorPlanner::step_aside(const planning::RobotView& r, planning::Plan& plan) {
  const map::Map& m = map();
  const routing::NodeSet& held = held_by_others(r.id);
  const std::vector<NodeId>& claim = claims_[r.id];
  if (parent_.size() != m.node_count()) parent_.assign(m.node_count(), kNoNode);
  // Breadth-first over free nodes the robot may drive to, nearest first; a corridor is entered
  // only where it could be granted.
  bfs_.assign(1, r.at);
  parent_[r.at] = r.at;
  bool found = false;
  NodeId fallback = kNoNode;
  constexpr std::size_t kFallbackCandidates = 24;
  for (std::size_t head = 0; head < bfs_.size() && !found; ++head) {
    const NodeId u = bfs_[head];
    if (head > 0) {
      // The side claim: back to where it stands, then its claim from there.
      path_.clear();
      for (NodeId x = u; x != r.at; x = parent_[x]) path_.push_back(x);
      path_.push_back(r.at);
      side_claim_.assign(path_.begin(), path_.end());
      side_claim_.insert(side_claim_.end(), claim.begin() + 1, claim.end());
      std::reverse(path_.begin(), path_.end());
      new_grants_.clear();
      for (std::size_t k = 1; k < path_.size(); ++k) {
        const int c = table_.corridor_of(path_[k]);
        if (c >= 0 && !safety_.holds(r.id, c) &&
            std::none_of(new_grants_.begin(), new_grants_.end(),
                         [&](const auto& g) { return g.first == c; }))
          new_grants_.emplace_back(c, table_.step_direction(c, path_[k - 1], path_[k]));
      }
      safety_.set_claim(r.id, side_claim_);
      for (const auto& [c, d] : new_grants_) safety_.grant(r.id, c, d);
      if (safety_.completable(r.id)) {
        found = true;
        break;
      }
      for (const auto& [c, d] : new_grants_) safety_.release(r.id, c);
      // Second best: a place on nobody else's claim. The robot still waits there, but no longer
      // in anyone's way, which breaks the cycle it stood in.
      if (fallback == kNoNode && head <= kFallbackCandidates && !safety_.on_claim_of_other(r.id, u))
        fallback = u;
    }
    if (bfs_.size() >= static_cast<std::size_t>(opt_.aside_nodes)) continue;
    for (const map::Arc& a : m.arcs(u)) {
      const NodeId v = a.to;
      if (parent_[v] != kNoNode || held.contains(v) || !r.permissions->allows(a.edge)) continue;
      if (taken_[v] != kNoRobot && taken_[v] != r.id) continue;
      const int c = table_.corridor_of(v);
      if (c >= 0 && c != table_.corridor_of(u) && !safety_.holds(r.id, c) &&
          !safety_.compatible(r.id, c, table_.step_direction(c, u, v)))
        continue;
      parent_[v] = u;
      bfs_.push_back(v);
    }
  }
  if (!found && fallback != kNoNode) {
    path_.clear();
    for (NodeId x = fallback; x != r.at; x = parent_[x]) path_.push_back(x);
    path_.push_back(r.at);
    side_claim_.assign(path_.begin(), path_.end());
    side_claim_.insert(side_claim_.end(), claim.begin() + 1, claim.end());
    std::reverse(path_.begin(), path_.end());
    for (std::size_t k = 1; k < path_.size(); ++k) {
      const int c = table_.corridor_of(path_[k]);
      if (c >= 0 && !safety_.holds(r.id, c))
        safety_.grant(r.id, c, table_.step_direction(c, path_[k - 1], path_[k]));
    }
    safety_.set_claim(r.id, side_claim_);
    found = true;
  }
  for (NodeId x : bfs_) parent_[x] = kNoNode;
  if (!found) {
    safety_.set_claim(r.id, claim);
    return false;
  }
  take(r.id, path_);
  plan.paths[r.id] = path_;
  remember_aside(r);
  return true;
}

bool CorridorPlanner::screen(const planning::PlanningContext& ctx,
                             std::vector<planning::RobotView>& view) {
  if (cap_for_ != ctx.map) {
    cap_ = opt_.admit_cap != 0 ? opt_.admit_cap : CorridorAdmission::derived_cap(*ctx.map);
    cap_for_ = ctx.map;
    if (base_stall_s_ < 0) base_stall_s_ = stall_timeout();
    if (base_hold_s_ < 0) base_hold_s_ = hold_max();
    set_hold_max(metered_hold_max_s(cap_ >= 0, base_hold_s_, opt_.metered_hold_max_s));
    set_stall_timeout(opt_.stall_from_corridors
                          ? std::max(base_stall_s_, longest_through_corridor_drive_s(*ctx.map))
                          : base_stall_s_);
  }
  if (cap_ < 0) return false;
  admission_.update(
      ctx, cap_, [this](const planning::RobotView& r) { return empty_map_route(r); },
      opt_.admit_age_s, opt_.admit_count_in_way, opt_.hold_out, opt_.step_deeper);
  bool any = false;
  for (planning::RobotView& r : view) {
    if (!admission_.held(r.id)) continue;
    r.goal = admission_.hold_at(r.id);  // packs the held robots at the dead ends
    any = true;
  }
  return any;
}

void CorridorPlanner::plan_core(const planning::PlanningContext& ctx, planning::Plan& plan) {
  const std::size_t n = ctx.robots.size();
  if (table_for_ != ctx.map || sized_robots_ != n) {
    table_ = CorridorTable(*ctx.map, opt_.share_dead_ends);
    table_for_ = ctx.map;
    safety_.reset(table_, n);
    sized_robots_ = n;
  }
  claims_.resize(n);
  route_len_.assign(n, 0);
  for (const planning::RobotView& r : ctx.robots) {
    build_claim(r, claims_[r.id]);
    safety_.set_claim(r.id, claims_[r.id]);
  }
  if (taken_.size() != ctx.map->node_count()) taken_.assign(ctx.map->node_count(), kNoRobot);
  for (NodeId v : taken_list_) taken_[v] = kNoRobot;
  taken_list_.clear();
  last_path_.resize(n);
  commit_.resize(n);
  for (const planning::RobotView& r : ctx.robots) {
    // What is left of the path given last time (none for robots deferral moves now).
    std::vector<NodeId>& c = commit_[r.id];
    c.clear();
    const std::vector<NodeId>& last = last_path_[r.id];
    auto here = std::find(last.begin(), last.end(), r.at);
    if (here == last.end() || !plan.paths[r.id].empty() || !allow_routing(r)) continue;
    const routing::NodeSet& held = held_by_others(r.id);
    c.push_back(r.at);
    for (auto it = here + 1; it != last.end(); ++it) {
      if (held.contains(*it) || taken_[*it] != kNoRobot) break;
      c.push_back(*it);
    }
    if (c.size() < 2) c.clear();
    take(r.id, c);
  }
  release_finished_grants(ctx);
  forget_stale_asides(ctx);
  queued_.clear();

  // Robots holding grants first (they must drain their corridors), then the longest on its task.
  std::vector<RobotId> all(n);
  for (std::size_t i = 0; i < n; ++i) all[i] = static_cast<RobotId>(i);
  std::vector<RobotId> order = get_priorities(all, planning::Heuristic::kTaskStartTime);
  std::stable_partition(order.begin(), order.end(),
                        [&](RobotId id) { return !safety_.grants_of(id).empty(); });
  stuck_.clear();
  stepped_.clear();
  for (RobotId id : order) assign(ctx.robots[id], plan);
  step_aside_lowest_first(plan);
  for (std::size_t i = 0; i < n; ++i) last_path_[i] = plan.paths[i];
  report(plan);
}

void CorridorPlanner::report(planning::Plan& plan) const {
  for (std::size_t c = 0; c < table_.size(); ++c) {
    const auto& h = safety_.holders(static_cast<int>(c));
    if (h.empty()) continue;
    planning::Plan::Grant g{table_.label(static_cast<int>(c)), 0, h};
    if (!table_.exclusive(static_cast<int>(c)))
      g.direction = safety_.direction(h.front(), static_cast<int>(c));
    std::sort(g.robots.begin(), g.robots.end());
    plan.grants.push_back(std::move(g));
  }
  std::vector<std::pair<int, RobotId>> q = queued_;
  std::sort(q.begin(), q.end());
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (i == 0 || q[i].first != q[i - 1].first)
      plan.queues.push_back({table_.label(q[i].first), 0, {}});
    plan.queues.back().robots.push_back(q[i].second);
  }
}

planning::PlannerInfo corridor_planner_info() {
  using O = CorridorOptions;
  planning::ParamDeclarations<O> p;
  p.declare_int(
       "stop_candidates", &O::stop_candidates,
       "stopping places tried back from the furthest free node before a robot waits where it is")
      .declare_int(
          "aside_nodes", &O::aside_nodes,
          "nodes searched for a place to step aside to when a robot stands in a cycle of waiting "
          "(0: never step aside)")
      .declare_bool(
          "wait_off_claims", &O::wait_off_claims,
          "robots stop only where no other robot's claim passes (but at their goal or in a convoy)")
      .declare_bool(
          "share_dead_ends", &O::share_dead_ends,
          "dead ends shared by several robots, ordered by the safety check (false: one at a time)")
      .declare_int(
          "admit_cap", &O::admit_cap,
          "admission control: at most this many robots pursue their tasks at once, oldest task "
          "first, the others hold where they stand (0: derived from the map; -1: no metering)",
          -1)
      .declare_double(
          "admit_age_s", &O::admit_age_s,
          "admission order: below this task age (s) held robots that can go alone (no held robot "
          "on their way) are admitted first, from it on strictly the oldest (0: always oldest)",
          0.0)
      .declare_bool(
          "admit_count_in_way", &O::admit_count_in_way,
          "the admission cap counts robots admitted for standing in an admitted robot's way too "
          "(false: only those admitted in order count)")
      .declare_bool(
          "hold_out", &O::hold_out,
          "held robots standing in a dead-end row wait at a free wide place outside the rows "
          "(false: deeper in their row)")
      .declare_bool(
          "step_deeper", &O::step_deeper,
          "a held robot in a dead-end row on an admitted robot's way into that row drives deeper "
          "ahead of it and stays held, where there is room beyond the way (false: it is admitted "
          "and comes out)")
      .declare_double(
          "metered_hold_max_s", &O::metered_hold_max_s,
          "on maps the admission meters, a robot sent aside by deferral holds its side node at "
          "most this long, s, whatever hold_max_s (0: hold_max_s)",
          0.0)
      .declare_double(
          "pass_slack_m", &O::pass_slack_m,
          "a robot standing on a branching node a few nodes ahead is driven round when that costs "
          "at most this many metres more (0: never)")
      .declare_double(
          "round_slack_m", &O::round_slack_m,
          "a corridor just ahead held against the robot (the other way, or exclusively) is "
          "driven round when that costs at most this many metres more (0: never)")
      .declare_bool(
          "stall_from_corridors", &O::stall_from_corridors,
          "deferral's stall timeout is at least the longest drive through a through corridor "
          "(waiting for a convoy to clear a row is no stall)")
      .declare_bool(
          "outside_yields", &O::outside_yields,
          "in a cycle of waiting between a robot in a corridor and robots on wide places outside "
          "it, those outside step aside (false: the one inside may step deeper in)")
      .declare_bool(
          "aside_memory", &O::aside_memory,
          "a robot that stepped aside from a node stops again only beyond it on its way, until it "
          "passes it, its task changes or the stall timeout runs out (false: it may go straight "
          "back)")
      .declare_bool(
          "lowest_yields", &O::lowest_yields,
          "robots that must step aside do so after all are assigned, lowest priority first, each "
          "only if still in a cycle (false: each as it is assigned, highest priority first)")
      .declare_double(
          "horizon_s", &O::horizon_s,
          "time window (s): robots reserve their way and ask for corridors only as far as they "
          "drive within it (0: the whole free way)");
  return planning::declare_deferring_planner(
      "corridor", "Corridor",
      "corridors granted as directed blocks (convoys, dead ends one at a time) with a "
      "Banker's safety check before every grant and stop (beyond the paper; prioritised "
      "assignment as in paper Alg. PrioritisedPlanner)",
      p, planning::registry_deferral_defaults(), [](const O& o, const planning::DeferralParams& d) {
        return std::make_unique<CorridorPlanner>(o, d);
      });
}

}  // namespace mrpp::planners
