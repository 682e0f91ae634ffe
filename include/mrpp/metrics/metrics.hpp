#pragma once
// The paper's metrics (Section IV, equations 1 and 2) and a few more that users ask for.

#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

namespace mrpp::metrics {

/// One completed task, as the metrics need it.
struct CompletedTask {
  double time = 0.0;      ///< s, completion time
  double executed = 0.0;  ///< m, length of the edges driven since the task was given
  double optimal = 0.0;   ///< m, empty-map shortest route from the node the task was given at
};

struct RunMetrics {
  int throughput = 0;     ///< tasks completed with t <= duration
  double poe_task = 0.0;  ///< mean of executed/optimal (eq. 1)
  double poe_avg = 0.0;   ///< sum executed / sum optimal (eq. 2)
  int collisions_node = 0, collisions_edge = 0, collisions_crossing = 0;
  int plan_calls = 0;
  double plan_us_p50 = 0.0, plan_us_p95 = 0.0, plan_us_max = 0.0;  ///< compute per instance
  double waiting_share = 0.0;  ///< share of robot-time spent standing with an unreached goal
  std::vector<int> tasks_per_robot;
  // Liveness (mrpp/metrics/liveness.hpp has the definitions).
  double longest_stuck_s = 0.0;  ///< longest time any robot had a goal and got no closer to it
  int robots_stuck_at_end = 0;   ///< robots no closer to their goal for over 300 s at the end
  int deadlocks_detected = 0;    ///< deadlocks the planner reported
  int deadlocks_resolved = 0;    ///< of those, ones whose every robot progressed since
  double longest_task_s = 0.0;   ///< longest completed task, given to completed
  double longest_task_x_optimal = 0.0;  ///< that task's duration / its optimal (fastest) time
  double oldest_open_task_s = 0.0;      ///< age of the oldest task still open at the end
  int tasks_open_over_600s = 0;         ///< tasks open for over 600 s at the end
  double task_p95_s = 0.0;              ///< 95th percentile (nearest rank) of completed tasks
  double duration_s = 0.0;
  double sim_events = 0;  ///< departures + arrivals applied

  int collisions() const { return collisions_node + collisions_edge + collisions_crossing; }
};

/// Throughput and POE over the tasks completed within `duration`. Tasks with a zero optimal
/// length cannot happen (a goal is never the start) and are skipped defensively.
void compute_task_metrics(const std::vector<CompletedTask>& tasks, double duration, RunMetrics& m);

/// p-th percentile (0..100) by nearest rank of an unsorted sample; 0 for an empty one.
double percentile(std::vector<double> sample, double p);

/// The trace's summary object (docs/trace-format.md); `timing` adds the plan_wall_us_* fields.
nlohmann::ordered_json summary_json(const RunMetrics& m, bool timing);

}  // namespace mrpp::metrics
