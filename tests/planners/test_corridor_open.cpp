// The Corridor Planner on open (through-row) farms: driving round a row held the other way, the
// stall timeout derived from the map's through corridors, and who steps aside at a row's mouth.
// Hand-worked cases.

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "mrpp/map/map.hpp"
#include "mrpp/planners/corridor.hpp"
#include "support/ascii_map.hpp"
#include "support/scene.hpp"

namespace {

using namespace mrpp::test::scene_names;  // NOLINT(google-build-using-namespace)
using mrpp::planners::CorridorOptions;
using mrpp::planners::CorridorPlanner;
using mrpp::test::Scene;

// Two through rows side by side between the branching nodes a2 and b2: r1-r2 (a2 r1 r2 b2, 21 m)
// and s1..s4 (a2 s1 ... s4 b2: 4 + 21 + 4 = 29 m, 8 m more; a line of the picture is 2 m); w1 and
// e1 are dead ends.
const char* const kTwoRows = R"(
w1-----a2-----r1-----r2-----b2-----e1
       |                    |
       s1-----s2-----s3-----s4
)";

// B (task start 0, planned first) at r2 goes west to r1 and so holds the row r1..r2 westwards; A
// (task start 1) at w1 goes east to e1, shortest through r1..r2 (35 m). Instance 1: B takes its
// grant and drives r2 -> r1; A's claim was built before B's grant, so it runs through the row;
// it gets w1 a2 (r1 is on B's path). Instance 2 (B on its way to r1, A still at w1):
//  - round_slack_m 20: the row ahead of A is held the other way; the way round through s1..s4
//    costs 8 m more, within the slack: A drives w1 a2 s1 s2 s3 s4 b2 e1;
//  - round_slack_m 3: it stays on the row's way and keeps w1 a2 (r1 is held by B).
TEST(CorridorRoundHeld, ARobotDrivesRoundARowHeldTheOtherWayWhenTheWayRoundIsShort) {
  for (const double slack : {20.0, 3.0}) {
    Scene s(kTwoRows);
    const RobotId b = s.add({"B", "r2", "r1", "", 0.0});
    const RobotId a = s.add({"A", "w1", "e1", "", 1.0});
    DeferralParams d;
    d.enabled = false;
    CorridorOptions o;
    o.horizon_s = 0.0;
    o.pass_slack_m = 0.0;
    o.round_slack_m = slack;
    CorridorPlanner p(o, d);
    Plan first = p.plan(s.ctx(0.0));
    ASSERT_EQ(s.names(first.paths[b]), (Names{"r2", "r1"})) << slack;
    ASSERT_EQ(s.names(first.paths[a]), (Names{"w1", "a2"})) << slack;
    const int row = p.table().corridor_of(s.map().node_id("r1"));
    ASSERT_TRUE(p.safety().holds(b, row));
    s.place(b, "r1", "r2");
    Plan second = p.plan(s.ctx(1.0));
    if (slack > 8.0) {
      EXPECT_EQ(s.names(second.paths[a]), (Names{"w1", "a2", "s1", "s2", "s3", "s4", "b2", "e1"}));
    } else {
      EXPECT_EQ(s.names(second.paths[a]), (Names{"w1", "a2"}));
    }
  }
}

// The through rows r1..r2 (a2 r1 r2 b2: 21 m) and s1..s4 (a2 s1 .. s4 b2: 29 m) at 1 m/s:
// 29 s; with s1..s4 and its links a2-s1, s4-b2 at 0.5 m/s: 58 s.
// The dead end e1..e4 (28 m, longer than either row) holds no convoy and does not count.
const char* const kRowsAndDeadEnd = R"(
w1-----a2-----r1-----r2-----b2-----e1-----e2-----e3-----e4
       |                    |
       s1-----s2-----s3-----s4
)";

