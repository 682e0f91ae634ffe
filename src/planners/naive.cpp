#include "mrpp/planners/naive.hpp"

#include <algorithm>

namespace mrpp::planners {

planning::Plan NaivePlanner::plan(const planning::PlanningContext& ctx) {
  begin_instance(ctx);
  cache_.resize(ctx.robots.size());
  planning::Plan plan;
  plan.paths.resize(ctx.robots.size());
  const planning::Groups g = get_groups(ctx);
  for (const auto* group : {&g.new_active, &g.active}) {
    for (RobotId id : *group) {
      const planning::RobotView& r = ctx.robots[id];
      Cached& c = cache_[id];
      auto here = std::find(c.route.begin(), c.route.end(), r.at);
      if (c.goal == r.goal && here != c.route.end()) {
        plan.paths[id].assign(here, c.route.end());
        continue;
      }
      c.goal = r.goal;
      c.route.clear();
      if (auto route = route_for_active(r, nullptr)) c.route = std::move(route->nodes);
      plan.paths[id] = c.route;
    }
  }
  return plan;
}

planning::PlannerInfo naive_planner_info() {
  return {"naive",
          "Naive",
          "each robot its own optimal route, ignoring the others (paper Alg. NaivePlanner; "
          "collides; throughput upper bound)",
          {},
          [](const planning::ParamValues&) -> std::unique_ptr<planning::Planner> {
            return std::make_unique<NaivePlanner>();
          }};
}

}  // namespace mrpp::planners
