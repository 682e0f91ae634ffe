#pragma once
// Prioritised Planner (paper Section III-C, Algorithm PrioritisedPlanner FindRoutes, after
// Erdmann & Lozano-Perez 1987): one global order by a heuristic (name, shortest route to the
// goal, or time since task start); robots are routed in that order, each on its filtered map:
// its permissible sub-graph minus the nodes other robots hold and every node of the routes of the
// robots before it. A robot with no route waits where it is and tries again at the next planning
// instance.
// Departures: none from the algorithm. Robots on an edge are routed from the edge's end node.

#include "mrpp/planning/base_planner.hpp"

namespace mrpp::planners {

class PrioritisedPlanner final : public planning::BasePlanner {
 public:
  PrioritisedPlanner(std::string name, planning::Heuristic h, planning::DeferralParams d)
      : BasePlanner(d), name_(std::move(name)), h_(h) {}
  std::string_view name() const override { return name_; }

 protected:
  void plan_core(const planning::PlanningContext& ctx, planning::Plan& plan) override;

 private:
  std::string name_;
  planning::Heuristic h_;
  std::vector<NodeId> reserved_;
};

planning::PlannerInfo pp_name_planner_info();
planning::PlannerInfo pp_shortest_route_planner_info();
planning::PlannerInfo pp_task_start_planner_info();

}  // namespace mrpp::planners
