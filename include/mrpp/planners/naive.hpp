#pragma once
// Naive Planner (paper Section III-B, Algorithm NaivePlanner FindRoutes): every robot in the new
// and active groups drives its own optimal route on the empty map (blocking set = ∅), ignoring
// the others. Robots pass through each other; the simulator counts the collisions. It is the
// throughput upper bound the paper measures every other planner against.
// Departure: none. Routes are cached between instances (a suffix of a shortest route is a
// shortest route), which changes nothing but speed.

#include "mrpp/planning/base_planner.hpp"

namespace mrpp::planners {

class NaivePlanner final : public planning::BasePlanner {
 public:
  std::string_view name() const override { return "naive"; }
  bool allows_collisions() const override { return true; }
  void reset() override { cache_.clear(); }
  planning::Plan plan(const planning::PlanningContext& ctx) override;

 private:
  struct Cached {
    NodeId goal = kNoNode;
    std::vector<NodeId> route;
  };
  std::vector<Cached> cache_;
};

planning::PlannerInfo naive_planner_info();

}  // namespace mrpp::planners
