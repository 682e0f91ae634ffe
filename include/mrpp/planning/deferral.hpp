#pragma once
// Spatial deferral: the paper's third conflict response for the Fragment Planner (Table I,
// "Waiting / Partial Route Execution / Spatial Deferral"), made general so that PP and PBS can use
// it too. Farm rows are single-track, so robots can block each other for good: head-on in a row,
// a robot standing on the only way out of another's dead-end row, or a cycle of robots each
// waiting for the next. The resolver
//  - builds a wait-for graph: a waits for b when b holds a node on a's desired route (its
//    shortest route on the empty map, over its permissible sub-graph);
//  - detects a deadlock when idle robots form a wait-for cycle (after `cycle_confirm_s` of
//    idleness, so a wait that the next arrival resolves is not one), or when a robot has stood
//    still for `stall_timeout_s` behind an idle robot;
//  - resolves it by sending one robot aside: to the nearest free node that is on no deadlocked
//    robot's desired route and nobody's goal, reachable now; it holds there until the robots it
//    made way for have moved (or `hold_max_s` passes), then resumes its task.
// While deferred, a robot is planned first: its route to the side node is reserved (blocked) for
// every other robot, so whichever planner runs cannot hand its way to anybody else.
// A robot that has stood still for `stall_timeout_s` although nobody stands in its way is
// starved: the others' routes keep taking its way (prioritised planning with a fixed order does
// this). It is then planned first the same way, with its route to its goal reserved, until that
// task is done.

#include <functional>
#include <span>
#include <vector>

#include "mrpp/planning/planner.hpp"
#include "mrpp/routing/node_set.hpp"
#include "mrpp/routing/route_search.hpp"

namespace mrpp::planning {

struct DeferralParams {
  bool enabled = true;
  double cycle_confirm_s = 5.0;   ///< idle time before a wait-for cycle counts as a deadlock
  double stall_timeout_s = 60.0;  ///< idle time before a robot behind an idle robot counts
  double hold_max_s = 60.0;       ///< longest a deferred robot holds its side node
  double give_up_s = 120.0;       ///< a deferral whose robot cannot reach its side node ends
  bool reserve_way = true;        ///< a prioritised robot whose way is held reserves the rest
};

/// The deferral parameters as registry parameters, shared by every planner that defers (the
/// default of `reserve_way` differs by planner: measured, see docs/planners.md).
std::vector<ParamSpec> deferral_param_specs(bool reserve_way_default = true);
DeferralParams deferral_params_from(const ParamValues& values);

class DeferralResolver {
 public:
  explicit DeferralResolver(DeferralParams p = {}) : params_(p) {}

  /// Updates deferrals for this instance. `holder` gives the robot holding each node (kNoRobot:
  /// free). Fills `effective` (a copy of ctx.robots where deferred robots have no goal, so the
  /// planner leaves them alone), the reserved nodes (deferred robots' routes), the paths of
  /// deferred robots, and the deadlock / deferral reports.
  /// `desired` gives a robot's desired route: its empty-map shortest route from where it is (the
  /// BasePlanner's per-task cache; empty when it has no goal or is on it), valid for the instance.
  using DesiredRoute = std::function<std::span<const NodeId>(const RobotView&)>;
  void update(const PlanningContext& ctx, const std::vector<RobotId>& holder,
              routing::RouteSearch& search, const DesiredRoute& desired,
              std::vector<RobotView>& effective, std::vector<NodeId>& reserved, Plan& plan);

  void reset() {
    deferred_.clear();
    priority_.clear();
  }
  bool is_deferred(RobotId r) const { return r < deferred_.size() && deferred_[r].active; }

 private:
  struct Priority {
    bool active = false;
    double task_start = 0.0;  // the task it was given priority for
  };
  struct Deferral {
    bool active = false;
    NodeId side = kNoNode;
    double since = 0.0;        // when the deferral began
    double arrived_at = -1.0;  // when the robot reached its side node (-1: not yet)
    std::vector<RobotId> beneficiaries;
  };
  std::span<const NodeId> desired_route(const RobotView& r);
  NodeId find_side_node(const RobotView& r, const std::vector<RobotId>& holder,
                        const routing::NodeSet& avoid, const PlanningContext& ctx,
                        double& distance);
  bool done(const Deferral& d, const RobotView& r, const PlanningContext& ctx) const;

  DeferralParams params_;
  std::vector<Deferral> deferred_;
  std::vector<Priority> priority_;
  const DesiredRoute* desired_fn_ = nullptr;  // set during update()
  std::vector<std::span<const NodeId>> desired_;
  std::vector<char> desired_ok_;
  routing::NodeSet avoid_, visited_;
  std::vector<NodeId> goal_owner_;
};

}  // namespace mrpp::planning
