// Where the Corridor Planner's held robots wait (mrpp/planners/corridor_hold_place.hpp,
// CorridorAdmission::hold_at): hand-worked cases on a two-lane headland with one dead-end row.
//  1. The wide places are the branching nodes that are no dead-end row's mouth.
//  2. A held robot in the row is sent out to the nearest free wide place (hold_out), and stays
//     in the row without it.
//  3. A wide place on an admitted robot's way is not used: the robot packs deeper in its row.
#include <gtest/gtest.h>

#include "mrpp/planners/corridor_admission.hpp"
#include "mrpp/planners/corridor_hold_place.hpp"
#include "support/admission_scene.hpp"

namespace {

using mrpp::kNoNode;
using mrpp::planners::CorridorAdmission;
using mrpp::planners::HoldPlaces;

// Two headland lanes a and b joined at both ends and at a2-b2 (a ladder); r1-r2 is a dead-end
// row off b2. Branching nodes: a2 (degree 3) and b2 (degree 4, the row's mouth).
constexpr const char* kFarm =
    "a1----a2----a3\n"
    "|     |     |\n"
    "b1----b2----b3\n"
    "      |\n"
    "      r1\n"
    "      |\n"
    "      r2\n";

struct Farm : mrpp::test::AdmissionScene {
  Farm() : AdmissionScene(kFarm) {}
};

TEST(CorridorHoldPlace, WidePlacesAreBranchingNodesOffTheRowMouths) {
  Farm f;
  HoldPlaces p(f.map());
  EXPECT_TRUE(p.wide(f.id("a2")));
  EXPECT_FALSE(p.wide(f.id("b2")));  // the row's mouth
  for (const char* v : {"a1", "a3", "b1", "b3", "r1", "r2"}) EXPECT_FALSE(p.wide(f.id(v))) << v;
  EXPECT_TRUE(p.in_dead_end(f.id("r1")));
  EXPECT_TRUE(p.in_dead_end(f.id("r2")));
  EXPECT_FALSE(p.in_dead_end(f.id("b1")));  // a through stretch of headland
}

TEST(CorridorHoldPlace, AHeldRobotInARowWaitsAtAFreeWidePlace) {
  Farm f;
  f.add("a3", "b3", 0.0);    // robot 0: the oldest, free to go, its way a3-b3
  f.add("r2", "a1", 100.0);  // robot 1: held (cap 1) deep in the row
  CorridorAdmission out;
  out.update(f.ctx(200.0), 1, f.way(), 600.0, true, true);
  ASSERT_TRUE(out.admitted(0));
  ASSERT_TRUE(out.held(1));
  EXPECT_EQ(out.hold_at(1), f.id("a2"));  // past the mouth b2, which it must not block
  // Without hold_out it stays where it is, already the deepest in its row.
  CorridorAdmission in_row;
  in_row.update(f.ctx(200.0), 1, f.way(), 600.0, true, false);
  ASSERT_TRUE(in_row.held(1));
  EXPECT_EQ(in_row.hold_at(1), kNoNode);
}

TEST(CorridorHoldPlace, AWidePlaceOnAnAdmittedWayIsNotUsed) {
  Farm f;
  f.add("a1", "a3", 0.0);    // robot 0: admitted, its way passes a2, the only wide place
  f.add("r1", "b1", 100.0);  // robot 1: held at the row's front, r2 free behind it
  CorridorAdmission a;
  a.update(f.ctx(200.0), 1, f.way(), 600.0, true, true);
  ASSERT_TRUE(a.admitted(0));
  ASSERT_TRUE(a.held(1));
  EXPECT_EQ(a.hold_at(1), f.id("r2"));  // no wide place free: packs deeper, as before
}

}  // namespace