TEST(CorridorStallTime, TheLongestThroughCorridorDriveCountsRowsAtTheirSpeedLimitsNotDeadEnds) {
  EXPECT_DOUBLE_EQ(mrpp::planners::longest_through_corridor_drive_s(
                       mrpp::test::ascii_map("rows", kRowsAndDeadEnd)),
                   29.0);
  mrpp::test::AsciiMapOptions slow;
  for (const auto& [u, v] : std::vector<std::pair<std::string, std::string>>{
           {"a2", "s1"}, {"s1", "s2"}, {"s2", "s3"}, {"s3", "s4"}, {"s4", "b2"}}) {
    mrpp::map::EdgeSpec e;
    e.max_speed = 0.5;
    slow.specs[mrpp::test::pair_key(u, v)] = e;
  }
  EXPECT_DOUBLE_EQ(mrpp::planners::longest_through_corridor_drive_s(
                       mrpp::test::ascii_map("slow rows", kRowsAndDeadEnd, slow)),
                   58.0);
}

// The planner raises deferral's stall timeout to the longest through-corridor drive (29 s here),
// never lowers it, and leaves it alone with stall_from_corridors off.
TEST(CorridorStallTime, ThePlannerRaisesTheStallTimeoutToTheLongestRowDrive) {
  struct Case {
    double configured;
    bool from_corridors;
    double expected;
  };
  for (const Case& c : {Case{5.0, true, 29.0}, Case{100.0, true, 100.0}, Case{5.0, false, 5.0}}) {
    Scene s(kRowsAndDeadEnd);
    s.add({"A", "w1", "e4", "", 0.0});
    DeferralParams d;
    d.stall_timeout_s = c.configured;
    CorridorOptions o;
    o.stall_from_corridors = c.from_corridors;
    CorridorPlanner p(o, d);
    p.plan(s.ctx(0.0));
    EXPECT_DOUBLE_EQ(p.stall_timeout(), c.expected) << c.configured << " " << c.from_corridors;
  }
}

// A row r1..r3 (a through corridor between the branching nodes a2 and b2); w1, s1 and e1 are
// dead ends. B has just finished a task at r2 and must go back out to w1; A, queued for the row,
// stands on its mouth a2 with its goal at r3. B waits for A (standing on a2, on B's way) and A
// for B (standing on r2): a cycle; B goes first (older task).
//  - outside_yields on: B stands in the row, A outside it on a wide place, so B leaves stepping
//    aside to A and stays; A steps aside to s1, the nearest node from which it can finish (off
//    B's way, B then waits for nobody). Its claim runs back through a2 into the row.
//  - off: B steps aside itself. No place before b2 is off A's claim (a2 r1 r2 r3) or lets it
//    finish, so it drives deeper, r2 r3 b2, out of the far end; that takes the row eastwards,
//    A's way, so A follows as far as r1 (r2 is B's), a convoy.
//  - on, but B has stood in the cycle 10 s already (idle since 0, now 10): as off.
const char* const kMouth = R"(
w1-----a2-----r1-----r2-----r3-----b2-----e1
       |
       s1
)";

TEST(CorridorOutsideYields, TheRobotOnTheWidePlaceStepsAsideNotTheOneInTheRow) {
  struct Case {
    bool yields;
    double now;
    Names b_path, a_path;
  };
  for (const Case& c :
       {Case{true, 0.0, {}, {"a2", "s1"}}, Case{false, 0.0, {"r2", "r3", "b2"}, {"a2", "r1"}},
        Case{true, 10.0, {"r2", "r3", "b2"}, {"a2", "r1"}}}) {
    Scene s(kMouth);
    const RobotId b = s.add({"B", "r2", "w1", "", 0.0});
    const RobotId a = s.add({"A", "a2", "r3", "", 1.0});
    DeferralParams d;
    d.enabled = false;
    CorridorOptions o;
    o.horizon_s = 0.0;
    o.outside_yields = c.yields;
    o.lowest_yields = false;  // the cases are worked for step-asides in priority order
    CorridorPlanner p(o, d);
    const Plan plan = p.plan(s.ctx(c.now));
    EXPECT_EQ(s.names(plan.paths[b]), c.b_path) << c.yields << " " << c.now;
    EXPECT_EQ(s.names(plan.paths[a]), c.a_path) << c.yields << " " << c.now;
  }
}

}  // namespace
