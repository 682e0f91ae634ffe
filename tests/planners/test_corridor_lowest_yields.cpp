// The Corridor Planner's choice of who steps aside in a cycle of waiting
// (CorridorOptions::lowest_yields, src/planners/corridor/lowest_yields.cpp). Hand-worked cases.

#include <gtest/gtest.h>

#include "mrpp/planners/corridor.hpp"
#include "support/scene.hpp"

namespace {

using namespace mrpp::test::scene_names;  // NOLINT(google-build-using-namespace)
using mrpp::planners::CorridorOptions;
using mrpp::planners::CorridorPlanner;
using mrpp::test::Scene;

CorridorPlanner planner(bool lowest_yields) {
  DeferralParams d;
  d.enabled = false;
  CorridorOptions o;
  o.horizon_s = 0.0;
  o.outside_yields = false;
  o.lowest_yields = lowest_yields;
  return CorridorPlanner(o, d);
}

// x2 and b1 are branching nodes (wide places), each with a dead end off it (y1, z1); w1 and e1
// are dead ends too. A (older task, planned first) at x2 goes east to e1, B at b1 west to w1:
// each stands on the other's claim, a cycle, and neither can move.
//  - lowest_yields on: B, the lower priority, steps aside to z1 (off A's claim x2 b1 e1 b1);
//    A is then completable where it stands and waits for B to clear b1.
//  - off: A, assigned first, steps aside to y1 (w1 is on B's claim); B is then completable and
//    waits (x2 is on A's path this instance).
const char* const kTwoSidings = R"(
w1-----x2-----b1-----e1
       |      |
       y1     z1
)";

TEST(CorridorLowestYields, TheLowerPriorityRobotOfACycleStepsAside) {
  for (const bool on : {true, false}) {
    Scene s(kTwoSidings);
    const RobotId a = s.add({"A", "x2", "e1", "", 0.0});
    const RobotId b = s.add({"B", "b1", "w1", "", 1.0});
    CorridorPlanner p = planner(on);
    const Plan plan = p.plan(s.ctx(0.0));
    if (on) {
      EXPECT_TRUE(plan.paths[a].empty());
      EXPECT_EQ(s.names(plan.paths[b]), (Names{"b1", "z1"}));
    } else {
      EXPECT_EQ(s.names(plan.paths[a]), (Names{"x2", "y1"}));
      EXPECT_TRUE(plan.paths[b].empty());
    }
  }
}

// k1 k2 is a through corridor between the branching nodes x2 and b3. Instance 1: A stands
// parked on x2; B drives k2 -> k1 for a task there and so holds the corridor westwards. Instance 2:
// both have new tasks, B (in the corridor) west to w1, A east to e1 through the corridor. A cycle:
// A waits for B (standing on its way, and holding the corridor the other way), B for A (on x2).
// B, holding a grant, is assigned first, so it is the higher priority.
//  - lowest_yields on: A, the lower, steps aside to y1 (off B's claim k1 x2 w1 x2), and B is then
//    completable where it stands and waits for x2 to clear.
//  - off: B steps aside first. No node it can reach lets it finish (its own grant bars A's way
//    until it is out of the corridor), so it takes the nearest node on nobody else's claim, z1,
//    out of the far end, and A, still waiting for B's grant, steps aside to y1 as well: both
//    drive away from their goals.
const char* const kRow = R"(
w1-----x2-----k1-----k2-----b3-----e1
       |                    |
       y1                   z1
)";

TEST(CorridorLowestYields, InACycleOnlyTheLowerPriorityStepsAsideNotBoth) {
  for (const bool on : {true, false}) {
    Scene s(kRow);
    const RobotId a = s.add({"A", "x2", "", "", 0.0});
    const RobotId b = s.add({"B", "k2", "k1", "", 0.0});
    CorridorPlanner p = planner(on);
    const Plan first = p.plan(s.ctx(0.0));
    ASSERT_EQ(s.names(first.paths[b]), (Names{"k2", "k1"})) << on;
    const int row = p.table().corridor_of(s.id("k1"));
    ASSERT_TRUE(p.safety().holds(b, row)) << on;
    s.place(b, "k1");
    s.robot(b).goal = s.id("w1");
    s.robot(b).task_start_time = 5.0;
    s.robot(a).goal = s.id("e1");
    s.robot(a).task_start_time = 4.0;
    const Plan second = p.plan(s.ctx(5.0));
    EXPECT_EQ(s.names(second.paths[a]), (Names{"x2", "y1"})) << on;
    if (on) {
      EXPECT_TRUE(second.paths[b].empty());
    } else {
      EXPECT_EQ(s.names(second.paths[b]), (Names{"k1", "k2", "b3", "z1"}));
    }
  }
}

// kRow with a dead end y1 y2 off x2 in place of y1, and C parked on y1. Instance 1: A parked on
// x2, B drives k2 -> k1 (it holds the corridor westwards). Instance 2: new tasks as above, B west
// to w1, A east to e1: the cycle. A, the lower, finds no place to step aside to (w1 is on B's
// claim, y1 is C's), so B steps aside: out of the far end to z1 (k1 k2 b3 z1, as in the case
// above with the option off). Instance 3: B is on its way (between k1 and k2), C has moved on to
// y2. A still waits for B's grant, so it is not completable:
//  - B, still driving to its side place, is making way: A waits and does not step aside;
//  - were only the robots stepping aside at this instance counted, A would step aside to y1 now
//    as well, both driving away from their goals.
// Instance 4: B is at z1 and out of the corridor, its grant let go, and A drives through to e1.
const char* const kRowWithYard = R"(
w1-----x2-----k1-----k2-----b3-----e1
       |                    |
       y1-----y2            z1
)";

TEST(CorridorLowestYields, ARobotStillDrivingToItsSidePlaceIsLeftToMakeWay) {
  Scene s(kRowWithYard);
  const RobotId a = s.add({"A", "x2", "", "", 0.0});
  const RobotId b = s.add({"B", "k2", "k1", "", 0.0});
  const RobotId c = s.add({"C", "y1", "", "", 0.0});
  CorridorPlanner p = planner(true);
  ASSERT_EQ(s.names(p.plan(s.ctx(0.0)).paths[b]), (Names{"k2", "k1"}));
  s.place(b, "k1");
  s.robot(b).goal = s.id("w1");
  s.robot(b).task_start_time = 5.0;
  s.robot(a).goal = s.id("e1");
  s.robot(a).task_start_time = 4.0;
  const Plan second = p.plan(s.ctx(5.0));
  ASSERT_TRUE(second.paths[a].empty());
  ASSERT_EQ(s.names(second.paths[b]), (Names{"k1", "k2", "b3", "z1"}));
  s.place(b, "k2", "k1");
  s.place(c, "y2");
  const Plan third = p.plan(s.ctx(6.0));
  EXPECT_TRUE(third.paths[a].empty());
  EXPECT_EQ(s.names(third.paths[b]), (Names{"k2", "b3", "z1"}));
  s.place(b, "z1");
  const Plan fourth = p.plan(s.ctx(12.0));
  EXPECT_EQ(s.names(fourth.paths[a]), (Names{"x2", "k1", "k2", "b3", "e1"}));
}

}  // namespace
