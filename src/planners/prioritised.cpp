#include "mrpp/planners/prioritised.hpp"

namespace mrpp::planners {

void PrioritisedPlanner::plan_core(const planning::PlanningContext& ctx, planning::Plan& plan) {
  const planning::Groups g = get_groups(ctx);
  std::vector<RobotId> all;
  for (const auto* group : {&g.new_active, &g.active, &g.inactive})
    all.insert(all.end(), group->begin(), group->end());
  const std::vector<RobotId> order = get_priorities(all, h_);
  reserved_.clear();  // every node of the routes planned so far
  for (RobotId id : order) {
    const planning::RobotView& r = ctx.robots[id];
    if (!allow_routing(r)) continue;
    const routing::NodeSet& blocked = held_by_others(id, reserved_);
    auto route = route_for_active(r, &blocked);
    if (!route) continue;  // waits; its held nodes block the others already
    reserved_.insert(reserved_.end(), route->nodes.begin(), route->nodes.end());
    plan.paths[id] = std::move(route->nodes);
  }
}

namespace {

template <planning::Heuristic H>
planning::PlannerInfo pp_info(const char* name, const char* label, const char* what) {
  using planning::DeferralParams;
  planning::ParamDeclarations<DeferralParams> params(planning::registry_deferral_defaults());
  params.include(planning::deferral_declarations(),
                 [](DeferralParams& d) -> DeferralParams& { return d; });
  return planning::declare_planner<DeferralParams>(
      name, label,
      std::string("prioritised planning, ") + what + " (paper Alg. PrioritisedPlanner)", params,
      [name = std::string(name)](const DeferralParams& d) -> std::unique_ptr<planning::Planner> {
        return std::make_unique<PrioritisedPlanner>(name, H, d);
      });
}

}  // namespace

planning::PlannerInfo pp_name_planner_info() {
  return pp_info<planning::Heuristic::kName>("pp-name", "PP (name)", "robots ordered by name");
}
planning::PlannerInfo pp_shortest_route_planner_info() {
  return pp_info<planning::Heuristic::kClosestFirst>("pp-shortest-route", "PP (shortest route)",
                                                     "robot closest to its goal first");
}
planning::PlannerInfo pp_task_start_planner_info() {
  return pp_info<planning::Heuristic::kTaskStartTime>("pp-task-start", "PP (task start time)",
                                                      "longest on its task first");
}

}  // namespace mrpp::planners
