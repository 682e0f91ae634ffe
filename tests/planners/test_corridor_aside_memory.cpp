// The Corridor Planner's step-aside memory (CorridorOptions::aside_memory,
// src/planners/corridor/aside_memory.cpp): a robot that stepped aside from a node stops again
// only beyond it. Hand-worked cases.

#include <gtest/gtest.h>

#include "mrpp/planners/corridor.hpp"
#include "support/scene.hpp"

namespace {

using namespace mrpp::test::scene_names;  // NOLINT(google-build-using-namespace)
using mrpp::planners::CorridorOptions;
using mrpp::planners::CorridorPlanner;
using mrpp::test::Scene;

// x2 is a branching node (a wide place); w1, y1 and the chain b1 e1 are dead ends off it.
const char* const kSiding = R"(
w1-----x2-----b1-----e1
       |
       y1
)";

// A (older task) at x2 goes east to e1; B at b1 goes west to w1. Each stands on the other's
// claim: a cycle. A, planned first, cannot move and is not completable where it stands, so it
// steps aside: w1 is on B's claim, y1 is not, so it drives x2 -> y1 (B then waits for nobody).
struct Siding : Scene {
  Siding() : Scene(kSiding) {
    a = add({"A", "x2", "e1", "", 0.0});
    b = add({"B", "b1", "w1", "", 1.0});
  }
  RobotId a, b;
};

CorridorPlanner planner(bool memory) {
  DeferralParams d;
  d.enabled = false;
  CorridorOptions o;
  o.horizon_s = 0.0;
  o.aside_memory = memory;
  return CorridorPlanner(o, d);
}

// Instance 2: A has reached y1; B has broken down at b1 (no goal), so it waits for nobody and A
// could stop at x2 again (completable there), though it cannot get past B.
//  - memory on: x2 is where A stepped aside from; it may stop only beyond it, and b1 is B's, so
//    it stays at y1 instead of driving back to stand where the cycle was;
//  - off: it drives straight back to x2.
// Instance 3: B has been towed to w1; A's way is free and it drives past x2 to e1 either way.
TEST(CorridorAsideMemory, ARobotThatSteppedAsideGoesBackOnlyWhenItCanGoOnPastThatNode) {
  for (const bool memory : {true, false}) {
    Siding s;
    CorridorPlanner p = planner(memory);
    const Plan first = p.plan(s.ctx(0.0));
    ASSERT_EQ(s.names(first.paths[s.a]), (Names{"x2", "y1"})) << memory;
    ASSERT_TRUE(first.paths[s.b].empty()) << memory;
    s.place(s.a, "y1");
    s.robot(s.b).goal = kNoNode;
    const Plan second = p.plan(s.ctx(5.0));
    if (memory) {
      EXPECT_TRUE(second.paths[s.a].empty());
    } else {
      EXPECT_EQ(s.names(second.paths[s.a]), (Names{"y1", "x2"}));
    }
    s.place(s.b, "w1");
    const Plan third = p.plan(s.ctx(10.0));
    EXPECT_EQ(s.names(third.paths[s.a]), (Names{"y1", "x2", "b1", "e1"})) << memory;
  }
}

// The memory is forgotten after deferral's stall timeout (60 s here: the map has no through
// corridor to raise it), and with a new task: then A drives back to x2 as without it.
TEST(CorridorAsideMemory, TheMemoryEndsWithTheStallTimeoutOrANewTask) {
  struct Case {
    double now, task_start;
    Names a_path;
  };
  for (const Case& c :
       {Case{59.0, 0.0, {}}, Case{60.0, 0.0, {"y1", "x2"}}, Case{5.0, 4.0, {"y1", "x2"}}}) {
    Siding s;
    CorridorPlanner p = planner(true);
    ASSERT_EQ(s.names(p.plan(s.ctx(0.0)).paths[s.a]), (Names{"x2", "y1"}));
    s.place(s.a, "y1");
    s.robot(s.a).task_start_time = c.task_start;
    s.robot(s.b).goal = kNoNode;
    EXPECT_EQ(s.names(p.plan(s.ctx(c.now)).paths[s.a]), c.a_path) << c.now << " " << c.task_start;
  }
}

}  // namespace
