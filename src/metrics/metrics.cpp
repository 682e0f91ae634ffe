#include "mrpp/metrics/metrics.hpp"

#include <algorithm>
#include <cmath>

namespace mrpp::metrics {

void compute_task_metrics(const std::vector<CompletedTask>& tasks, double duration, RunMetrics& m) {
  double sum_exec = 0.0, sum_opt = 0.0, sum_ratio = 0.0;
  int n = 0;
  for (const CompletedTask& t : tasks) {
    if (t.time > duration || !(t.optimal > 0.0)) continue;
    ++n;
    sum_exec += t.executed;
    sum_opt += t.optimal;
    sum_ratio += t.executed / t.optimal;
  }
  m.throughput = n;
  m.poe_task = n ? sum_ratio / n : 0.0;
  m.poe_avg = sum_opt > 0.0 ? sum_exec / sum_opt : 0.0;
}

double percentile(std::vector<double> sample, double p) {
  if (sample.empty()) return 0.0;
  std::sort(sample.begin(), sample.end());
  const double rank = std::ceil(p / 100.0 * static_cast<double>(sample.size()));
  const std::size_t i = static_cast<std::size_t>(std::clamp(rank, 1.0, double(sample.size())));
  return sample[i - 1];
}

nlohmann::ordered_json summary_json(const RunMetrics& m, bool timing) {
  nlohmann::ordered_json j;
  j["type"] = "summary";
  j["throughput"] = m.throughput;
  j["poe_task"] = m.poe_task;
  j["poe_avg"] = m.poe_avg;
  j["collisions"] = {{"node", m.collisions_node},
                     {"edge", m.collisions_edge},
                     {"crossing", m.collisions_crossing}};
  j["plan_calls"] = m.plan_calls;
  if (timing) {
    j["plan_wall_us_p50"] = m.plan_us_p50;
    j["plan_wall_us_p95"] = m.plan_us_p95;
    j["plan_wall_us_max"] = m.plan_us_max;
  }
  j["waiting_share"] = m.waiting_share;
  j["tasks_per_robot"] = m.tasks_per_robot;
  j["longest_stuck_s"] = m.longest_stuck_s;
  j["robots_stuck_at_end"] = m.robots_stuck_at_end;
  j["deadlocks"] = {{"detected", m.deadlocks_detected}, {"resolved", m.deadlocks_resolved}};
  j["longest_task_s"] = m.longest_task_s;
  j["longest_task_x_optimal"] = m.longest_task_x_optimal;
  j["oldest_open_task_s"] = m.oldest_open_task_s;
  j["tasks_open_over_600s"] = m.tasks_open_over_600s;
  j["task_p95_s"] = m.task_p95_s;
  return j;
}

}  // namespace mrpp::metrics
