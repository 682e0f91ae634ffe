#include "mrpp/planners/naive.hpp"

namespace mrpp::planners {

void NaivePlanner::plan_core(const planning::PlanningContext& ctx, planning::Plan& plan) {
  const planning::Groups g = get_groups(ctx);
  for (const auto* group : {&g.new_active, &g.active}) {
    for (RobotId id : *group) {
      if (auto route = route_for_active(ctx.robots[id], nullptr))
        plan.paths[id] = std::move(route->nodes);
    }
  }
}

planning::PlannerInfo naive_planner_info() {
  struct NoSettings {};
  return planning::declare_planner<NoSettings>(
      "naive", "Naive",
      "each robot its own optimal route, ignoring the others (paper Alg. NaivePlanner; "
      "collides; throughput upper bound)",
      planning::ParamDeclarations<NoSettings>{},
      [](const NoSettings&) -> std::unique_ptr<planning::Planner> {
        return std::make_unique<NaivePlanner>();
      });
}

}  // namespace mrpp::planners
