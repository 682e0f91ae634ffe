// Short holds at side nodes on metered maps (mrpp/planners/corridor_metered_holds.hpp): on a
// hand-drawn farm of dead-end rows off a single-track headland (the admission meters it) the
// Corridor Planner sets deferral's hold_max_s to metered_hold_max_s; on a farm of open rows (not
// metered), or with the option off, deferral's own stays.
#include <gtest/gtest.h>

#include "mrpp/planners/corridor.hpp"
#include "mrpp/planners/corridor_admission.hpp"
#include "mrpp/planners/corridor_metered_holds.hpp"
#include "support/scene.hpp"

namespace {

using mrpp::planners::CorridorAdmission;
using mrpp::planners::CorridorOptions;
using mrpp::planners::CorridorPlanner;
using mrpp::planners::metered_hold_max_s;
using mrpp::test::Scene;

// Two dead-end rows, a1-a2-a3 off h1 and b1-b2-b3 off h3, on a single-track headland h1-h2-h3
// with a spur s1 off h2: the rows hold most of the nodes.
constexpr const char* kDeadEnds =
    "h1----h2----h3\n"
    "|     |     |\n"
    "a1    s1    b1\n"
    "|           |\n"
    "a2          b2\n"
    "|           |\n"
    "a3          b3\n";

// Three rows open at both ends, between two headlands: no dead end.
constexpr const char* kOpen =
    "h1----h2----h3\n"
    "|     |     |\n"
    "a1    c1    b1\n"
    "|     |     |\n"
    "g1----g2----g3\n";

double hold_after_one_instance(const char* farm, double metered_s) {
  Scene s(farm);
  s.add({.name = "robot0", .at = "h2", .goal = "h3"});
  mrpp::planning::DeferralParams d;
  d.hold_max_s = 60.0;
  CorridorOptions o;
  o.metered_hold_max_s = metered_s;
  CorridorPlanner p(o, d);
  p.plan(s.ctx());
  return p.deferral_hold_max();
}

TEST(CorridorMeteredHolds, MeteredMapsHoldShort) {
  ASSERT_GE(CorridorAdmission::derived_cap(Scene(kDeadEnds).map()), 0);  // metered
  EXPECT_DOUBLE_EQ(hold_after_one_instance(kDeadEnds, 20.0), 20.0);
  EXPECT_DOUBLE_EQ(hold_after_one_instance(kDeadEnds, 0.0), 60.0);  // off: deferral's
}

TEST(CorridorMeteredHolds, UnmeteredMapsKeepDeferralsHold) {
  ASSERT_LT(CorridorAdmission::derived_cap(Scene(kOpen).map()), 0);  // not metered
  EXPECT_DOUBLE_EQ(hold_after_one_instance(kOpen, 20.0), 60.0);
}

TEST(CorridorMeteredHolds, TheRule) {
  EXPECT_DOUBLE_EQ(metered_hold_max_s(true, 60.0, 20.0), 20.0);
  EXPECT_DOUBLE_EQ(metered_hold_max_s(false, 60.0, 20.0), 60.0);
  EXPECT_DOUBLE_EQ(metered_hold_max_s(true, 60.0, 0.0), 60.0);
}

}  // namespace
