#pragma once
// The paper's BasePlanner (Section III-A): behaviour shared by every planner, written once.
//  - GetGroups (Algorithm 1): new active, active, inactive;
//  - RouteForActive (Algorithm 2) over a per-robot filtered map: the robot's permissible
//    sub-graph minus a blocking set, without copying the map;
//  - AllowRouting (Algorithm 3);
//  - GetPriorities (Algorithm 4) with its five heuristics.
// Departures from the paper, all documented in docs/planners.md:
//  - Groups: a robot is "new active" until it has been given a non-empty path for its current
//    task (so a robot that found no route stays new and keeps trying, as the paper's passive
//    robots do), "active" afterwards, "inactive" when it has no goal or stands on it.
//  - closest_first scores the robot's current empty-map distance to its goal (the paper's
//    |optimal_route|, refreshed as the robot moves); ties everywhere are broken by name.
//  - distance_to_node / time_to_node add what is left of the edge a moving robot is on.

#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "mrpp/planning/deferral.hpp"
#include "mrpp/planning/planner.hpp"
#include "mrpp/routing/node_set.hpp"
#include "mrpp/routing/route_search.hpp"

namespace mrpp::planning {

enum class Heuristic { kName, kTaskStartTime, kClosestFirst, kDistanceToNode, kTimeToNode };

struct Groups {
  std::vector<RobotId> new_active;  ///< 𝒩: has a goal, has not been given a path for it yet
  std::vector<RobotId> active;      ///< 𝒞: executing a path towards its goal
  std::vector<RobotId> inactive;    ///< ℐ: no goal, or standing on it
};

class BasePlanner : public Planner {
 public:
  explicit BasePlanner(DeferralParams deferral = {});
  ~BasePlanner() override;
  BasePlanner(const BasePlanner&) = delete;
  BasePlanner& operator=(const BasePlanner&) = delete;

  /// Shared frame of every instance: records who holds what, runs spatial deferral (deferred
  /// robots are routed to their side nodes first and hidden from plan_core as goal-less), then
  /// lets the planner decide for everyone else.
  Plan plan(const PlanningContext& ctx) final;
  /// Filtered routes reused from an earlier instance instead of searched (for tests and
  /// benchmarks).
  std::size_t reused_filtered_routes() const;
  /// Filtered searches answered by repeating an earlier search's answer because none of the
  /// nodes it read changed (for tests and benchmarks).
  std::size_t repeated_searches() const;
  /// Incremental replanning (on by default): a filtered search is not run again while none of
  /// the nodes the robot's last search read has changed. Off: every such search runs (the test
  /// hook that checks incremental plans against full ones).
  void set_incremental(bool on);

  void reset() override;

  /// Benchmark hook: while set, every plan() on this thread appends the CPU time it took
  /// (microseconds, this thread's clock) to `out`; null stops it.
  static void record_cpu_times(std::vector<double>* out);

 protected:
  /// The planner's own algorithm. `ctx` is the effective view (deferred robots have no goal);
  /// `plan.paths` is sized already and holds the deferred robots' paths: fill the others.
  virtual void plan_core(const PlanningContext& ctx, Plan& plan) = 0;

  /// Called before deferral and plan_core with `view` a copy of ctx.robots: a planner that keeps
  /// some robots waiting (admission control) clears their goals there, so that deferral and
  /// plan_core both see them as parked, and returns true. The default leaves the view unused.
  virtual bool screen(const PlanningContext& ctx, std::vector<RobotView>& view);

  /// Deferral's stall timeout (DeferralParams::stall_timeout_s), for planners that derive it
  /// from the map.
  void set_stall_timeout(double s);
  double stall_timeout() const;
  /// Deferral's hold_max_s (the longest a robot sent aside holds its side node).
  void set_hold_max(double s);
  double hold_max() const;

  /// Sizes the buffers for this map and fleet and records who holds what (called by plan()).
  void begin_instance(const PlanningContext& ctx);

  Groups get_groups(const PlanningContext& ctx) const;

  /// Algorithm 3: a goal, not already there, both nodes on the map.
  bool allow_routing(const RobotView& r) const;

  /// Algorithm 2: the robot's route from `at` to `goal` over its permissible sub-graph, avoiding
  /// `blocked` (null: the empty map). nullopt when routing is not allowed or there is no route.
  /// The route carries its edge ids. Searches are skipped where the answer is known, never
  /// changing its length:
  ///  - a robot's empty-map shortest route is cached per task: when none of its remaining nodes
  ///    is blocked it is also the shortest on the filtered map;
  ///  - on the plain filtered map (held_by_others without extra nodes) the robot's last filtered
  ///    route is reused while it stays on it, none of its nodes got blocked, and no node freed
  ///    since could shorten it (by the lower bound through that node);
  ///  - a goal in no free piece next to the robot has no route;
  ///  - on the plain filtered map, a search from where the robot's last search started, to the
  ///    same goal, repeats that search's answer while none of the nodes it read changed (exact:
  ///    the same answer the search would give).
  std::optional<routing::Route> route_for_active(const RobotView& r,
                                                 const routing::NodeSet* blocked);

  /// The robot's empty-map shortest route from `at` to its goal (the per-task cache; empty when it
  /// has no goal, stands on it, or cannot reach it). Valid until the robot's next cache refresh.
  std::span<const NodeId> empty_map_route(const RobotView& r);

  /// The nodes held by robots other than `self` (at rest: its node; on an edge: both ends), the
  /// routes reserved for deferred robots, and the extra nodes given. Valid until the next call.
  const routing::NodeSet& held_by_others(RobotId self, std::span<const NodeId> extra = {});

  /// Robot holding node n (kNoRobot if free). With colliding planners, any one of them.
  RobotId holder(NodeId n) const;

  /// Algorithm 4: `robots` ordered highest priority first. `routes` (indexed by RobotId, may hold
  /// empty routes) and `target` are needed for kDistanceToNode and kTimeToNode.
  std::vector<RobotId> get_priorities(std::span<const RobotId> robots, Heuristic h,
                                      const std::vector<std::vector<NodeId>>* routes = nullptr,
                                      NodeId target = kNoNode);

  /// Empty-map distance (m) from the robot's `at` to its goal, cached per instance.
  double distance_to_goal(const RobotView& r);

  const PlanningContext& ctx() const;
  const map::Map& map() const { return *ctx().map; }
  routing::RouteSearch& search();

 private:
  // Every cache carried between instances lives in src/planning/base_planner_state.hpp.
  struct State;
  std::unique_ptr<State> s_;
};

}  // namespace mrpp::planning
