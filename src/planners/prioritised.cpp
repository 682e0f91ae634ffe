#include "mrpp/planners/prioritised.hpp"

namespace mrpp::planners {

planning::Plan PrioritisedPlanner::plan(const planning::PlanningContext& ctx) {
  begin_instance(ctx);
  planning::Plan plan;
  plan.paths.resize(ctx.robots.size());
  const planning::Groups g = get_groups(ctx);
  std::vector<RobotId> all;
  for (const auto* group : {&g.new_active, &g.active, &g.inactive})
    all.insert(all.end(), group->begin(), group->end());
  const std::vector<RobotId> order = get_priorities(all, h_);
  reserved_.clear();  // every node of the routes planned so far
  for (RobotId id : order) {
    const planning::RobotView& r = ctx.robots[id];
    const routing::NodeSet& blocked = held_by_others(id, reserved_);
    auto route = route_for_active(r, &blocked);
    if (!route) continue;  // waits; its held nodes block the others already
    reserved_.insert(reserved_.end(), route->nodes.begin(), route->nodes.end());
    plan.paths[id] = std::move(route->nodes);
  }
  return plan;
}

namespace {
template <planning::Heuristic H>
std::unique_ptr<planning::Planner> make_pp(const char* name) {
  return std::make_unique<PrioritisedPlanner>(name, H);
}
}  // namespace

planning::PlannerInfo pp_name_planner_info() {
  return {"pp-name", "PP (name)",
          "prioritised planning, robots ordered by name (paper Alg. PrioritisedPlanner)",
          {},
          [](const planning::ParamValues&) {
            return make_pp<planning::Heuristic::kName>("pp-name");
          }};
}

planning::PlannerInfo pp_shortest_route_planner_info() {
  return {"pp-shortest-route", "PP (shortest route)",
          "prioritised planning, robot closest to its goal first (paper Alg. PrioritisedPlanner)",
          {},
          [](const planning::ParamValues&) {
            return make_pp<planning::Heuristic::kClosestFirst>("pp-shortest-route");
          }};
}

planning::PlannerInfo pp_task_start_planner_info() {
  return {"pp-task-start", "PP (task start time)",
          "prioritised planning, longest on its task first (paper Alg. PrioritisedPlanner)",
          {},
          [](const planning::ParamValues&) {
            return make_pp<planning::Heuristic::kTaskStartTime>("pp-task-start");
          }};
}

}  // namespace mrpp::planners
