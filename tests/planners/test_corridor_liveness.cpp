// Liveness and metering of the Corridor Planner's admission control on dead-end rows
// (mrpp/planners/corridor_admission_order.hpp, corridor_admission.hpp): hand-worked cases.
//  1. A held robot that can go alone (no held robot on its way) is admitted before an older one
//     packed behind it in a dead-end row, while the older task is younger than the age limit.
//  2. Aging: from the age limit on, the oldest goes first, and the robot in front of it with it.
//  3. With count_in_way the cap bounds every robot pursuing a task, those in the way included;
//     at least two are admitted by the order all the same.
//  4. The derived cap: one robot per dead-end row.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "mrpp/map/map.hpp"
#include "mrpp/planners/corridor_admission.hpp"
#include "mrpp/planners/corridor_admission_order.hpp"
#include "mrpp/planning/planner.hpp"
#include "support/admission_scene.hpp"
#include "support/ascii_map.hpp"

namespace {

using mrpp::RobotId;
using mrpp::map::Map;
using mrpp::planners::CorridorAdmission;

// A single-track headland h1..h4; r1-r2-r3 is a dead-end row off h1, s1 a spur off h2, q1 one
// off h4.
constexpr const char* kFarm =
    "h1----h2----h3----h4\n"
    "|     |           |\n"
    "r1    s1          q1\n"
    "|\n"
    "r2\n"
    "|\n"
    "r3\n";

// Deep in the row r stands the oldest task (robot 0 at r3); in front of it a younger one
// (robot 1 at r2), on robot 0's way out.
struct PackedRow : mrpp::test::AdmissionScene {
  PackedRow() : AdmissionScene(kFarm) {
    add("r3", "h3", 0.0);
    add("r2", "h3", 100.0);
  }
};

TEST(CorridorLiveness, TheRobotThatCanGoAloneGoesFirst) {
  PackedRow f;
  CorridorAdmission a;
  a.update(f.ctx(200.0), 1, f.way(), 600.0);
  EXPECT_TRUE(a.admitted(1));  // nothing on its way
  EXPECT_TRUE(a.held(0));      // would have brought robot 1 along, over the cap
  EXPECT_EQ(a.admitted_count(), 1u);
  // Strict age order (limit 0) lets the oldest go and robot 1 with it, in its way.
  CorridorAdmission strict;
  strict.update(f.ctx(200.0), 1, f.way(), 0.0);
  EXPECT_TRUE(strict.admitted(0));
  EXPECT_TRUE(strict.admitted(1));
  EXPECT_EQ(strict.admitted_count(), 2u);
}

TEST(CorridorLiveness, ATaskHeldPastTheAgeLimitGoesFirst) {
  PackedRow f;
  CorridorAdmission a;
  a.update(f.ctx(599.0), 1, f.way(), 600.0);
  EXPECT_TRUE(a.held(0));
  CorridorAdmission aged;
  aged.update(f.ctx(600.0), 1, f.way(), 600.0);
  EXPECT_TRUE(aged.admitted(0));
  EXPECT_TRUE(aged.admitted(1));  // in its way
}

TEST(CorridorLiveness, TheCapCountsRobotsInTheWay) {
  PackedRow f;
  f.add("s1", "h1", 150.0);  // robot 2: free to go
  f.add("q1", "h3", 160.0);  // robot 3: free to go
  CorridorAdmission counted;
  counted.update(f.ctx(700.0), 3, f.way(), 600.0, true);
  // Robot 0 (aged) and robot 1 in its way, then robot 2: three pursue tasks.
  EXPECT_TRUE(counted.admitted(0));
  EXPECT_TRUE(counted.admitted(1));
  EXPECT_TRUE(counted.admitted(2));
  EXPECT_TRUE(counted.held(3));
  EXPECT_EQ(counted.admitted_count(), 3u);
  // Counting only those admitted by the order, robot 3 comes in too.
  CorridorAdmission by_order;
  by_order.update(f.ctx(700.0), 3, f.way(), 600.0, false);
  EXPECT_TRUE(by_order.admitted(3));
  EXPECT_EQ(by_order.admitted_count(), 4u);
}

TEST(CorridorLiveness, TwoAreAdmittedByTheOrderWhateverStandsInTheWay) {
  PackedRow f;
  f.add("s1", "h1", 150.0);
  f.add("q1", "h3", 160.0);
  CorridorAdmission a;
  // Cap 2 is full with robot 0 and robot 1 in its way; robot 2 is let go all the same, so that
  // robots in the way can never keep every task behind them waiting.
  a.update(f.ctx(700.0), 2, f.way(), 600.0, true);
  EXPECT_TRUE(a.admitted(0));
  EXPECT_TRUE(a.admitted(1));
  EXPECT_TRUE(a.admitted(2));
  EXPECT_TRUE(a.held(3));
}

TEST(CorridorLiveness, NextToAdmitSkipsAdmittedRobots) {
  PackedRow f;
  f.add("s1", "h1", 150.0);
  std::vector<RobotId> waiting{0, 1, 2};
  std::vector<char> admitted{0, 1, 0};  // robot 1 already admitted: no longer a blocker
  std::vector<RobotId> blocker(f.map().node_count(), mrpp::kNoRobot);
  blocker[f.id("r3")] = 0;
  blocker[f.id("r2")] = 1;
  blocker[f.id("s1")] = 2;
  EXPECT_EQ(mrpp::planners::next_to_admit(f.ctx(0.0), waiting, admitted, blocker, f.way(), 600.0),
            0u);
  admitted[1] = 0;  // robot 1 held in front of robot 0: robot 1 itself goes alone
  EXPECT_EQ(mrpp::planners::next_to_admit(f.ctx(0.0), waiting, admitted, blocker, f.way(), 600.0),
            1u);
  // Nobody waiting who is not admitted: none.
  EXPECT_EQ(mrpp::planners::next_to_admit(f.ctx(0.0), waiting, {1, 1, 1}, blocker, f.way(), 600.0),
            waiting.size());
}

TEST(CorridorLiveness, TheDerivedCapIsOneRobotPerDeadEndRow) {
  // Four dead-end rows of three nodes off a headland: 12 of 16 nodes in dead ends.
  const Map m = mrpp::test::ascii_map("rows",
                                      "h1----h2----h3----h4\n"
                                      "|     |     |     |\n"
                                      "a1    b1    c1    d1\n"
                                      "|     |     |     |\n"
                                      "a2    b2    c2    d2\n"
                                      "|     |     |     |\n"
                                      "a3    b3    c3    d3\n");
  EXPECT_EQ(CorridorAdmission::derived_cap(m), 4);
}

}  // namespace
