#include "mrpp/planners/corridor.hpp"

#include <algorithm>

namespace mrpp::planners {

void CorridorPlanner::build_claim(const planning::RobotView& r, std::vector<NodeId>& claim) {
  claim.clear();
  const std::span<const NodeId> route = empty_map_route(r);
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
      const bool entering = claim.size() > 1 && table_.corridor_of(claim[1]) == c;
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

void CorridorPlanner::assign(const planning::RobotView& r, planning::Plan& plan) {
  if (!allow_routing(r)) return;
  const std::vector<NodeId>& claim = claims_[r.id];
  const std::size_t route_len = route_len_[r.id];
  if (route_len < 2) return;
  const routing::NodeSet& blocked = held_by_others(r.id, reserved_);
  path_.assign(1, r.at);
  new_grants_.clear();
  grants_needed_.assign(1, 0);
  for (std::size_t k = 1; k < route_len; ++k) {
    const NodeId v = claim[k];
    if (blocked.contains(v)) break;
    const int c = table_.corridor_of(v);
    const bool have = c < 0 || safety_.holds(r.id, c) ||
                      std::any_of(new_grants_.begin(), new_grants_.end(),
                                  [&](const auto& g) { return g.first == c; });
    if (!have) {
      const int dir = table_.step_direction(c, claim[k - 1], v);
      if (!safety_.compatible(r.id, c, dir)) break;  // queued at the corridor's entrance
      new_grants_.emplace_back(c, dir);
    }
    path_.push_back(v);
    grants_needed_.push_back(new_grants_.size());
  }
  // Where to stop: the furthest place from which the robot can still finish (the state stays
  // safe). Stopping earlier is always possible: the nodes before are its own path.
  const std::size_t furthest = path_.size() - 1;
  std::size_t stop = 0;
  const std::size_t tries = static_cast<std::size_t>(std::max(1, opt_.stop_candidates));
  for (std::size_t k = furthest; k > 0 && furthest - k < tries; --k) {
    safety_.set_claim(r.id, std::span<const NodeId>(claim).subspan(k));
    for (std::size_t g = 0; g < grants_needed_[k]; ++g)
      safety_.grant(r.id, new_grants_[g].first, new_grants_[g].second);
    if (safety_.completable(r.id)) {
      stop = k;
      break;
    }
    for (std::size_t g = 0; g < grants_needed_[k]; ++g) safety_.release(r.id, new_grants_[g].first);
  }
  if (stop == 0) {
    safety_.set_claim(r.id, claim);
    return;
  }
  path_.resize(stop + 1);
  reserved_.insert(reserved_.end(), path_.begin(), path_.end());
  plan.paths[r.id] = path_;
}

void CorridorPlanner::plan_core(const planning::PlanningContext& ctx, planning::Plan& plan) {
  const std::size_t n = ctx.robots.size();
  if (table_for_ != ctx.map || sized_robots_ != n) {
    table_ = CorridorTable(*ctx.map);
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
  release_finished_grants(ctx);

  // Robots holding grants first (they must drain their corridors), then the longest on its task.
  std::vector<RobotId> all(n);
  for (std::size_t i = 0; i < n; ++i) all[i] = static_cast<RobotId>(i);
  std::vector<RobotId> order = get_priorities(all, planning::Heuristic::kTaskStartTime);
  std::stable_partition(order.begin(), order.end(),
                        [&](RobotId id) { return !safety_.grants_of(id).empty(); });
  reserved_.clear();
  for (RobotId id : order) assign(ctx.robots[id], plan);
}

planning::PlannerInfo corridor_planner_info() {
  std::vector<planning::ParamSpec> p = {
      {"stop_candidates",
       planning::ParamType::kInt,
       "12",
       "stopping places tried back from the furthest free node before a robot waits where it is",
       {}},
  };
  for (auto& d : planning::deferral_param_specs(false)) p.push_back(d);
  return {"corridor", "Corridor",
          "corridors granted as directed blocks (convoys, dead ends one at a time) with a "
          "Banker's safety check before every grant and stop (beyond the paper; prioritised "
          "assignment as in paper Alg. PrioritisedPlanner)",
          std::move(p), [](const planning::ParamValues& v) -> std::unique_ptr<planning::Planner> {
            CorridorOptions o;
            o.stop_candidates = v.get_int("stop_candidates");
            return std::make_unique<CorridorPlanner>(o, planning::deferral_params_from(v));
          }};
}

}  // namespace mrpp::planners
