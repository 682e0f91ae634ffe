#include "mrpp/metrics/liveness.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <utility>

#include "map/dijkstra.hpp"
#include "mrpp/map/map.hpp"
#include "mrpp/routing/permissions.hpp"
#include "mrpp/routing/route_search.hpp"

namespace mrpp::metrics {

std::vector<double> costs_to_goal(const map::Map& m, NodeId goal,
                                  const routing::EdgePermissions* allowed, bool by_time,
                                  double speed) {
  // Backwards from the goal along in-edges; an edge the robot may not take is never taken.
  std::vector<double> d;
  const double kNever = std::numeric_limits<double>::infinity();
  map::detail::dijkstra(
      m, goal, false,
      [&](EdgeId e) {
        if (allowed && !allowed->allows(e)) return kNever;
        const map::Edge& edge = m.edge(e);
        return by_time ? routing::traversal_time(edge, speed) : edge.length;
      },
      d);
  return d;
}

LivenessTracker::LivenessTracker(const map::Map& m, std::vector<RobotInfo> robots) : m_(m) {
  robots_.resize(robots.size());
  for (std::size_t i = 0; i < robots.size(); ++i) robots_[i].info = robots[i];
}

void LivenessTracker::task_given(std::size_t robot, double t, NodeId start, NodeId goal) {
  Robot& r = robots_[robot];
  r.has_task = true;
  r.task_t = t;
  r.last_progress_t = t;
  r.remaining = costs_to_goal(m_, goal, r.info.permissions, false, r.info.speed);
  r.best = r.remaining[start];
  r.optimal_time = costs_to_goal(m_, goal, r.info.permissions, true, r.info.speed)[start];
}

void LivenessTracker::progress(Robot& r, double t) {
  longest_gap_ = std::max(longest_gap_, t - r.last_progress_t);
  r.last_progress_t = t;
  for (std::size_t d : r.pending) {
    if (--deadlock_waiting_[d] == 0) ++deadlocks_resolved_;
  }
  r.pending.clear();
}

void LivenessTracker::arrived(std::size_t robot, double t, NodeId node) {
  Robot& r = robots_[robot];
  if (!r.has_task) return;
  const double left = r.remaining[node];
  if (left < r.best - kProgressEpsilon) {
    r.best = left;
    progress(r, t);
  }
}

void LivenessTracker::task_completed(std::size_t robot, double t) {
  Robot& r = robots_[robot];
  if (!r.has_task) return;
  const double took = t - r.task_t;
  durations_.push_back(took);
  // Ties keep the first, so the ratio is that of the earliest longest task.
  if (took > longest_task_) {
    longest_task_ = took;
    longest_task_optimal_ = r.optimal_time;
  }
  r.has_task = false;
}

void LivenessTracker::task_lost(std::size_t robot) {
  robots_[robot].has_task = false;
}

void LivenessTracker::deadlock(double, const std::vector<RobotId>& robots) {
  const std::size_t id = deadlock_waiting_.size();
  deadlock_waiting_.push_back(static_cast<int>(robots.size()));
  if (robots.empty()) {
    ++deadlocks_resolved_;  // nobody to wait for
    return;
  }
  for (RobotId i : robots) robots_[i].pending.push_back(id);
}

void LivenessTracker::finish(double end, RunMetrics& out) const {
  double longest_gap = longest_gap_;
  int stuck = 0;
  double oldest = 0.0;
  int old = 0;
  for (const Robot& r : robots_) {
    if (!r.has_task) continue;
    const double gap = end - r.last_progress_t;
    longest_gap = std::max(longest_gap, gap);
    if (gap > kStuckAfterS) ++stuck;
    const double age = end - r.task_t;
    oldest = std::max(oldest, age);
    if (age > kOldTaskS) ++old;
  }
  out.longest_stuck_s = longest_gap;
  out.robots_stuck_at_end = stuck;
  out.deadlocks_resolved = deadlocks_resolved_;
  out.longest_task_s = longest_task_;
  out.longest_task_x_optimal =
      longest_task_optimal_ > 0.0 ? longest_task_ / longest_task_optimal_ : 0.0;
  out.oldest_open_task_s = oldest;
  out.tasks_open_over_600s = old;
  out.task_p95_s = percentile(durations_, 95);
}

}  // namespace mrpp::metrics
