#pragma once
// Naive Planner (paper Section III-B, Algorithm NaivePlanner FindRoutes): every robot in the new
// and active groups drives its own optimal route on the empty map (blocking set = ∅), ignoring
// the others. Robots pass through each other; the simulator counts the collisions. It is the
// throughput upper bound the paper measures every other planner against.
// Departure: none.

#include "mrpp/planning/base_planner.hpp"

namespace mrpp::planners {

class NaivePlanner final : public planning::BasePlanner {
 public:
  // Robots pass through each other, so nothing ever needs moving aside.
  NaivePlanner() : BasePlanner(planning::DeferralParams{.enabled = false}) {}
  std::string_view name() const override { return "naive"; }
  bool allows_collisions() const override { return true; }

 protected:
  void plan_core(const planning::PlanningContext& ctx, planning::Plan& plan) override;
};

planning::PlannerInfo naive_planner_info();

}  // namespace mrpp::planners
