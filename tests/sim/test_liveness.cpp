// metrics::LivenessTracker on a hand-worked line map: task age, progress toward the goal (a robot
// driving back and forth is not progressing) and deadlocks resolved only by progress.

#include <gtest/gtest.h>

#include "mrpp/metrics/liveness.hpp"
#include "support/ascii_map.hpp"

namespace {

using mrpp::metrics::LivenessTracker;
using mrpp::metrics::RunMetrics;

//   a---b---c---d     4 m each; b-c limited to 0.5 m/s.
mrpp::map::Map line_map() {
  mrpp::test::AsciiMapOptions o;
  o.metres_per_column = 1.0;
  mrpp::map::EdgeSpec slow;
  slow.max_speed = 0.5;
  o.specs[mrpp::test::pair_key("b", "c")] = slow;
  return mrpp::test::ascii_map("line", "a---b---c---d", o);
}

TEST(Liveness, ShufflingIsNotProgressAndTaskAgesAreMeasured) {
  const auto m = line_map();
  auto n = [&](const char* name) { return *m.find_node(name); };
  LivenessTracker live(m, {{nullptr, 1.0}});
  // Task a -> d at 0: 12 m to go; fastest 4 s + 8 s (b-c at 0.5 m/s) + 4 s = 16 s.
  live.task_given(0, 0.0, n("a"), n("d"));
  live.deadlock(1.0, {0});
  live.arrived(0, 4.0, n("b"));  // 8 m left: progress (span 4 s), resolves the deadlock at 1
  live.deadlock(5.0, {0});
  live.arrived(0, 8.0, n("a"));   // back: 12 m
  live.arrived(0, 12.0, n("b"));  // 8 m again: not better than the best, no progress
  live.arrived(0, 20.0, n("c"));  // 4 m: progress after 16 s, resolves the deadlock at 5
  live.deadlock(21.0, {0});
  live.arrived(0, 24.0, n("d"));  // the goal: progress, resolves the one at 21
  live.task_completed(0, 24.0);   // 24 s = 1.5 x the 16 s optimal
  // Task d -> a at 24: c (8 m left) at 30 is progress; back at d at 40 is not, nor anything
  // after, so at the end (400) it has not progressed for 370 s: stuck.
  live.task_given(0, 24.0, n("d"), n("a"));
  live.arrived(0, 30.0, n("c"));
  live.deadlock(35.0, {0});  // never resolved
  live.arrived(0, 40.0, n("d"));
  RunMetrics r;
  live.finish(400.0, r);
  EXPECT_DOUBLE_EQ(r.longest_task_s, 24.0);
  EXPECT_DOUBLE_EQ(r.longest_task_x_optimal, 1.5);
  EXPECT_DOUBLE_EQ(r.task_p95_s, 24.0);
  EXPECT_DOUBLE_EQ(r.oldest_open_task_s, 376.0);
  EXPECT_EQ(r.tasks_open_over_600s, 0);
  EXPECT_EQ(r.robots_stuck_at_end, 1);
  EXPECT_DOUBLE_EQ(r.longest_stuck_s, 370.0);  // from the arrival at c (30 s) to 400
  EXPECT_EQ(r.deadlocks_resolved, 3);
}

TEST(Liveness, AWaitUnderThreeHundredSecondsIsNotStuckAndOldTasksAreCounted) {
  const auto m = line_map();
  auto n = [&](const char* name) { return *m.find_node(name); };
  LivenessTracker live(m, {{nullptr, 1.0}, {nullptr, 1.0}});
  live.task_given(0, 0.0, n("a"), n("b"));
  live.task_given(1, 100.0, n("d"), n("c"));
  // Robot 1 arrives at 710 after waiting 600 s; robot 0 never moves.
  live.arrived(1, 710.0, n("c"));
  live.task_completed(1, 710.0);
  live.task_given(1, 710.0, n("c"), n("d"));
  RunMetrics r;
  live.finish(1000.0, r);  // robot 0: 1000 s old, no progress; robot 1: 290 s, no progress
  EXPECT_EQ(r.robots_stuck_at_end, 1);
  EXPECT_EQ(r.tasks_open_over_600s, 1);
  EXPECT_DOUBLE_EQ(r.oldest_open_task_s, 1000.0);
  EXPECT_DOUBLE_EQ(r.longest_stuck_s, 1000.0);
  EXPECT_DOUBLE_EQ(r.longest_task_s, 610.0);
  EXPECT_DOUBLE_EQ(r.longest_task_x_optimal, 610.0 / 4.0);
}

}  // namespace
