#include "mrpp/planners/fragment.hpp"

#include <algorithm>
#include <limits>

namespace mrpp::planners {

void FragmentPlanner::plan_core(const planning::PlanningContext& ctx, planning::Plan& plan) {
  const std::size_t n = ctx.robots.size();
  const map::Map& m = *ctx.map;
  if (users_.size() != m.node_count() || corridors_for_ != &m) {
    users_.assign(m.node_count(), {});
    owner_.assign(m.node_count(), kNoRobot);
    claimed_.resize(m.node_count());
    corridor_of_.assign(m.node_count(), -1);
    for (std::size_t c = 0; c < m.corridors().size(); ++c) {
      for (NodeId v : m.corridors()[c].nodes) corridor_of_[v] = static_cast<int>(c);
    }
    corridors_for_ = &m;
    touched_.clear();
  }
  for (NodeId v : touched_) {
    users_[v].clear();
    owner_[v] = kNoRobot;
  }
  touched_.clear();
  routes_.resize(n);
  for (auto& route : routes_) route.clear();
  prefix_.resize(n);
  driven_.assign(n, 0);
  fragments_ready_ = false;

  // FindRoutes: one global occupancy; each new or active robot routes on its filtered map.
  const planning::Groups g = get_groups(ctx);
  std::vector<RobotId> routed;
  edges_.resize(n);
  for (const auto* group : {&g.new_active, &g.active}) {
    for (RobotId a : *group) {
      auto route = route_for_active(ctx.robots[a], &held_by_others(a));
      if (!route) continue;  // passive: empty fragment, tries again next instance
      routes_[a] = std::move(route->nodes);
      edges_[a] = std::move(route->edges);
      routed.push_back(a);
    }
  }
  for (RobotId a : routed) {
    const std::vector<NodeId>& route = routes_[a];
    for (std::uint32_t i = 0; i < route.size(); ++i) {
      auto& u = users_[route[i]];
      if (u.empty()) touched_.push_back(route[i]);
      u.push_back({a, i});
    }
  }

  // GetCriticalPoints. The prefix metric (what GetPriorities' distance_to_node / time_to_node
  // compute, including what is left of the edge a moving robot is on) is read only at critical
  // points: it is summed along each route up to its last one, and not at all on a route without.
  std::vector<std::uint32_t>& needed = prefix_needed_;
  needed.assign(n, 0);
  for (NodeId v : touched_) {
    const auto& u = users_[v];
    if (u.size() < 2) continue;
    for (const Use& use : u) needed[use.robot] = std::max(needed[use.robot], use.index + 1);
  }
  for (RobotId a : routed) {
    if (needed[a] == 0) continue;
    const planning::RobotView& r = ctx.robots[a];
    std::vector<double>& p = prefix_[a];
    p.assign(needed[a], 0.0);
    p[0] = opt_.metric == FragmentMetric::kTime ? r.remaining_time : r.remaining_length;
    for (std::size_t i = 1; i < needed[a]; ++i) {
      const map::Edge& e = m.edge(edges_[a][i - 1]);
      p[i] = p[i - 1] + (opt_.metric == FragmentMetric::kTime
                             ? routing::traversal_time(e, std::max(1e-6, r.speed()))
                             : e.length);
    }
  }

  // Once per critical point, its owner (GetPriorities(...)[0]).
  auto name_less = [&](RobotId x, RobotId y) { return *ctx.robots[x].name < *ctx.robots[y].name; };
  for (NodeId v : touched_) {
    const auto& u = users_[v];
    if (u.size() < 2) continue;
    RobotId best = kNoRobot;
    double best_score = std::numeric_limits<double>::infinity();
    for (const Use& use : u) {
      const bool own_goal = ctx.robots[use.robot].goal == v;
      if (opt_.own_goal_owned && own_goal) {  // the robot whose goal it is owns it
        best = use.robot;
        break;
      }
      const double s = metric_at(use.robot, use.index);
      if (best == kNoRobot || s < best_score || (s == best_score && name_less(use.robot, best))) {
        best = use.robot;
        best_score = s;
      }
    }
    owner_[v] = best;
    plan.critical.push_back(v);
  }
  std::sort(plan.critical.begin(), plan.critical.end());

  // AssignFragments, robots in order of who reaches their first critical point first.
  std::vector<std::pair<double, RobotId>> order;
  for (RobotId a : routed) {
    double first = std::numeric_limits<double>::infinity();
    for (std::uint32_t i = 0; i < routes_[a].size(); ++i) {
      if (owner_[routes_[a][i]] != kNoRobot) {
        first = metric_at(a, i);
        break;
      }
    }
    order.emplace_back(first, a);
  }
  std::sort(order.begin(), order.end(), [&](const auto& x, const auto& y) {
    if (x.first != y.first) return x.first < y.first;
    return name_less(x.second, y.second);
  });
  claimed_.clear();
  for (auto [key, a] : order) {
    const std::vector<NodeId>& route = routes_[a];
    std::vector<NodeId> partial;
    bool won = false;
    int won_corridor = -1;  // corridor of the last critical point won
    for (const NodeId v : route) {
      if (owner_[v] == kNoRobot) {  // not critical: nobody else needs it
        partial.push_back(v);
        continue;
      }
      const bool may_pass = (opt_.pass == PassRule::kRoute && won) ||
                            (opt_.pass == PassRule::kCorridor && won_corridor != -1 &&
                             corridor_of_[v] == won_corridor);
      if (!claimed_.contains(v) && (owner_[v] == a || may_pass)) {
        partial.push_back(v);
        claimed_.insert(v);
        won = true;
        won_corridor = corridor_of_[v];
        continue;
      }
      break;
    }
    driven_[a] = static_cast<std::uint32_t>(partial.size());
    if (partial.empty()) {  // the first fragment is then the first piece of the rest
      for (const NodeId v : route) {
        if (owner_[v] != kNoRobot && owner_[v] != a && !partial.empty()) break;
        partial.push_back(v);
      }
    }
    // Only the first fragment is driven, and only if it starts where the robot is.
    if (partial.size() >= 2) plan.paths[a] = std::move(partial);
  }
}

const std::vector<std::vector<std::vector<NodeId>>>& FragmentPlanner::last_fragments() const {
  if (fragments_ready_) return fragments_;
  // The fragments after the first are never driven: they are split here, on request only (tests
  // and the viewer's questions), from the last instance's routes and owners.
  fragments_ready_ = true;
  fragments_.assign(routes_.size(), {});
  for (RobotId a = 0; a < routes_.size(); ++a) {
    const std::vector<NodeId>& route = routes_[a];
    std::vector<std::vector<NodeId>>& collective = fragments_[a];
    const std::size_t first = driven_.size() > a ? driven_[a] : 0;
    if (first > 0) collective.emplace_back(route.begin(), route.begin() + first);
    // The rest of the route, split where ownership breaks.
    std::vector<NodeId> rest;
    for (std::size_t i = first; i < route.size(); ++i) {
      const NodeId v = route[i];
      if (owner_[v] != kNoRobot && owner_[v] != a && !rest.empty()) {
        collective.push_back(std::move(rest));
        rest.clear();
      }
      rest.push_back(v);
    }
    if (!rest.empty()) collective.push_back(std::move(rest));
  }
  return fragments_;
}

namespace {

// FP's deferral defaults: the registry's, with the row-mouth hold on. Chosen over the farm family
// (docs/planners.md): at 5-10 robots it roughly halves the robots stuck at the end on dead-end
// farms at the same throughput. Measured for FP only: PP and PBS keep it off.
planning::DeferralParams fragment_deferral_defaults() {
  planning::DeferralParams d = planning::registry_deferral_defaults();
  d.hold_row_mouth = true;
  return d;
}

template <FragmentMetric M>
planning::PlannerInfo fragment_info(const char* name, const char* label, const char* what) {
  FragmentOptions defaults;
  defaults.metric = M;
  planning::ParamDeclarations<FragmentOptions> params(defaults);
  params
      .template declare_choice<bool>(
          "own_goal", &FragmentOptions::own_goal_owned, {{"critical", false}, {"owned", true}},
          "a robot's own goal: a critical point like any other (paper) or owned by that robot")
      .template declare_choice<PassRule>(
          "pass", &FragmentOptions::pass,
          {{"none", PassRule::kNone},
           {"corridor", PassRule::kCorridor},
           {"route", PassRule::kRoute}},
          "after winning a critical point a robot may take later unclaimed ones: not at all "
          "(paper), to the end of that corridor, or along its whole route (earlier code)");
  return planning::declare_deferring_planner(
      name, label, what, params, fragment_deferral_defaults(),
      [name = std::string(name)](const FragmentOptions& o, const planning::DeferralParams& d) {
        return std::make_unique<FragmentPlanner>(name, o, d);
      });
}

}  // namespace

planning::PlannerInfo fragment_space_only_planner_info() {
  return fragment_info<FragmentMetric::kDistance>(
      "fragment-space-only", "FP (space-only)",
      "Fragment Planner, critical points to the robot nearest by route distance (paper "
      "Algs. FindRoutes, GetCriticalPoints, AssignFragments)");
}

planning::PlannerInfo fragment_space_time_planner_info() {
  return fragment_info<FragmentMetric::kTime>(
      "fragment-space-time", "FP (space-time)",
      "Fragment Planner, critical points to the robot that arrives first given edge speed "
      "limits and robot speeds (paper Algs. FindRoutes, GetCriticalPoints, AssignFragments)");
}

}  // namespace mrpp::planners
