#pragma once
// Liveness measured the way a farm manager sees it: how old tasks get, and whether each robot
// is getting any closer to its goal. Standing still is not the test (a robot waiting in a
// passing bay is fine, a robot shuffled back and forth between two nodes is not progressing).
//
//  * task age: a task is given at t0 and completed at t1; its duration is t1 - t0. Its optimal
//    time is the fastest route time from where it was given to its goal, over the robot's own
//    edges, at the robot's speed capped by each edge's max_speed.
//  * progress: the remaining distance of a robot is the empty-map shortest route length from the
//    node it reaches to its goal, over its own edges. It makes progress when it reaches a node
//    whose remaining distance is below the best seen since the task was given (reaching the goal
//    is progress). A robot with a goal that has not made progress for kStuckAfterS is stuck.
//  * a deadlock reported by the planner counts as resolved once every robot in it has made
//    progress after the plan that reported it.

#include <cstddef>
#include <vector>

#include "mrpp/core/ids.hpp"
#include "mrpp/metrics/metrics.hpp"

namespace mrpp::map {
class Map;
}
namespace mrpp::routing {
class EdgePermissions;
}

namespace mrpp::metrics {

inline constexpr double kStuckAfterS = 300.0;     ///< s without progress toward the goal
inline constexpr double kOldTaskS = 600.0;        ///< s: tasks_open_over_600s counts older ones
inline constexpr double kProgressEpsilon = 1e-9;  ///< m: smaller improvements are rounding

/// Per-node shortest route cost to `goal` over the edges `allowed` permits (null: every edge).
/// `by_time`: cost is length / min(speed, max_speed); otherwise length. Unreachable: infinity.
std::vector<double> costs_to_goal(const map::Map& m, NodeId goal,
                                  const routing::EdgePermissions* allowed, bool by_time,
                                  double speed);

/// Follows a simulation's task, arrival and deadlock events and fills the liveness fields of
/// RunMetrics. Robots are indexed 0..n-1 as in the simulation.
class LivenessTracker {
 public:
  struct RobotInfo {
    const routing::EdgePermissions* permissions = nullptr;
    double speed = 1.0;
  };
  LivenessTracker(const map::Map& m, std::vector<RobotInfo> robots);

  void task_given(std::size_t robot, double t, NodeId start, NodeId goal);
  /// The robot came to rest at `node` (call before task_completed when it is the goal).
  void arrived(std::size_t robot, double t, NodeId node);
  void task_completed(std::size_t robot, double t);
  /// The robot's open task is dropped uncompleted (a breakdown): it is no longer open.
  void task_lost(std::size_t robot);
  void deadlock(double t, const std::vector<RobotId>& robots);
  /// Closes the run at `end`: longest_stuck_s, robots_stuck_at_end, deadlocks_resolved and the
  /// task-age fields of `out`.
  void finish(double end, RunMetrics& out) const;

 private:
  struct Robot {
    RobotInfo info;
    bool has_task = false;
    double task_t = 0.0, optimal_time = 0.0;
    std::vector<double> remaining;  // per node, metres to the goal
    double best = 0.0;              // best remaining distance since the task was given
    double last_progress_t = 0.0;
    std::vector<std::size_t> pending;  // deadlocks still waiting for this robot's progress
  };
  void progress(Robot& r, double t);

  const map::Map& m_;
  std::vector<Robot> robots_;
  std::vector<int> deadlock_waiting_;  // per deadlock: robots yet to progress
  int deadlocks_resolved_ = 0;
  double longest_gap_ = 0.0;
  std::vector<double> durations_;  // completed tasks
  double longest_task_ = 0.0, longest_task_optimal_ = 0.0;
};

}  // namespace mrpp::metrics
