// Held robots that step deeper into their dead-end row, ahead of an admitted robot going in,
// instead of being admitted to come out head on (mrpp/planners/corridor_step_deeper.hpp,
// CorridorAdmission::update with step_deeper): hand-worked cases.
//  1. A held robot on an admitted robot's way into its row stays held and is sent to the deepest
//     free node beyond the way's end; with the rule off it is admitted, over the cap.
//  2. No free node beyond the way's end (the row is full behind it): admitted as before.
//  3. A robot deeper in coming out: admitted as before (going deeper would meet it head on).
#include <gtest/gtest.h>

#include <vector>

#include "mrpp/planners/corridor_admission.hpp"
#include "mrpp/planners/corridor_step_deeper.hpp"
#include "support/admission_scene.hpp"

namespace {

using mrpp::kNoNode;
using mrpp::kNoRobot;
using mrpp::NodeId;
using mrpp::RobotId;
using mrpp::planners::CorridorAdmission;
using mrpp::planners::step_deeper_target;

// A single-track headland h1..h4; r1-r2-r3-r4 is a dead-end row off h2 (r4 its dead end), q1 a
// spur off h4.
constexpr const char* kFarm =
    "h1----h2----h3----h4\n"
    "      |           |\n"
    "      r1          q1\n"
    "      |\n"
    "      r2\n"
    "      |\n"
    "      r3\n"
    "      |\n"
    "      r4\n";

struct Row : mrpp::test::AdmissionScene {
  Row() : AdmissionScene(kFarm) {}
  // Cap 1, counting robots in the way, strict age order (robot 0, the oldest, goes first, not a
  // younger one that can go alone), hold_out on (there is no wide place).
  CorridorAdmission run(bool step_deeper) {
    CorridorAdmission a;
    a.update(ctx(200.0), 1, way(), 0.0, true, true, step_deeper);
    return a;
  }
};

TEST(CorridorStepDeeper, AHeldRobotOnAWayIntoItsRowStepsDeeperAndStaysHeld) {
  Row f;
  f.add("h3", "r2", 0.0);    // robot 0: the oldest, admitted; its way h3-h2-r1-r2
  f.add("r1", "q1", 100.0);  // robot 1: done in the row, its next task is held; on that way
  const CorridorAdmission on = f.run(true);
  EXPECT_TRUE(on.admitted(0));
  EXPECT_TRUE(on.held(1));
  EXPECT_EQ(on.admitted_count(), 1u);
  EXPECT_EQ(on.hold_at(1), f.id("r4"));  // ahead of robot 0, beyond the end of its way
  // Off: robot 1 is admitted for standing in the way and must come out past robot 0.
  const CorridorAdmission off = f.run(false);
  EXPECT_TRUE(off.admitted(1));
  EXPECT_EQ(off.admitted_count(), 2u);
}

TEST(CorridorStepDeeper, NoRoomBeyondTheWayMeansAdmitted) {
  Row f;
  f.add("h3", "r3", 0.0);    // robot 0: its way ends at r3
  f.add("r1", "q1", 100.0);  // robot 1: on that way
  f.add("r4", "q1", 150.0);  // robot 2: held at the dead end; nothing free beyond r3
  const CorridorAdmission on = f.run(true);
  EXPECT_TRUE(on.admitted(0));
  EXPECT_TRUE(on.admitted(1));
  EXPECT_TRUE(on.held(2));
}

TEST(CorridorStepDeeper, ARobotComingOutMeansAdmitted) {
  Row f;
  f.add("r3", "h3", 0.0);    // robot 0: coming out of the row
  f.add("r1", "q1", 100.0);  // robot 1: on its way out, with r2 free behind it
  const CorridorAdmission on = f.run(true);
  EXPECT_TRUE(on.admitted(0));
  EXPECT_TRUE(on.admitted(1));
}

TEST(CorridorStepDeeper, TheTargetIsTheDeepestFreeNodeOffTheWays) {
  Row f;
  const std::size_t n = f.map().node_count();
  std::vector<NodeId> deeper(n, kNoNode);
  const char* row[] = {"r1", "r2", "r3", "r4"};
  for (int i = 0; i < 3; ++i) deeper[f.id(row[i])] = f.id(row[i + 1]);
  std::vector<RobotId> at(n, kNoRobot);
  std::vector<char> way(n, 0);
  way[f.id("r1")] = way[f.id("r2")] = 1;
  at[f.id("r1")] = 0;
  EXPECT_EQ(step_deeper_target(f.id("r1"), deeper, at, way), f.id("r4"));
  at[f.id("r4")] = 1;  // the dead end taken: r3
  EXPECT_EQ(step_deeper_target(f.id("r1"), deeper, at, way), f.id("r3"));
  way[f.id("r3")] = 1;  // r3 on a way too: no room
  EXPECT_EQ(step_deeper_target(f.id("r1"), deeper, at, way), kNoNode);
  EXPECT_EQ(step_deeper_target(f.id("h2"), deeper, at, way), kNoNode);  // not in a row
}

}  // namespace
