#pragma once
// Fragment Planner (paper Section III-E; Algorithms FragmentPlanner FindRoutes,
// GetCriticalPoints and AssignFragments), in its two variants:
//  - fragment-space-only: a critical point goes to the robot with the shortest route distance to
//    it (GetPriorities' distance_to_node);
//  - fragment-space-time: to the robot that reaches it first, using each edge's speed limit and
//    the robot's nominal speed (time_to_node).
// One global occupancy: every active robot routes on its filtered map (nodes held by others
// blocked). Critical points are the nodes on the routes of two or more robots. Walking its route,
// a robot keeps the nodes nobody else needs and the critical points it owns; its route is cut
// into fragments where ownership breaks, and it drives only the first. A robot with no route is
// passive (empty fragment) and tries again at every planning instance.
//
// Where the paper is silent or departs from the authors' earlier code (docs/planners.md):
//  - `own_goal` = "critical" (the paper: a robot's own goal is a critical point like any other)
//    or "owned" (earlier code: left out of the robot's own critical set; to stay collision-free
//    we read that as: the robot whose goal it is owns it).
//  - `pass` = "none" (the paper), "route" (earlier code: once a robot has won one critical
//    point it may also take any later one nobody has claimed yet) or "corridor" (ours: the same,
//    but only to the end of the corridor, the row or stretch of headland, that the won point is
//    in). Without it two robots meeting head-on in a row each win their half and meet in the
//    middle, which only spatial deferral then undoes; "route" lets one robot claim its whole
//    remaining route and starve everybody else.
//  - The "planner iteration order" of AssignFragments is by the priority metric at each robot's
//    first critical point (who gets there first goes first), ties by name.
//  - A fragment ends at the node before the first contested node (paper and earlier code agree).
//  - Deadlocks that fragmenting cannot prevent are resolved by spatial deferral
//    (planning/deferral.hpp), the paper's third conflict response in its Table I.

#include "mrpp/planning/base_planner.hpp"

namespace mrpp::planners {

enum class FragmentMetric { kDistance, kTime };

enum class PassRule { kNone, kCorridor, kRoute };

struct FragmentOptions {
  FragmentMetric metric = FragmentMetric::kTime;
  bool own_goal_owned = false;  ///< "owned" rule instead of the paper's "critical"
  PassRule pass = PassRule::kNone;
};

class FragmentPlanner final : public planning::BasePlanner {
 public:
  FragmentPlanner(std::string name, FragmentOptions o, planning::DeferralParams d)
      : BasePlanner(d), name_(std::move(name)), opt_(o) {}
  std::string_view name() const override { return name_; }

  /// All fragments of each robot's route at the last instance (the first is what it drives).
  /// Split on request: plan() builds only the first. Valid until the next plan().
  const std::vector<std::vector<std::vector<NodeId>>>& last_fragments() const;
  /// Owner of each critical point at the last instance.
  RobotId last_owner(NodeId v) const { return v < owner_.size() ? owner_[v] : kNoRobot; }

 protected:
  void plan_core(const planning::PlanningContext& ctx, planning::Plan& plan) override;

 private:
  struct Use {
    RobotId robot;
    std::uint32_t index;  // position of the node on that robot's route
  };
  double metric_at(RobotId r, std::uint32_t index) const { return prefix_[r][index]; }

  std::string name_;
  FragmentOptions opt_;
  std::vector<std::vector<NodeId>> routes_;
  std::vector<std::vector<EdgeId>> edges_;  // per robot: its route's edges
  // Per robot: the metric to each route node up to its last critical point (prefix_needed_ of
  // them), not beyond: nothing reads it there.
  std::vector<std::vector<double>> prefix_;
  std::vector<std::uint32_t> prefix_needed_;
  std::vector<std::vector<Use>> users_;  // per node: who routes through it
  std::vector<NodeId> touched_;
  std::vector<RobotId> owner_;  // per node (kNoRobot unless critical)
  routing::NodeSet claimed_;
  std::vector<int> corridor_of_;  // per node: index of its corridor, -1 at branching nodes
  const map::Map* corridors_for_ = nullptr;
  std::vector<std::uint32_t> driven_;  // per robot: length of its first fragment
  mutable bool fragments_ready_ = false;
  mutable std::vector<std::vector<std::vector<NodeId>>> fragments_;
};

planning::PlannerInfo fragment_space_only_planner_info();
planning::PlannerInfo fragment_space_time_planner_info();

}  // namespace mrpp::planners
