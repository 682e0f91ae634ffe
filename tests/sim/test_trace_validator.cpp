// The independent trace validator (tests/support/trace_validator.hpp) against small hand-made
// traces: it accepts a valid one and catches each broken rule.

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/trace_validator.hpp"

namespace {

using mrpp::trace_check::TraceCheckOptions;
using mrpp::trace_check::TraceReport;
using mrpp::trace_check::validate_trace;

// The map (all edges both ways, lengths in m, limits in m/s):
//
//        d (4,4)                 s4 (2,12)
//        | 4 m, 0.5 m/s           |
//   a ---- b ---- c ---- f   s1 --+-- s2     s3-s4 crosses s1-s2 at (2,10), not a node
// (0,0)  (4,0)  (8,0)  (12,0) (0,10)  (4,10)
//                               |
//                              s3 (2,8)
//
// Robots: r0 (1 m/s) at a, r1 (0.5 m/s) at c, r2 (1 m/s) at s1, r3 (1 m/s) at s3.
std::string header(const std::string& planner = "pp-name") {
  return R"({"type":"header","format":"mrpp-trace/1","planner":")" + planner +
         R"(","seed":1,"duration":20,"map":{"name":"tiny","nodes":[)"
         R"({"name":"a","x":0,"y":0},{"name":"b","x":4,"y":0},{"name":"c","x":8,"y":0},)"
         R"({"name":"d","x":4,"y":4},{"name":"f","x":12,"y":0},{"name":"s1","x":0,"y":10},)"
         R"({"name":"s2","x":4,"y":10},{"name":"s3","x":2,"y":8},{"name":"s4","x":2,"y":12}],)"
         R"("edges":[)"
         R"({"from":"a","to":"b","length":4,"max_speed":1},{"from":"b","to":"a","length":4,"max_speed":1},)"
         R"({"from":"b","to":"c","length":4,"max_speed":1},{"from":"c","to":"b","length":4,"max_speed":1},)"
         R"({"from":"b","to":"d","length":4,"max_speed":0.5},{"from":"d","to":"b","length":4,"max_speed":0.5},)"
         R"({"from":"c","to":"f","length":4,"max_speed":1},{"from":"f","to":"c","length":4,"max_speed":1},)"
         R"({"from":"s1","to":"s2","length":4,"max_speed":1},{"from":"s2","to":"s1","length":4,"max_speed":1},)"
         R"({"from":"s3","to":"s4","length":4,"max_speed":1},{"from":"s4","to":"s3","length":4,"max_speed":1}]},)"
         R"("robots":[{"name":"r0","speed":1,"start":"a"},{"name":"r1","speed":0.5,"start":"c"},)"
         R"({"name":"r2","speed":1,"start":"s1"},{"name":"r3","speed":1,"start":"s3"}]})";
}

std::string num(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

std::string summary(int throughput, double poe_task, double poe_avg, int plan_calls, int node = 0,
                    int edge = 0, int crossing = 0) {
  return R"({"type":"summary","throughput":)" + std::to_string(throughput) + R"(,"poe_task":)" +
         num(poe_task) + R"(,"poe_avg":)" + num(poe_avg) + R"(,"collisions":{"node":)" +
         std::to_string(node) + R"(,"edge":)" + std::to_string(edge) + R"(,"crossing":)" +
         std::to_string(crossing) + R"(},"plan_calls":)" + std::to_string(plan_calls) + "}";
}

std::string join(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

// A valid run, worked by hand:
//  t=0  r0 gets d (a-b-d, 8 m), r1 gets f (c-f, 4 m); both leave.
//  t=4  r0 reaches b (4 m at 1 m/s) and takes b->d (limit 0.5 m/s: 8 s).
//  t=8  r1 reaches f (4 m at its 0.5 m/s), completes, gets c back (4 m) and leaves.
//  t=12 r0 reaches d and completes (8 m driven).
//  t=16 r1 reaches c and completes.
// Three tasks done, every POE 1, two plan events.
std::vector<std::string> valid_lines() {
  return {
      header(),
      R"({"type":"task","t":0,"robot":"r0","goal":"d","start":"a","optimal":8})",
      R"({"type":"task","t":0,"robot":"r1","goal":"f","start":"c","optimal":4})",
      R"({"type":"plan","t":0,"fragments":{"r0":["a","b","d"],"r1":["c","f"]},"critical":["b"]})",
      R"({"type":"depart","t":0,"robot":"r0","from":"a","to":"b"})",
      R"({"type":"depart","t":0,"robot":"r1","from":"c","to":"f"})",
      R"({"type":"arrive","t":4,"robot":"r0","node":"b"})",
      R"({"type":"depart","t":4,"robot":"r0","from":"b","to":"d"})",
      R"({"type":"arrive","t":8,"robot":"r1","node":"f"})",
      R"({"type":"complete","t":8,"robot":"r1","goal":"f","executed":4,"optimal":4})",
      R"({"type":"task","t":8,"robot":"r1","goal":"c","start":"f","optimal":4})",
      R"({"type":"plan","t":8,"fragments":{"r1":["f","c"]}})",
      R"({"type":"depart","t":8,"robot":"r1","from":"f","to":"c"})",
      R"({"type":"arrive","t":12,"robot":"r0","node":"d"})",
      R"({"type":"complete","t":12,"robot":"r0","goal":"d","executed":8,"optimal":8})",
      R"({"type":"arrive","t":16,"robot":"r1","node":"c"})",
      R"({"type":"complete","t":16,"robot":"r1","goal":"c","executed":4,"optimal":4})",
      summary(3, 1.0, 1.0, 2),
  };
}

/// The valid run with line `index` (0-based) replaced.
std::string with_line(std::size_t index, const std::string& line) {
  auto lines = valid_lines();
  lines.at(index) = line;
  return join(lines);
}

/// Every violation is of `rule` (and there is at least one).
::testing::AssertionResult only(const TraceReport& report, const std::string& rule) {
  if (report.valid()) return ::testing::AssertionFailure() << "no violation, expected " << rule;
  for (const auto& v : report.violations) {
    if (v.rfind(rule + ":", 0) != 0)
      return ::testing::AssertionFailure()
             << "expected only " << rule << " violations, got " << report.describe();
  }
  return ::testing::AssertionSuccess();
}

// ---- valid traces ---------------------------------------------------------------------------

TEST(TraceValidator, AcceptsAValidTraceAndRecomputesItsMetrics) {
  const TraceReport r = validate_trace(join(valid_lines()));
  EXPECT_TRUE(r.valid()) << r.describe();
  EXPECT_EQ(r.metrics.throughput, 3);
  EXPECT_DOUBLE_EQ(r.metrics.poe_task, 1.0);
  EXPECT_DOUBLE_EQ(r.metrics.poe_avg, 1.0);
  EXPECT_EQ(r.metrics.plan_calls, 2);
  EXPECT_EQ(r.metrics.tasks, 3);
  EXPECT_EQ(r.metrics.departs, 4);
  EXPECT_EQ(r.metrics.arrives, 4);
  EXPECT_EQ(r.metrics.collisions(), 0);
}

TEST(TraceValidator, AcceptsMissingFinalNewlineAndExtraFields) {
  std::string t = join(valid_lines());
  t.pop_back();
  EXPECT_TRUE(validate_trace(t).valid()) << validate_trace(t).describe();
  // Fields may be added (the format's one way to grow), and wall_us appears with timing.
  const auto r = validate_trace(with_line(
      3, R"({"type":"plan","t":0,"wall_us":12,"deadlocks":[{"kind":"cycle","robots":["r0"]}],)"
         R"("deferrals":{"r1":"f"},"fragments":{"r0":["a","b","d"]},"note":"x"})"));
  EXPECT_TRUE(r.valid()) << r.describe();
}

TEST(TraceValidator, ComputesPoeFromExecutedAndOptimal) {
  // r0 goes a-b-c-b-d for its task to d: 16 m driven for an 8 m optimum. Its completion at t=20
  // (= duration) still counts.
  const std::string t = join({
      header(),
      R"({"type":"task","t":0,"robot":"r0","goal":"d","start":"a","optimal":8})",
      R"({"type":"plan","t":0})",
      R"({"type":"depart","t":0,"robot":"r0","from":"a","to":"b"})",
      R"({"type":"arrive","t":4,"robot":"r0","node":"b"})",
      R"({"type":"depart","t":4,"robot":"r0","from":"b","to":"c"})",
      R"({"type":"arrive","t":8,"robot":"r0","node":"c"})",
      R"({"type":"depart","t":8,"robot":"r0","from":"c","to":"b"})",
      R"({"type":"arrive","t":12,"robot":"r0","node":"b"})",
      R"({"type":"depart","t":12,"robot":"r0","from":"b","to":"d"})",
      R"({"type":"arrive","t":20,"robot":"r0","node":"d"})",
      R"({"type":"complete","t":20,"robot":"r0","goal":"d","executed":16,"optimal":8})",
      summary(1, 2.0, 2.0, 1),
  });
  // r1 stands on c: r0's move into c is a holding violation; use a header without r1 there.
  std::string moved = t;
  const std::string from = R"({"name":"r1","speed":0.5,"start":"c"})";
  moved.replace(moved.find(from), from.size(), R"({"name":"r1","speed":0.5,"start":"f"})");
  const TraceReport r = validate_trace(moved);
  EXPECT_TRUE(r.valid()) << r.describe();
  EXPECT_EQ(r.metrics.throughput, 1);
  EXPECT_DOUBLE_EQ(r.metrics.poe_avg, 2.0);
  // The same with r1 on c is caught.
  EXPECT_TRUE(validate_trace(t).mentions("held by 'r1'"));
}

// ---- format -----------------------------------------------------------------------------------

TEST(TraceValidator, HeaderMustComeFirst) {
  auto lines = valid_lines();
  std::swap(lines[0], lines[1]);
  const auto r = validate_trace(join(lines));
  EXPECT_TRUE(only(r, "format"));
  EXPECT_TRUE(r.mentions("first line is not the header"));
}

TEST(TraceValidator, FormatMustBeMrppTrace1) {
  std::string h = header();
  h.replace(h.find("mrpp-trace/1"), 12, "mrpp-trace/2");
  const auto r = validate_trace(with_line(0, h));
  EXPECT_TRUE(only(r, "format"));
  EXPECT_TRUE(r.mentions("mrpp-trace/2"));
}

TEST(TraceValidator, SummaryMustBeLast) {
  auto lines = valid_lines();
  lines.pop_back();
  EXPECT_TRUE(validate_trace(join(lines)).mentions("no summary"));
  auto moved = valid_lines();
  std::swap(moved[moved.size() - 1], moved[moved.size() - 2]);
  EXPECT_TRUE(validate_trace(join(moved)).mentions("summary is not the last line"));
}

TEST(TraceValidator, TimeMustNotDecrease) {
  // A plan event at t=7.5 after r1's arrival at t=8.
  auto lines = valid_lines();
  lines.insert(lines.begin() + 9, R"({"type":"plan","t":7.5})");
  const auto r = validate_trace(join(lines));
  EXPECT_TRUE(r.mentions("time decreases")) << r.describe();
}

TEST(TraceValidator, NamesMustExist) {
  EXPECT_TRUE(
      validate_trace(with_line(4, R"({"type":"depart","t":0,"robot":"r9","from":"a","to":"b"})"))
          .mentions("unknown robot 'r9'"));
  EXPECT_TRUE(
      validate_trace(with_line(4, R"({"type":"depart","t":0,"robot":"r0","from":"a","to":"zz"})"))
          .mentions("unknown node 'zz'"));
  EXPECT_TRUE(validate_trace(with_line(3, R"({"type":"plan","t":0,"fragments":{"r7":["a"]}})"))
                  .mentions("unknown robot 'r7'"));
  EXPECT_TRUE(validate_trace(with_line(3, R"({"type":"plan","t":0,"critical":["nowhere"]})"))
                  .mentions("unknown node 'nowhere'"));
}

TEST(TraceValidator, RejectsUnknownEventTypesAndBrokenLines) {
  auto lines = valid_lines();
  lines.insert(lines.begin() + 4, R"({"type":"teleport","t":0,"robot":"r0"})");
  EXPECT_TRUE(only(validate_trace(join(lines)), "format"));
  auto broken = valid_lines();
  broken.insert(broken.begin() + 4, R"({"type":"plan","t":0)");
  EXPECT_TRUE(validate_trace(join(broken)).mentions("not a JSON object"));
}

// ---- motion -----------------------------------------------------------------------------------

TEST(TraceValidator, CatchesATeleport) {
  // r0 is at b at t=4 but departs from d.
  const auto r =
      validate_trace(with_line(7, R"({"type":"depart","t":4,"robot":"r0","from":"d","to":"b"})"));
  EXPECT_TRUE(r.mentions("teleport")) << r.describe();
}

TEST(TraceValidator, CatchesADepartAlongANonEdge) {
  // a -> c skips b: there is no such edge.
  const auto r =
      validate_trace(with_line(4, R"({"type":"depart","t":0,"robot":"r0","from":"a","to":"d"})"));
  EXPECT_TRUE(r.mentions("no map edge")) << r.describe();
}

TEST(TraceValidator, CatchesATooFastTraversal) {
  // r0 does a->b (4 m at 1 m/s) in 3 s.
  auto lines = valid_lines();
  lines[6] = R"({"type":"arrive","t":3,"robot":"r0","node":"b"})";
  lines[7] = R"({"type":"depart","t":3,"robot":"r0","from":"b","to":"d"})";
  lines[13] = R"({"type":"arrive","t":11,"robot":"r0","node":"d"})";
  lines[14] = R"({"type":"complete","t":11,"robot":"r0","goal":"d","executed":8,"optimal":8})";
  const auto r = validate_trace(join(lines));
  EXPECT_TRUE(only(r, "motion"));
  EXPECT_TRUE(r.mentions("faster than")) << r.describe();
}

TEST(TraceValidator, UsesTheSlowerOfRobotSpeedAndEdgeLimit) {
  // r1 (0.5 m/s) on c->f (1 m/s limit) needs 8 s, not 4.
  auto slow_robot = valid_lines();
  slow_robot.insert(slow_robot.begin() + 6, R"({"type":"arrive","t":4,"robot":"r1","node":"f"})");
  EXPECT_TRUE(validate_trace(join(slow_robot)).mentions("traverses c->f in 4 s"));
  // r0 (1 m/s) on b->d (0.5 m/s limit) needs 8 s, not 4: its arrival moves from t=12 to t=8.
  auto lines = valid_lines();
  lines.erase(lines.begin() + 13, lines.begin() + 15);
  lines.insert(lines.begin() + 8,
               {R"({"type":"arrive","t":8,"robot":"r0","node":"d"})",
                R"({"type":"complete","t":8,"robot":"r0","goal":"d","executed":8,"optimal":8})"});
  const auto r = validate_trace(join(lines));
  EXPECT_TRUE(only(r, "motion"));
  EXPECT_TRUE(r.mentions("traverses b->d in 4 s")) << r.describe();
}

TEST(TraceValidator, CatchesADepartWhileMovingAndAnArriveWithoutDepart) {
  auto lines = valid_lines();
  lines.insert(lines.begin() + 5, R"({"type":"depart","t":0,"robot":"r0","from":"b","to":"c"})");
  EXPECT_TRUE(validate_trace(join(lines)).mentions("while still on edge a->b"));
  auto lines2 = valid_lines();
  lines2.insert(lines2.begin() + 4, R"({"type":"arrive","t":0,"robot":"r2","node":"s2"})");
  EXPECT_TRUE(validate_trace(join(lines2)).mentions("without having departed"));
}

TEST(TraceValidator, CatchesAnArriveAtAnotherNode) {
  const auto r = validate_trace(with_line(6, R"({"type":"arrive","t":4,"robot":"r0","node":"c"})"));
  EXPECT_TRUE(r.mentions("arrives at 'c' but departed along a->b")) << r.describe();
}

TEST(TraceValidator, CatchesAForbiddenEdgeForARestrictedRobot) {
  TraceCheckOptions o;
  o.allowed_edges["r0"] = {{"a", "b"}, {"b", "a"}};  // r0 may not use b->d
  const auto r = validate_trace(join(valid_lines()), o);
  EXPECT_TRUE(r.mentions("drives edge b->d, which it may not use")) << r.describe();
  // Its task to d is then unreachable for it, which the optimal check reports too.
  EXPECT_TRUE(r.mentions("unreachable"));
}

// ---- holding ----------------------------------------------------------------------------------

TEST(TraceValidator, CatchesTwoRobotsOnOneNode) {
  // r1 leaves c towards b at t=0, while r0 is on a->b and so holds b.
  auto lines = valid_lines();
  lines[5] = R"({"type":"depart","t":0,"robot":"r1","from":"c","to":"b"})";
  const auto r = validate_trace(join(lines));
  EXPECT_TRUE(r.mentions("holding: line 6")) << r.describe();
  EXPECT_TRUE(r.mentions("into 'b', held by 'r0'"));
}

TEST(TraceValidator, HeadOnIsAHoldingViolation) {
  // r0 reaches b, then r0 and r1 start towards each other on b->c and c->b: each enters the node
  // the other holds.
  const std::string t = join({
      header(),
      R"({"type":"plan","t":0})",
      R"({"type":"depart","t":0,"robot":"r0","from":"a","to":"b"})",
      R"({"type":"arrive","t":4,"robot":"r0","node":"b"})",
      R"({"type":"depart","t":4,"robot":"r0","from":"b","to":"c"})",
      R"({"type":"depart","t":4,"robot":"r1","from":"c","to":"b"})",
      summary(0, 0, 0, 1),
  });
  const auto r = validate_trace(t);
  EXPECT_TRUE(only(r, "holding"));
  EXPECT_TRUE(r.mentions("into 'c', held by 'r1'")) << r.describe();
  EXPECT_TRUE(r.mentions("into 'b', held by 'r0'")) << r.describe();
}

TEST(TraceValidator, EqualTimesTakeEffectInFileOrder) {
  // r0 goes a->b and r1 waits at c; at t=4 r0 arrives at b and leaves it for d; r1 may enter b at
  // t=8, when r0 has arrived at d, but only after that arrive in file order.
  const std::vector<std::string> base = {
      header(),
      R"({"type":"plan","t":0})",
      R"({"type":"depart","t":0,"robot":"r0","from":"a","to":"b"})",
      R"({"type":"arrive","t":4,"robot":"r0","node":"b"})",
      R"({"type":"depart","t":4,"robot":"r0","from":"b","to":"d"})",
      R"({"type":"arrive","t":12,"robot":"r0","node":"d"})",
      R"({"type":"depart","t":12,"robot":"r1","from":"c","to":"b"})",
      summary(0, 0, 0, 1),
  };
  EXPECT_TRUE(validate_trace(join(base)).valid()) << validate_trace(join(base)).describe();
  auto swapped = base;
  std::swap(swapped[5], swapped[6]);  // r1 enters b before r0 has left it (both at t=12)
  EXPECT_TRUE(only(validate_trace(join(swapped)), "holding"));
}

TEST(TraceValidator, RobotsMustStartOnDistinctNodes) {
  std::string h = header();
  const std::string from = R"({"name":"r1","speed":0.5,"start":"c"})";
  h.replace(h.find(from), from.size(), R"({"name":"r1","speed":0.5,"start":"a"})");
  EXPECT_TRUE(validate_trace(with_line(0, h)).mentions("start on the same node 'a'"));
}

// ---- crossing ---------------------------------------------------------------------------------

TEST(TraceValidator, CatchesACrossing) {
  const std::string t = join({
      header(),
      R"({"type":"plan","t":0})",
      R"({"type":"depart","t":0,"robot":"r2","from":"s1","to":"s2"})",
      R"({"type":"depart","t":1,"robot":"r3","from":"s3","to":"s4"})",
      R"({"type":"arrive","t":4,"robot":"r2","node":"s2"})",
      R"({"type":"arrive","t":5,"robot":"r3","node":"s4"})",
      summary(0, 0, 0, 1),
  });
  const auto r = validate_trace(t);
  EXPECT_TRUE(only(r, "crossing"));
  EXPECT_TRUE(r.mentions("'r3' on s3->s4 crosses robot 'r2' on s1->s2")) << r.describe();
  // One after the other is fine.
  const std::string later = join({
      header(),
      R"({"type":"plan","t":0})",
      R"({"type":"depart","t":0,"robot":"r2","from":"s1","to":"s2"})",
      R"({"type":"arrive","t":4,"robot":"r2","node":"s2"})",
      R"({"type":"depart","t":4,"robot":"r3","from":"s3","to":"s4"})",
      R"({"type":"arrive","t":8,"robot":"r3","node":"s4"})",
      summary(0, 0, 0, 1),
  });
  EXPECT_TRUE(validate_trace(later).valid()) << validate_trace(later).describe();
}

TEST(TraceValidator, SegmentTest) {
  using mrpp::trace_check::detail::Point;
  using mrpp::trace_check::detail::segments_meet_elsewhere;
  const std::vector<Point> none;
  // A proper X.
  EXPECT_TRUE(segments_meet_elsewhere({0, 0}, {4, 4}, {0, 4}, {4, 0}, none));
  // Apart, parallel, and collinear but disjoint.
  EXPECT_FALSE(segments_meet_elsewhere({0, 0}, {1, 1}, {3, 0}, {4, 2}, none));
  EXPECT_FALSE(segments_meet_elsewhere({0, 0}, {4, 0}, {0, 1}, {4, 1}, none));
  EXPECT_FALSE(segments_meet_elsewhere({0, 0}, {1, 0}, {2, 0}, {3, 0}, none));
  // A T: one end on the other's interior counts.
  EXPECT_TRUE(segments_meet_elsewhere({0, 0}, {4, 0}, {2, 0}, {2, 3}, none));
  // Sharing an end node: meeting there only is no crossing, overlapping beyond it is.
  EXPECT_FALSE(segments_meet_elsewhere({0, 0}, {4, 0}, {0, 0}, {0, 4}, {Point{0, 0}}));
  EXPECT_FALSE(segments_meet_elsewhere({0, 0}, {4, 0}, {4, 0}, {8, 0}, {Point{4, 0}}));
  EXPECT_TRUE(segments_meet_elsewhere({0, 0}, {4, 0}, {0, 0}, {8, 0}, {Point{0, 0}}));
  // Touching end to end without a shared node is a meeting point.
  EXPECT_TRUE(segments_meet_elsewhere({0, 0}, {4, 0}, {4, 0}, {8, 0}, none));
  // Collinear overlap.
  EXPECT_TRUE(segments_meet_elsewhere({0, 0}, {4, 0}, {2, 0}, {6, 0}, none));
}

// ---- fragments --------------------------------------------------------------------------------

TEST(TraceValidator, RobotsDriveOnlyAlongTheirFragments) {
  // r0 is given only a b: its move b->d at t=4 leaves its fragment.
  const auto r = validate_trace(
      with_line(3, R"({"type":"plan","t":0,"fragments":{"r0":["a","b"],"r1":["c","f"]}})"));
  EXPECT_TRUE(only(r, "fragment"));
  EXPECT_TRUE(r.mentions("departs along b->d, which is not a step of its fragment [a b]"))
      << r.describe();
  // A robot told to wait (empty fragment) may not move at all.
  const auto waits =
      validate_trace(with_line(3, R"({"type":"plan","t":0,"fragments":{"r0":[],"r1":["c","f"]}})"));
  EXPECT_TRUE(waits.mentions("departs along a->b, which is not a step of its fragment []"));
}

TEST(TraceValidator, FragmentsStartWhereTheRobotIsAndFollowEdges) {
  EXPECT_TRUE(validate_trace(with_line(3, R"({"type":"plan","t":0,"fragments":{"r0":["b","d"]}})"))
                  .mentions("fragment starts at 'b', but the robot plans from 'a'"));
  EXPECT_TRUE(validate_trace(with_line(3, R"({"type":"plan","t":0,"fragments":{"r0":["a","d"]}})"))
                  .mentions("fragment step a->d is no map edge"));
  // While on an edge a robot plans from the edge's end: r0, on a->b at t=2, may be given b d.
  auto lines = valid_lines();
  lines.insert(lines.begin() + 6, R"({"type":"plan","t":2,"fragments":{"r0":["b","d"]}})");
  lines.back() = summary(3, 1.0, 1.0, 3);
  EXPECT_TRUE(validate_trace(join(lines)).valid()) << validate_trace(join(lines)).describe();
}

// ---- tasks ------------------------------------------------------------------------------------

TEST(TraceValidator, CatchesAWrongOptimal) {
  auto lines = valid_lines();
  lines[1] = R"({"type":"task","t":0,"robot":"r0","goal":"d","start":"a","optimal":7.5})";
  lines[14] = R"({"type":"complete","t":12,"robot":"r0","goal":"d","executed":8,"optimal":7.5})";
  lines.back() = summary(3, (1.0 + 8.0 / 7.5 + 1.0) / 3.0, 16.0 / 15.5, 2);
  const auto r = validate_trace(join(lines));
  EXPECT_TRUE(only(r, "task"));
  EXPECT_TRUE(r.mentions("shortest path is 8")) << r.describe();
}

TEST(TraceValidator, CatchesBadTaskStartsAndGoals) {
  // Goal == start.
  EXPECT_TRUE(
      validate_trace(
          with_line(1, R"({"type":"task","t":0,"robot":"r0","goal":"a","start":"a","optimal":0})"))
          .mentions("is its start"));
  // Start is not where the robot is.
  EXPECT_TRUE(
      validate_trace(
          with_line(1, R"({"type":"task","t":0,"robot":"r0","goal":"d","start":"b","optimal":4})"))
          .mentions("is not its node 'a'"));
  // Goal held by another robot (r1 stands on c).
  EXPECT_TRUE(
      validate_trace(
          with_line(1, R"({"type":"task","t":0,"robot":"r0","goal":"c","start":"a","optimal":8})"))
          .mentions("goal 'c' is held by 'r1'"));
  // Goal is another robot's goal (r1's f).
  auto lines = valid_lines();
  lines.insert(lines.begin() + 3,
               R"({"type":"task","t":0,"robot":"r2","goal":"f","start":"s1","optimal":1})");
  EXPECT_TRUE(validate_trace(join(lines)).mentions("goal 'f' is the goal of 'r1'"));
  // A task while on an edge.
  auto moving = valid_lines();
  moving.insert(moving.begin() + 5,
                R"({"type":"task","t":0,"robot":"r0","goal":"f","start":"b","optimal":8})");
  EXPECT_TRUE(validate_trace(join(moving)).mentions("gets a task while on edge a->b"));
}

TEST(TraceValidator, CatchesBadCompletions) {
  // Executed does not add up (r0 drove 8 m).
  auto lines = valid_lines();
  lines[14] = R"({"type":"complete","t":12,"robot":"r0","goal":"d","executed":9,"optimal":8})";
  lines.back() = summary(3, (1.0 + 9.0 / 8.0 + 1.0) / 3.0, 17.0 / 16.0, 2);
  EXPECT_TRUE(validate_trace(join(lines)).mentions("sum to 8 m"));
  // Completing somewhere else than the goal.
  auto early = valid_lines();
  early.insert(early.begin() + 7,
               R"({"type":"complete","t":4,"robot":"r0","goal":"d","executed":4,"optimal":8})");
  EXPECT_TRUE(validate_trace(join(early)).mentions("completes 'd' standing at 'b'"));
  // Completing another goal.
  EXPECT_TRUE(
      validate_trace(
          with_line(
              14, R"({"type":"complete","t":12,"robot":"r0","goal":"b","executed":8,"optimal":8})"))
          .mentions("but its goal is 'd'"));
}

TEST(TraceValidator, CatchesLeavingTheGoalWithoutCompleting) {
  const std::string t = join({
      header(),
      R"({"type":"task","t":0,"robot":"r0","goal":"b","start":"a","optimal":4})",
      R"({"type":"plan","t":0})",
      R"({"type":"depart","t":0,"robot":"r0","from":"a","to":"b"})",
      R"({"type":"arrive","t":4,"robot":"r0","node":"b"})",
      R"({"type":"depart","t":4,"robot":"r0","from":"b","to":"d"})",
      summary(0, 0, 0, 1),
  });
  EXPECT_TRUE(validate_trace(t).mentions("leaves its goal 'b' without completing it"));
}

// ---- collisions -------------------------------------------------------------------------------

// Naive run: r1 drives c->b while r0 is on a->b (node conflict), and later r2/r3 cross.
std::vector<std::string> naive_lines() {
  return {
      header("naive"),
      R"({"type":"plan","t":0})",
      R"({"type":"depart","t":0,"robot":"r0","from":"a","to":"b"})",
      R"({"type":"depart","t":0,"robot":"r1","from":"c","to":"b"})",
      R"({"type":"collision","t":0,"kind":"node","robots":["r1","r0"]})",
      R"({"type":"depart","t":0,"robot":"r2","from":"s1","to":"s2"})",
      R"({"type":"depart","t":0,"robot":"r3","from":"s3","to":"s4"})",
      R"({"type":"collision","t":0,"kind":"crossing","robots":["r3","r2"]})",
      R"({"type":"arrive","t":4,"robot":"r0","node":"b"})",
      R"({"type":"arrive","t":4,"robot":"r2","node":"s2"})",
      R"({"type":"arrive","t":4,"robot":"r3","node":"s4"})",
      // r0 heads back along b->a (a is free: no conflict) ...
      R"({"type":"depart","t":4,"robot":"r0","from":"b","to":"a"})",
      R"({"type":"arrive","t":8,"robot":"r0","node":"a"})",
      R"({"type":"arrive","t":8,"robot":"r1","node":"b"})",
      // ... and r0 turns round onto a->b while r1 stands on b (node conflict only).
      R"({"type":"depart","t":8,"robot":"r0","from":"a","to":"b"})",
      R"({"type":"collision","t":8,"kind":"node","robots":["r0","r1"]})",
      // r1 goes b->a head-on with r0 on a->b: edge (reverse) and node (a is r0's from) conflict.
      R"({"type":"depart","t":8,"robot":"r1","from":"b","to":"a"})",
      R"({"type":"collision","t":8,"kind":"edge","robots":["r1","r0"]})",
      R"({"type":"collision","t":8,"kind":"node","robots":["r1","r0"]})",
      summary(0, 0, 0, 1, 3, 1, 1),
  };
}

TEST(TraceValidator, NaiveConflictsAreCountedNotForbidden) {
  const auto r = validate_trace(join(naive_lines()));
  EXPECT_TRUE(r.valid()) << r.describe();
  EXPECT_EQ(r.metrics.collisions_node, 3);
  EXPECT_EQ(r.metrics.collisions_edge, 1);
  EXPECT_EQ(r.metrics.collisions_crossing, 1);
}

TEST(TraceValidator, NaiveCountsMustMatchTheSummaryAndTheEvents) {
  auto wrong_summary = naive_lines();
  wrong_summary.back() = summary(0, 0, 0, 1, 2, 1, 1);
  EXPECT_TRUE(only(validate_trace(join(wrong_summary)), "metrics"));
  EXPECT_TRUE(
      validate_trace(join(wrong_summary)).mentions("collisions.node is 2, the trace gives 3"));
  // A collision event missing.
  auto missing = naive_lines();
  missing.erase(missing.begin() + 7);
  EXPECT_TRUE(validate_trace(join(missing)).mentions("differ from the validator's count"));
  // A collision event the validator does not see (r2 and r0 never meet).
  auto invented = naive_lines();
  invented[4] = R"({"type":"collision","t":0,"kind":"node","robots":["r1","r2"]})";
  EXPECT_TRUE(validate_trace(join(invented)).mentions("which the validator does not see"));
}

TEST(TraceValidator, CollisionsAreViolationsForOtherPlanners) {
  auto lines = naive_lines();
  lines[0] = header("pp-name");
  const auto r = validate_trace(join(lines));
  EXPECT_TRUE(r.mentions("holding:"));
  EXPECT_TRUE(r.mentions("crossing:"));
  EXPECT_TRUE(r.mentions("collision: line 5"));
  EXPECT_TRUE(r.mentions("summary counts 3 node collisions"));
  // A collision count in the summary alone is one too.
  auto counted = valid_lines();
  counted.back() = summary(3, 1.0, 1.0, 2, 0, 1, 0);
  EXPECT_TRUE(only(validate_trace(join(counted)), "collision"));
}

// ---- metrics ----------------------------------------------------------------------------------

TEST(TraceValidator, CatchesAWrongSummaryThroughput) {
  auto lines = valid_lines();
  lines.back() = summary(4, 1.0, 1.0, 2);
  const auto r = validate_trace(join(lines));
  EXPECT_TRUE(only(r, "metrics"));
  EXPECT_TRUE(r.mentions("throughput is 4, the trace gives 3")) << r.describe();
}

TEST(TraceValidator, CatchesWrongPoeAndPlanCalls) {
  auto lines = valid_lines();
  lines.back() = summary(3, 1.1, 1.0, 2);
  EXPECT_TRUE(validate_trace(join(lines)).mentions("poe_task"));
  lines.back() = summary(3, 1.0, 0.9, 2);
  EXPECT_TRUE(validate_trace(join(lines)).mentions("poe_avg"));
  lines.back() = summary(3, 1.0, 1.0, 3);
  EXPECT_TRUE(validate_trace(join(lines)).mentions("plan_calls is 3, the trace gives 2"));
}

TEST(TraceValidator, ThroughputCountsOnlyCompletionsWithinTheDuration) {
  // Duration 15: r1's completion at t=16 does not count.
  auto lines = valid_lines();
  std::string h = header();
  h.replace(h.find(R"("duration":20)"), 13, R"("duration":15)");
  lines[0] = h;
  lines.back() = summary(2, 1.0, 1.0, 2);
  const auto r = validate_trace(join(lines));
  EXPECT_TRUE(r.valid()) << r.describe();
  EXPECT_EQ(r.metrics.throughput, 2);
  EXPECT_EQ(r.metrics.completes, 3);
}

// ---- liveness --------------------------------------------------------------------------------

/// `summary_line` with `extra`'s keys added (the liveness fields).
std::string with_fields(const std::string& summary_line, const nlohmann::json& extra) {
  nlohmann::json j = nlohmann::json::parse(summary_line);
  for (auto it = extra.begin(); it != extra.end(); ++it) j[it.key()] = it.value();
  return j.dump();
}

TEST(TraceValidator, RecomputesTaskAgesOfTheValidRun) {
  // Worked from valid_lines(): r0 a->d given at 0, done at 12; its fastest route is a-b (4 s)
  // then b-d at 0.5 m/s (8 s), so 12 s: 1.0 x optimal. r1 c->f 0..8 and f->c 8..16, 8 s each
  // (4 m at 0.5 m/s). Durations 12, 8, 8: longest 12, p95 (3rd of 3) 12. Nothing open at 20.
  // Progress: r0 at 4 (b, 4 m left) and 12 (d); r1 at 8 and 16: the longest span is 8 s.
  auto lines = valid_lines();
  const TraceReport r = validate_trace(join(lines));
  EXPECT_DOUBLE_EQ(r.metrics.longest_task_s, 12.0);
  EXPECT_DOUBLE_EQ(r.metrics.longest_task_x_optimal, 1.0);
  EXPECT_DOUBLE_EQ(r.metrics.task_p95_s, 12.0);
  EXPECT_EQ(r.metrics.oldest_open_task_s, 0.0);
  EXPECT_EQ(r.metrics.tasks_open_over_600s, 0);
  EXPECT_DOUBLE_EQ(r.metrics.longest_stuck_s, 8.0);
  EXPECT_EQ(r.metrics.robots_stuck_at_end, 0);

  const nlohmann::json right{{"longest_task_s", 12},      {"longest_task_x_optimal", 1},
                             {"task_p95_s", 12},          {"oldest_open_task_s", 0},
                             {"tasks_open_over_600s", 0}, {"longest_stuck_s", 8},
                             {"robots_stuck_at_end", 0}};
  lines.back() = with_fields(lines.back(), right);
  EXPECT_TRUE(validate_trace(join(lines)).valid()) << validate_trace(join(lines)).describe();
  nlohmann::json wrong = right;
  wrong["task_p95_s"] = 8;
  lines.back() = with_fields(valid_lines().back(), wrong);
  const TraceReport bad = validate_trace(join(lines));
  EXPECT_TRUE(only(bad, "liveness"));
  EXPECT_TRUE(bad.mentions("summary task_p95_s is 8, the trace gives 12")) << bad.describe();
}

TEST(TraceValidator, ShufflingIsNotProgressAndDeadlocksResolveOnProgress) {
  // r0 gets d at a (8 m to go), reaches b at 4 (4 m: progress), goes back to a at 8 and to b
  // again at 12 (4 m, no better than before: no progress). Plans at 1 and 5 report a deadlock of
  // r0: the first is resolved by its progress at 4, the second never. At the end (20) r0 has
  // made no progress for 16 s and its task is 20 s old.
  const std::vector<std::string> lines{
      header(),
      R"({"type":"task","t":0,"robot":"r0","goal":"d","start":"a","optimal":8})",
      R"({"type":"depart","t":0,"robot":"r0","from":"a","to":"b"})",
      R"({"type":"plan","t":1,"deadlocks":[{"kind":"stall","resolution":"deferral","robots":["r0"]}]})",
      R"({"type":"arrive","t":4,"robot":"r0","node":"b"})",
      R"({"type":"depart","t":4,"robot":"r0","from":"b","to":"a"})",
      R"({"type":"plan","t":5,"deadlocks":[{"kind":"stall","resolution":"deferral","robots":["r0"]}]})",
      R"({"type":"arrive","t":8,"robot":"r0","node":"a"})",
      R"({"type":"depart","t":8,"robot":"r0","from":"a","to":"b"})",
      R"({"type":"arrive","t":12,"robot":"r0","node":"b"})",
      with_fields(summary(0, 0, 0, 2), {{"longest_stuck_s", 16},
                                        {"robots_stuck_at_end", 0},
                                        {"deadlocks", {{"detected", 2}, {"resolved", 1}}},
                                        {"longest_task_s", 0},
                                        {"longest_task_x_optimal", 0},
                                        {"oldest_open_task_s", 20},
                                        {"tasks_open_over_600s", 0},
                                        {"task_p95_s", 0}}),
  };
  const TraceReport r = validate_trace(join(lines));
  EXPECT_TRUE(r.valid()) << r.describe();
  EXPECT_DOUBLE_EQ(r.metrics.longest_stuck_s, 16.0);
  EXPECT_EQ(r.metrics.deadlocks_detected, 2);
  EXPECT_EQ(r.metrics.deadlocks_resolved, 1);
  EXPECT_DOUBLE_EQ(r.metrics.oldest_open_task_s, 20.0);

  auto claims_all = lines;
  claims_all.back() =
      with_fields(claims_all.back(), {{"deadlocks", {{"detected", 2}, {"resolved", 2}}}});
  EXPECT_TRUE(validate_trace(join(claims_all))
                  .mentions("summary deadlocks.resolved is 2, the trace gives 1"));
}

}  // namespace
