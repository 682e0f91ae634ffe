// The Fragment Planner (mrpp/planners/fragment.hpp; paper Section III-E, Algorithms FindRoutes,
// GetCriticalPoints, AssignFragments, with GetPriorities' distance_to_node / time_to_node):
// corridor cases drawn below, worked out by hand for every parameter setting (metric
// space-only | space-time, own_goal critical | owned, pass none | corridor | route), a random
// property test of the safety invariant, and spatial deferral of a head-on deadlock.
//
// How the planner decides (the rules the hand working below applies):
//  1. Every new or active robot routes (shortest by distance) on the map minus the nodes other
//     robots hold (at rest: its node; on an edge: both ends). No route: passive, empty path.
//  2. Critical points: nodes on the routes of two or more routed robots. Owner: the smallest
//     metric from the robot to the node along its route (metres, or seconds using
//     min(robot speed, edge limit) per edge), ties by name; with own_goal=owned the robot whose
//     goal the node is owns it.
//  3. Robots are walked in order of their metric at their own first critical point (ties by
//     name). A robot keeps non-critical nodes and the unclaimed critical points it owns; with
//     pass=route also any unclaimed critical point after its first win; with pass=corridor only
//     those in the corridor (degree <= 2 chain) of the point it last won. Its first fragment ends
//     before the first node it may not take; it drives only that fragment.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <deque>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "mrpp/map/map.hpp"
#include "mrpp/planners/fragment.hpp"
#include "mrpp/planners/registry.hpp"
#include "mrpp/planning/plan_check.hpp"
#include "mrpp/planning/planner.hpp"
#include "mrpp/routing/permissions.hpp"
#include "support/ascii_map.hpp"
#include "support/scene.hpp"

namespace {

using namespace mrpp::test::scene_names;  // NOLINT(google-build-using-namespace)
using mrpp::planners::FragmentMetric;
using mrpp::planners::FragmentOptions;
using mrpp::planners::FragmentPlanner;
using mrpp::planners::PassRule;
using mrpp::test::AsciiMapOptions;
using mrpp::test::pair_key;

// ---- scaffolding ------------------------------------------------------------------------------

using mrpp::test::RobotSetup;

/// A planning instance drawn by hand (tests/support/scene.hpp); robots run at 1 m/s unless set.
class Scene : public mrpp::test::Scene {
 public:
  explicit Scene(const std::string& picture, const AsciiMapOptions& o = {})
      : mrpp::test::Scene(picture, o) {}

  RobotId add(RobotSetup s) {
    if (!s.speed) s.speed = 1.0;
    return mrpp::test::Scene::add(s);
  }
  std::string owner(const FragmentPlanner& fp, const std::string& node) const {
    const RobotId r = fp.last_owner(id(node));
    return r == kNoRobot ? "-" : robot_name(r);
  }
};

// The safety invariant: the shared plan checker (mrpp/planning/plan_check.hpp).
using mrpp::planning::plan_violations;

void expect_safe(const PlanningContext& ctx, const Plan& plan) {
  const auto bad = plan_violations(ctx, plan);
  EXPECT_TRUE(bad.empty()) << bad.front();
}

std::string label(const FragmentOptions& o) {
  return fmt::format("metric={} own_goal={} pass={}",
                     o.metric == FragmentMetric::kTime ? "space-time" : "space-only",
                     o.own_goal_owned ? "owned" : "critical",
                     o.pass == PassRule::kNone       ? "none"
                     : o.pass == PassRule::kCorridor ? "corridor"
                                                     : "route");
}

/// All 12 settings: both metrics x own_goal x pass.
std::vector<FragmentOptions> all_options() {
  std::vector<FragmentOptions> out;
  for (FragmentMetric m : {FragmentMetric::kDistance, FragmentMetric::kTime})
    for (bool owned : {false, true})
      for (PassRule p : {PassRule::kNone, PassRule::kCorridor, PassRule::kRoute})
        out.push_back({m, owned, p});
  return out;
}

FragmentPlanner make_fp(const FragmentOptions& o, bool deferral = false) {
  DeferralParams d;
  d.enabled = deferral;
  return FragmentPlanner(
      o.metric == FragmentMetric::kTime ? "fragment-space-time" : "fragment-space-only", o, d);
}

/// One instance: plan, check the invariant, and check that the path is the first fragment (with
/// deferral on, robots sent aside or given priority drive paths that are no fragments).
Plan plan_checked(FragmentPlanner& fp, const Scene& s, double t = 0.0, bool deferral = false) {
  const Plan plan = fp.plan(s.ctx(t));
  expect_safe(s.ctx(t), plan);
  for (std::size_t r = 0; r < plan.paths.size(); ++r) {
    const auto& frags = fp.last_fragments()[r];
    if (plan.paths[r].empty()) {
      EXPECT_TRUE(frags.empty() || frags.front().size() < 2) << "robot " << r;
    } else if (frags.empty()) {
      EXPECT_TRUE(deferral) << "robot " << r << " drives a path that is no fragment";
    } else {
      EXPECT_EQ(plan.paths[r], frags.front()) << "robot " << r;
    }
  }
  return plan;
}

// ---- 1. head-on in a row ----------------------------------------------------------------------

// A row r1..r6 (5 m apart, row edges HA..HB limited to 0.5 m/s) between headland nodes HA and HB,
// which a loop HA-LA-LB-HB (4 + 35 + 4 m, 1 m/s) joins round the back; stubs a1 (5 m) and b1 (7 m).
// HA and HB have three neighbours, so r1..r6 is one corridor.
const char* const kRowWithLoop = R"(
a1---HA---r1---r2---r3---r4---r5---r6---HB-----b1
     |                                  |
     LA---------------------------------LB
)";

AsciiMapOptions row_options() {
  AsciiMapOptions o;
  const char* row[] = {"HA", "r1", "r2", "r3", "r4", "r5", "r6", "HB"};
  for (int i = 0; i + 1 < 8; ++i) o.specs[pair_key(row[i], row[i + 1])].max_speed = 0.5;
  return o;
}

// A at a1 -> r6, B at b1 -> r1, both at rest, 1 m/s.
//   A's route a1 HA r1 r2 r3 r4 r5 r6 (35 m; round the loop would be 53 m)
//   B's route b1 HB r6 r5 r4 r3 r2 r1 (42 m; round the loop 55 m)
//   critical points: r1..r6 (on both routes; HA and HB are on one route each)
//              r1   r2   r3   r4   r5   r6
//   A  metres  10   15   20   25   30   35     seconds  15  25  35  45  55  65
//   B  metres  37   32   27   22   17   12     seconds  67  57  47  37  27  17
//   owner      A    A    A    B    B    B      (the same in both metrics)
//   own_goal=owned: r1 is B's goal -> B, r6 is A's goal -> A; r2..r5 as above.
//   Order: A (first critical point r1 at 10 m / 15 s) before B (r6 at 12 m / 17 s).
//   critical, none:     A a1 HA r1 r2 r3 | r4 owned by B. B b1 HB r6 r5 r4 | r3 owned by A.
//                       Both end in the middle, facing each other (r3, r4).
//   critical, corridor: A wins r1 (in the row corridor), so takes r2..r6 too (r4..r6 unclaimed,
//                       same corridor): a1 HA r1 .. r6. B: b1 HB | r6 claimed. B waits at HB.
//   critical, route:    the same.
//   owned, any pass:    A a1 HA | r1 owned by B; B b1 HB | r6 owned by A. A has won nothing, so
//                       there is nothing to pass on: both stop at the row ends (see the standoff
//                       test below).
TEST(FragmentHandWorked, HeadOnInARow) {
  for (const FragmentOptions& o : all_options()) {
    SCOPED_TRACE(label(o));
    Scene s(kRowWithLoop, row_options());
    const RobotId a = s.add({.name = "A", .at = "a1", .goal = "r6"});
    const RobotId b = s.add({.name = "B", .at = "b1", .goal = "r1"});
    FragmentPlanner fp = make_fp(o);
    const Plan plan = plan_checked(fp, s);
    EXPECT_EQ(s.sorted(plan.critical), (Names{"r1", "r2", "r3", "r4", "r5", "r6"}));
    EXPECT_EQ(s.owner(fp, "r1"), o.own_goal_owned ? "B" : "A");
    EXPECT_EQ(s.owner(fp, "r2"), "A");
    EXPECT_EQ(s.owner(fp, "r3"), "A");
    EXPECT_EQ(s.owner(fp, "r4"), "B");
    EXPECT_EQ(s.owner(fp, "r5"), "B");
    EXPECT_EQ(s.owner(fp, "r6"), o.own_goal_owned ? "A" : "B");
    EXPECT_EQ(s.owner(fp, "HA"), "-");
    if (o.own_goal_owned) {
      EXPECT_EQ(s.names(plan.paths[a]), (Names{"a1", "HA"}));
      EXPECT_EQ(s.names(plan.paths[b]), (Names{"b1", "HB"}));
    } else if (o.pass == PassRule::kNone) {
      EXPECT_EQ(s.names(plan.paths[a]), (Names{"a1", "HA", "r1", "r2", "r3"}));
      EXPECT_EQ(s.names(plan.paths[b]), (Names{"b1", "HB", "r6", "r5", "r4"}));
      // The rest of each route, split where ownership breaks.
      ASSERT_EQ(fp.last_fragments()[a].size(), 4u);
      EXPECT_EQ(s.names(fp.last_fragments()[a][1]), (Names{"r4"}));
      EXPECT_EQ(s.names(fp.last_fragments()[a][3]), (Names{"r6"}));
      ASSERT_EQ(fp.last_fragments()[b].size(), 4u);
      EXPECT_EQ(s.names(fp.last_fragments()[b][3]), (Names{"r1"}));
    } else {
      EXPECT_EQ(s.names(plan.paths[a]), (Names{"a1", "HA", "r1", "r2", "r3", "r4", "r5", "r6"}));
      EXPECT_EQ(s.names(plan.paths[b]), (Names{"b1", "HB"}));
      // B's rest: r6 r5 r4 are B's (claimed by A, still B's by ownership), then A's r3, r2, r1.
      ASSERT_EQ(fp.last_fragments()[b].size(), 5u);
      EXPECT_EQ(s.names(fp.last_fragments()[b][1]), (Names{"r6", "r5", "r4"}));
    }
  }
}

// The same instance through the registry (parameters by name), read back by dynamic_cast.
TEST(FragmentHandWorked, HeadOnInARowThroughTheRegistry) {
  Scene s(kRowWithLoop, row_options());
  s.add({.name = "A", .at = "a1", .goal = "r6"});
  s.add({.name = "B", .at = "b1", .goal = "r1"});
  for (const char* name : {"fragment-space-only", "fragment-space-time"}) {
    SCOPED_TRACE(name);
    auto p = mrpp::planners::make_planner(name, {{"pass", "none"}, {"deferral", "false"}});
    auto* fp = dynamic_cast<FragmentPlanner*>(p.get());
    ASSERT_NE(fp, nullptr);
    const Plan plan = p->plan(s.ctx());
    expect_safe(s.ctx(), plan);
    EXPECT_EQ(s.names(plan.paths[0]), (Names{"a1", "HA", "r1", "r2", "r3"}));
    EXPECT_EQ(s.names(plan.paths[1]), (Names{"b1", "HB", "r6", "r5", "r4"}));
    EXPECT_EQ(s.owner(*fp, "r3"), "A");
    EXPECT_EQ(s.owner(*fp, "r4"), "B");
    // pass=corridor: A, first in order, takes the whole row.
    auto q = mrpp::planners::make_planner(name, {{"pass", "corridor"}, {"deferral", "false"}});
    const Plan plan2 = q->plan(s.ctx());
    EXPECT_EQ(plan2.paths[0].size(), 8u);
    EXPECT_EQ(s.names(plan2.paths[1]), (Names{"b1", "HB"}));
  }
}

// pass=none, one instance later: A stands at r3, B at r4 (both planned). Each one's way on is
// held by the other, so each routes back round the loop:
//   A r3 r2 r1 HA LA LB HB r6 (15+5+4+35+4+5 = 68 m), B r4 r5 r6 HB LB LA HA r1 (68 m).
//   critical points r1 HA LA LB HB r6;  A metres r1 10 HA 15 LA 19 LB 54 HB 58 r6 63,
//                                        B metres r6 10 HB 15 LB 19 LA 54 HA 58 r1 63.
//   owners (space-only): r1 HA LA -> A, LB HB r6 -> B. Order: tie at 10 m -> A first.
//   A r3 r2 r1 HA LA | LB;  B r4 r5 r6 HB LB | LA.  Both turn round and race into the loop,
//   where they meet head-on again (LA, LB): the row's meeting point has only moved.
TEST(FragmentHandWorked, HeadOnInARowNextInstanceBothTurnBack) {
  Scene s(kRowWithLoop, row_options());
  const RobotId a = s.add({.name = "A", .at = "r3", .goal = "r6", .planned = true});
  const RobotId b = s.add({.name = "B", .at = "r4", .goal = "r1", .planned = true});
  FragmentPlanner fp = make_fp({FragmentMetric::kDistance, false, PassRule::kNone});
  const Plan plan = plan_checked(fp, s, 1.0);
  EXPECT_EQ(s.sorted(plan.critical), (Names{"HA", "HB", "LA", "LB", "r1", "r6"}));
  EXPECT_EQ(s.names(plan.paths[a]), (Names{"r3", "r2", "r1", "HA", "LA"}));
  EXPECT_EQ(s.names(plan.paths[b]), (Names{"r4", "r5", "r6", "HB", "LB"}));
}

/// An own_goal=owned standoff (the scene's robots all idle since t = 0): nobody moves, yet nobody
/// holds a node on anybody else's way, so spatial deferral's wait-for graph is empty: no cycle,
/// no stall. Until stall_timeout_s (60 s) nothing is reported and nobody moves. After it, the
/// standoff must be broken somehow (a lifelong planner may leave no robot stuck for good).
void expect_standoff_until_stall_timeout(const Scene& s, const FragmentOptions& o) {
  FragmentPlanner fp = make_fp(o, /*deferral=*/true);
  for (double t : {0.0, 10.0, 59.0}) {
    SCOPED_TRACE(t);
    const Plan plan = plan_checked(fp, s, t, true);
    for (const auto& p : plan.paths) EXPECT_TRUE(p.empty());
    EXPECT_TRUE(plan.deadlocks.empty());
    EXPECT_TRUE(plan.deferrals.empty());
  }
  const Plan plan = plan_checked(fp, s, 61.0, true);
  const bool moved = std::any_of(plan.paths.begin(), plan.paths.end(),
                                 [](const auto& p) { return p.size() >= 2; });
  EXPECT_TRUE(moved) << "the standoff outlasts the stall timeout: nobody will ever move";
}

// own_goal=owned, lifelong: both robots at the row ends, planned, idle since t = 0. Each one's
// goal is the other's next node (r1 for B, r6 for A): every instance repeats the one above.
TEST(FragmentHandWorked, HeadOnInARowOwnedGoalsStandoff) {
  Scene s(kRowWithLoop, row_options());
  s.add({.name = "A", .at = "HA", .goal = "r6", .planned = true});
  s.add({.name = "B", .at = "HB", .goal = "r1", .planned = true});
  for (FragmentMetric m : {FragmentMetric::kDistance, FragmentMetric::kTime}) {
    SCOPED_TRACE(m == FragmentMetric::kTime ? "space-time" : "space-only");
    expect_standoff_until_stall_timeout(s, {m, true, PassRule::kCorridor});
  }
}

// ---- 2. following in a row --------------------------------------------------------------------

// Same map. Leader L is on the edge r3 -> r4 (holds r3 and r4; 2.5 m, 5 s left at 0.5 m/s),
// going to b1. Follower F at r1 goes to HB, the same way. F's direct way r1 r2 r3 r4 r5 r6 HB
// (30 m) enters r3: blocked. F's route turns back round the loop: r1 HA LA LB HB (48 m).
//   L's route r4 r5 r6 HB b1: HB at 2.5+15 = 17.5 m, 5+30 = 35 s.
//   F's route r1 HA LA LB HB: HB at 48 m, 10+4+35+4 = 53 s.
//   critical points: HB only. Owner: L (critical rule); F (owned: it is F's goal).
//   Order: L (17.5 m / 35 s) before F (48 m / 53 s).
//   critical: L r4 r5 r6 HB b1 (all); F r1 HA LA LB | HB owned by L.
//   owned:    L r4 r5 r6 | HB owned by F (L has won nothing, so pass does not matter);
//             F r1 HA LA LB HB.
// So the follower never follows: a held node is a wall, and F drives a 48 m detour instead.
TEST(FragmentHandWorked, FollowerCannotPassTheLeadersNodeAndGoesRound) {
  for (const FragmentOptions& o : all_options()) {
    SCOPED_TRACE(label(o));
    Scene s(kRowWithLoop, row_options());
    const RobotId l = s.add({.name = "L",
                             .at = "r4",
                             .goal = "b1",
                             .leaving = "r3",
                             .remaining_length = 2.5,
                             .remaining_time = 5.0,
                             .planned = true});
    const RobotId f = s.add({.name = "F", .at = "r1", .goal = "HB"});
    FragmentPlanner fp = make_fp(o);
    const Plan plan = plan_checked(fp, s);
    EXPECT_EQ(s.sorted(plan.critical), (Names{"HB"}));
    EXPECT_EQ(s.owner(fp, "HB"), o.own_goal_owned ? "F" : "L");
    // F's whole route is the detour.
    std::vector<NodeId> f_route;
    for (const auto& frag : fp.last_fragments()[f])
      f_route.insert(f_route.end(), frag.begin(), frag.end());
    EXPECT_EQ(s.names(f_route), (Names{"r1", "HA", "LA", "LB", "HB"}));
    if (o.own_goal_owned) {
      EXPECT_EQ(s.names(plan.paths[l]), (Names{"r4", "r5", "r6"}));
      EXPECT_EQ(s.names(plan.paths[f]), (Names{"r1", "HA", "LA", "LB", "HB"}));
    } else {
      EXPECT_EQ(s.names(plan.paths[l]), (Names{"r4", "r5", "r6", "HB", "b1"}));
      EXPECT_EQ(s.names(plan.paths[f]), (Names{"r1", "HA", "LA", "LB"}));
    }
  }
}

// ---- 3. a dead-end row with a parked robot ----------------------------------------------------

// A headland ladder h1..h6 (5 m across, 4 m down) and a dead-end row d1..d4 (4 m apart) off h5.
const char* const kDeadEndRow = R"(
h1---h2---h3
|    |    |
h4---h5---h6
     |
     d1
     |
     d2
     |
     d3
     |
     d4
)";

// P is parked at d2 (goal == at: inactive). M at h2 must pass it to reach d4: its only way
// enters d2, which P holds -> no route -> passive, empty path, no fragments. Q at h1 -> h3: the
// short way h1 h2 h3 enters h2 (M holds it), so Q goes round: h1 h4 h5 h6 h3 (18 m). M has no
// route and P is inactive, so no node is on two routes: no critical points, Q drives its route.
TEST(FragmentHandWorked, DeadEndRowWithParkedRobotLeavesTheOtherPassive) {
  for (const FragmentOptions& o : all_options()) {
    SCOPED_TRACE(label(o));
    Scene s(kDeadEndRow);
    const RobotId p = s.add({.name = "P", .at = "d2", .goal = "d2", .planned = true});
    const RobotId m = s.add({.name = "M", .at = "h2", .goal = "d4"});
    const RobotId q = s.add({.name = "Q", .at = "h1", .goal = "h3"});
    FragmentPlanner fp = make_fp(o);
    const Plan plan = plan_checked(fp, s);
    EXPECT_TRUE(plan.paths[p].empty());
    EXPECT_TRUE(plan.paths[m].empty());
    EXPECT_TRUE(fp.last_fragments()[m].empty());
    EXPECT_TRUE(plan.critical.empty());
    EXPECT_EQ(s.names(plan.paths[q]), (Names{"h1", "h4", "h5", "h6", "h3"}));
  }
}

// ---- 4. a T-junction ---------------------------------------------------------------------------

// W1 W2 J E1 E2 5 m apart; the stem J S1 S2 4 m apart; all 1 m/s.
const char* const kTJunction = R"(
W1---W2---J----E1---E2
          |
          S1
          |
          S2
)";

// A at W1 -> E1 (W1 W2 J E1), B at S2 -> E2 (S2 S1 J E1 E2), 1 m/s: metres = seconds.
//   critical points J, E1.   A: J 10, E1 15.   B: J 8, E1 13.
//   critical rule: J -> B, E1 -> B.  owned: J -> B, E1 -> A (A's goal).
//   Order: B (J at 8) before A (J at 10).
//   critical, any pass: B S2 S1 J E1 E2; A W1 W2 | J claimed.
//   owned, none:        B S2 S1 J | E1 owned by A: B stops on the junction. A W1 W2 | J.
//   owned, corridor:    J is a branching node (no corridor), so winning it lets B pass nothing:
//                       as none.
//   owned, route:       B won J, so may take the unclaimed E1: S2 S1 J E1 E2. A W1 W2.
TEST(FragmentHandWorked, TJunctionNearerRobotOwnsTheJunction) {
  for (const FragmentOptions& o : all_options()) {
    SCOPED_TRACE(label(o));
    Scene s(kTJunction);
    const RobotId a = s.add({.name = "A", .at = "W1", .goal = "E1"});
    const RobotId b = s.add({.name = "B", .at = "S2", .goal = "E2"});
    FragmentPlanner fp = make_fp(o);
    const Plan plan = plan_checked(fp, s);
    EXPECT_EQ(s.sorted(plan.critical), (Names{"E1", "J"}));
    EXPECT_EQ(s.owner(fp, "J"), "B");
    EXPECT_EQ(s.owner(fp, "E1"), o.own_goal_owned ? "A" : "B");
    EXPECT_EQ(s.names(plan.paths[a]), (Names{"W1", "W2"}));
    if (o.own_goal_owned && o.pass != PassRule::kRoute) {
      EXPECT_EQ(s.names(plan.paths[b]), (Names{"S2", "S1", "J"}));
    } else {
      EXPECT_EQ(s.names(plan.paths[b]), (Names{"S2", "S1", "J", "E1", "E2"}));
    }
  }
}

// A one node nearer, at W2: A: J 5, E1 10; B: J 8, E1 13. Every rule gives J and E1 to A; order
// A (5) first: A W2 J E1; B S2 S1 | J claimed.
TEST(FragmentHandWorked, TJunctionOwnerFollowsDistance) {
  for (const FragmentOptions& o : all_options()) {
    SCOPED_TRACE(label(o));
    Scene s(kTJunction);
    const RobotId a = s.add({.name = "A", .at = "W2", .goal = "E1"});
    const RobotId b = s.add({.name = "B", .at = "S2", .goal = "E2"});
    FragmentPlanner fp = make_fp(o);
    const Plan plan = plan_checked(fp, s);
    EXPECT_EQ(s.owner(fp, "J"), "A");
    EXPECT_EQ(s.owner(fp, "E1"), "A");
    EXPECT_EQ(s.names(plan.paths[a]), (Names{"W2", "J", "E1"}));
    EXPECT_EQ(s.names(plan.paths[b]), (Names{"S2", "S1"}));
  }
}

// ---- 5. four robots round a loop ---------------------------------------------------------------

// A loop n0..n7 (n0-n1-n2 and n4-n5-n6 5 m, the sides 4 m) with a 4 m bay s0, s2, s4, s6 at each
// corner; all 1 m/s. Robot r<k> waits in bay s<2k> and wants to go two steps forward (clockwise)
// round the loop, to the next corner n<2k+2>:
//   r0 s0 n0 n1 n2 (14 m)   r1 s2 n2 n3 n4 (12 m)   r2 s4 n4 n5 n6 (14 m)   r3 s6 n6 n7 n0 (12 m)
//   (the other way round is 30 or 32 m). Each corner is on two routes: critical points
//   n0 n2 n4 n6. Corner n<2k> is 4 m from r<k> (its first step) and 12 or 14 m from the robot
//   whose goal it is:
//            n0        n2        n4        n6
//   users    r0 4      r1 4      r2 4      r3 4
//            r3 12     r0 14     r1 12     r2 14
//   critical rule: each corner to the robot in its bay;  owned: to the robot whose goal it is.
//   Order: every robot's first critical point is at 4 m -> by name r0 r1 r2 r3.
//   critical, none / corridor (corners branch: no corridor): r<k> s n<2k> n<2k+1> | n<2k+2>:
//     all four move one corner on and wait in the middle of the next side.
//   critical, route: r0 wins n0 and passes the unclaimed n2: s0 n0 n1 n2; r1 s2 | n2 claimed;
//     r2 s4 n4 n5 n6; r3 s6 | n6 claimed. Two finish, two wait.
//   owned: every robot's first corner belongs to the robot behind it: nobody moves.
const char* const kLoop = R"(
    s0        s2
    |         |
    n0---n1---n2
    |         |
    n7        n3
    |         |
    n6---n5---n4
    |         |
    s6        s4
)";

TEST(FragmentHandWorked, FourRobotsRoundALoop) {
  const Names bay = {"s0", "s2", "s4", "s6"};
  const Names corner = {"n0", "n2", "n4", "n6"};
  const Names side = {"n1", "n3", "n5", "n7"};
  for (const FragmentOptions& o : all_options()) {
    SCOPED_TRACE(label(o));
    Scene s(kLoop);
    for (int k = 0; k < 4; ++k)
      s.add({.name = fmt::format("r{}", k), .at = bay[k], .goal = corner[(k + 1) % 4]});
    FragmentPlanner fp = make_fp(o);
    const Plan plan = plan_checked(fp, s);
    EXPECT_EQ(s.sorted(plan.critical), corner);
    for (int k = 0; k < 4; ++k) {
      SCOPED_TRACE(k);
      EXPECT_EQ(s.owner(fp, corner[k]), fmt::format("r{}", o.own_goal_owned ? (k + 3) % 4 : k));
      const Names path = s.names(plan.paths[k]);
      if (o.own_goal_owned) {
        EXPECT_TRUE(path.empty());
      } else if (o.pass == PassRule::kRoute) {
        if (k % 2 == 0) {
          EXPECT_EQ(path, (Names{bay[k], corner[k], side[k], corner[(k + 1) % 4]}));
        } else {
          EXPECT_TRUE(path.empty());
        }
      } else {
        EXPECT_EQ(path, (Names{bay[k], corner[k], side[k]}));
      }
    }
  }
}

// critical/none, one instance later: the four stand at n1 n3 n5 n7, each one step from its goal
// corner, which nobody else's route needs any more: no critical points, everybody finishes.
TEST(FragmentHandWorked, FourRobotsRoundALoopFinishNextInstance) {
  const Names corner = {"n0", "n2", "n4", "n6"};
  const Names side = {"n1", "n3", "n5", "n7"};
  Scene s(kLoop);
  for (int k = 0; k < 4; ++k)
    s.add({.name = fmt::format("r{}", k),
           .at = side[k],
           .goal = corner[(k + 1) % 4],
           .planned = true});
  FragmentPlanner fp = make_fp({FragmentMetric::kTime, false, PassRule::kNone});
  const Plan plan = plan_checked(fp, s, 5.0);
  EXPECT_TRUE(plan.critical.empty());
  for (int k = 0; k < 4; ++k)
    EXPECT_EQ(s.names(plan.paths[k]), (Names{side[k], corner[(k + 1) % 4]}));
}

// own_goal=owned, lifelong: the four stay in their bays (see expect_standoff_until_stall_timeout).
TEST(FragmentHandWorked, FourRobotsRoundALoopOwnedGoalsStandoff) {
  const Names bay = {"s0", "s2", "s4", "s6"};
  const Names corner = {"n0", "n2", "n4", "n6"};
  Scene s(kLoop);
  for (int k = 0; k < 4; ++k)
    s.add({.name = fmt::format("r{}", k),
           .at = bay[k],
           .goal = corner[(k + 1) % 4],
           .planned = true});
  for (FragmentMetric m : {FragmentMetric::kDistance, FragmentMetric::kTime}) {
    SCOPED_TRACE(m == FragmentMetric::kTime ? "space-time" : "space-only");
    expect_standoff_until_stall_timeout(s, {m, true, PassRule::kCorridor});
  }
}

// ---- 6. different speeds: space-only and space-time disagree ----------------------------------

// A merge: A0 A1 J X1 X2 X3 5 m apart; the stem B0 B1 J 4 m apart.
const char* const kMerge = R"(
A0---A1---J----X1---X2---X3
          |
          B1
          |
          B0
)";

// F at A0 -> X3 (A0 A1 J X1 X2 X3), S at B0 -> X2 (B0 B1 J X1 X2). Critical points J X1 X2.
//   metres:  F  J 10  X1 15  X2 20      S  J 8  X1 13  X2 18    -> space-only: S owns all three
//   (X2 is S's goal, so owned agrees). Order S (8) F (10): S B0 B1 J X1 X2; F A0 A1 | J.
// (a) F 1 m/s, S 0.25 m/s, every edge 1 m/s: S is nearer in metres but F arrives first.
//   seconds: F  J 10  X1 15  X2 20      S  J 32  X1 52  X2 72   -> space-time: F owns all three
//   (owned: X2 -> S). Order F (10 s) S (32 s).
//   critical, any pass: F A0 A1 J X1 X2 X3; S B0 B1 | J claimed.
//   owned, none:        F A0 A1 J X1 | X2 (S's).  owned, corridor / route: F won X1, in the
//                       corridor X1 X2 X3, and X2 is unclaimed: F passes it, A0 .. X3.
// (b) both 1 m/s, the stem B0-B1-J limited to 0.25 m/s: the edge limit alone decides.
//   seconds: S J 16+16 = 32, X1 37, X2 42; F as in (a): space-time as in (a).
// (c) F 1 m/s, S 0.25 m/s, and F's arm A0-A1-J limited to 0.2 m/s:
//   seconds: F  J 25+25 = 50  X1 55  X2 60      S  J 32  X1 52  X2 72
//   space-time: J -> S, X1 -> S, X2 -> F (owned: X2 -> S). Order S (32 s) F (50 s).
//   critical, none:     S B0 B1 J X1 | X2 owned by F.  F A0 A1 | J claimed.
//   critical, corridor: S won X1, X2 is in the same corridor and unclaimed: S B0 B1 J X1 X2.
//   critical, route:    the same.  owned: S owns all: S B0 B1 J X1 X2.  F A0 A1 always.
struct SpeedCase {
  const char* name;
  double f_speed, s_speed;
  const char* slow_arm;  // "A" or "B": that arm's two edges get `arm_limit`; "" none
  double arm_limit;
};

TEST(FragmentHandWorked, SpaceOnlyAndSpaceTimeDisagree) {
  const Names s_all = {"B0", "B1", "J", "X1", "X2"};
  const Names f_all = {"A0", "A1", "J", "X1", "X2", "X3"};
  for (const SpeedCase& c : {SpeedCase{"a: robot speeds", 1.0, 0.25, "", 0.0},
                             SpeedCase{"b: edge limit on S's arm", 1.0, 1.0, "B", 0.25},
                             SpeedCase{"c: edge limit on F's arm", 1.0, 0.25, "A", 0.2}}) {
    for (const FragmentOptions& o : all_options()) {
      SCOPED_TRACE(std::string(c.name) + " " + label(o));
      AsciiMapOptions mo;
      if (std::string(c.slow_arm) == "A") {
        mo.specs[pair_key("A0", "A1")].max_speed = c.arm_limit;
        mo.specs[pair_key("A1", "J")].max_speed = c.arm_limit;
      } else if (std::string(c.slow_arm) == "B") {
        mo.specs[pair_key("B0", "B1")].max_speed = c.arm_limit;
        mo.specs[pair_key("B1", "J")].max_speed = c.arm_limit;
      }
      Scene s(kMerge, mo);
      const RobotId f = s.add({.name = "F", .at = "A0", .goal = "X3", .speed = c.f_speed});
      const RobotId sl = s.add({.name = "S", .at = "B0", .goal = "X2", .speed = c.s_speed});
      FragmentPlanner fp = make_fp(o);
      const Plan plan = plan_checked(fp, s);
      EXPECT_EQ(s.sorted(plan.critical), (Names{"J", "X1", "X2"}));
      const Names fp_path = s.names(plan.paths[f]);
      const Names sp_path = s.names(plan.paths[sl]);
      if (o.metric == FragmentMetric::kDistance) {
        for (const char* v : {"J", "X1", "X2"}) EXPECT_EQ(s.owner(fp, v), "S") << v;
        EXPECT_EQ(sp_path, s_all);
        EXPECT_EQ(fp_path, (Names{"A0", "A1"}));
      } else if (std::string(c.slow_arm) != "A") {  // (a), (b)
        EXPECT_EQ(s.owner(fp, "J"), "F");
        EXPECT_EQ(s.owner(fp, "X1"), "F");
        EXPECT_EQ(s.owner(fp, "X2"), o.own_goal_owned ? "S" : "F");
        EXPECT_EQ(sp_path, (Names{"B0", "B1"}));
        if (o.own_goal_owned && o.pass == PassRule::kNone) {
          EXPECT_EQ(fp_path, (Names{"A0", "A1", "J", "X1"}));
        } else {
          EXPECT_EQ(fp_path, f_all);
        }
      } else {  // (c)
        EXPECT_EQ(s.owner(fp, "J"), "S");
        EXPECT_EQ(s.owner(fp, "X1"), "S");
        EXPECT_EQ(s.owner(fp, "X2"), o.own_goal_owned ? "S" : "F");
        EXPECT_EQ(fp_path, (Names{"A0", "A1"}));
        if (!o.own_goal_owned && o.pass == PassRule::kNone) {
          EXPECT_EQ(sp_path, (Names{"B0", "B1", "J", "X1"}));
        } else {
          EXPECT_EQ(sp_path, s_all);
        }
      }
    }
  }
}

// ---- 7. the safety invariant on random instances ----------------------------------------------

struct RandomWorld {
  std::unique_ptr<Map> map;
  std::unique_ptr<mrpp::routing::EdgePermissions> perms;
  std::deque<std::string> names;
  std::deque<mrpp::routing::RobotProfile> profiles;
  std::vector<RobotView> robots;
  std::string description;
};

/// A random connected graph of 6..16 nodes on a 3 m grid (a random spanning tree plus a few
/// chords, some one-way, random speed limits) and 2..6 robots at distinct nodes, a third of them
/// on an edge, with distinct free goals (a few parked: goal == at, a few with no goal).
RandomWorld random_world(std::mt19937& rng) {
  auto uni = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  RandomWorld w;
  const int n = uni(6, 16);
  mrpp::map::MapBuilder b("random graph");
  std::vector<int> cells(64);
  for (int i = 0; i < 64; ++i) cells[i] = i;
  std::shuffle(cells.begin(), cells.end(), rng);
  for (int i = 0; i < n; ++i)
    b.add_node(fmt::format("v{}", i), 3.0 * (cells[i] % 8), 3.0 * (cells[i] / 8));
  std::set<std::pair<int, int>> directed;
  const double speeds[] = {0.3, 0.5, 1.0};
  auto add = [&](int x, int y, bool two_way) {
    if (x == y || directed.count({x, y}) || directed.count({y, x})) return;
    mrpp::map::EdgeSpec e;
    e.max_speed = speeds[uni(0, 2)];
    b.add_edge(fmt::format("v{}", x), fmt::format("v{}", y), e);
    directed.insert({x, y});
    if (two_way) {
      b.add_edge(fmt::format("v{}", y), fmt::format("v{}", x), e);
      directed.insert({y, x});
    }
    w.description += fmt::format(" v{}{}v{}", x, two_way ? "<->" : "->", y);
  };
  for (int i = 1; i < n; ++i) add(i, uni(0, i - 1), true);
  for (int k = uni(0, n / 2); k > 0; --k) add(uni(0, n - 1), uni(0, n - 1), uni(0, 4) != 0);
  w.map = std::make_unique<Map>(std::move(b).build());
  const Map& m = *w.map;
  w.perms =
      std::make_unique<mrpp::routing::EdgePermissions>(mrpp::routing::EdgePermissions::all(m));

  const int robots = uni(2, std::min(6, n / 2));
  std::vector<NodeId> order(m.node_count());
  for (NodeId v = 0; v < order.size(); ++v) order[v] = v;
  std::shuffle(order.begin(), order.end(), rng);
  std::vector<char> taken(m.node_count(), 0);  // held or someone's goal
  for (int i = 0; i < robots; ++i) taken[order[i]] = 1;
  for (int i = 0; i < robots; ++i) {
    RobotView r;
    w.names.push_back(fmt::format("r{}", i));
    w.profiles.push_back({});
    w.profiles.back().speed = std::uniform_real_distribution<double>(0.2, 1.5)(rng);
    r.id = static_cast<RobotId>(i);
    r.name = &w.names.back();
    r.profile = &w.profiles.back();
    r.permissions = w.perms.get();
    r.at = order[i];
    if (uni(0, 2) == 0) {  // on an edge into `at` from a free neighbour
      for (mrpp::EdgeId e : m.in_edges(r.at)) {
        const NodeId from = m.edge(e).from;
        if (taken[from]) continue;
        taken[from] = 1;
        r.leaving = from;
        const double frac = std::uniform_real_distribution<double>(0.05, 0.95)(rng);
        r.remaining_length = frac * m.edge(e).length;
        r.remaining_time = r.remaining_length / std::min(r.speed(), m.edge(e).max_speed);
        break;
      }
    }
    r.planned_for_task = uni(0, 1) == 1;
    w.robots.push_back(r);
  }
  for (RobotView& r : w.robots) {
    const int kind = uni(0, 19);
    if (kind == 0) continue;  // no goal
    if (kind == 1) {
      r.goal = r.at;  // parked
      continue;
    }
    std::vector<NodeId> free;
    for (NodeId v = 0; v < m.node_count(); ++v)
      if (!taken[v]) free.push_back(v);
    if (free.empty()) continue;
    r.goal = free[uni(0, static_cast<int>(free.size()) - 1)];
    taken[r.goal] = 1;
  }
  return w;
}

std::string describe(const RandomWorld& w) {
  std::string s = "edges:" + w.description + "\nrobots:";
  for (const RobotView& r : w.robots) {
    s += fmt::format(" {} at v{}", *r.name, r.at);
    if (r.leaving != kNoNode) s += fmt::format(" (from v{})", r.leaving);
    s += r.goal == kNoNode ? " goal -" : fmt::format(" goal v{}", r.goal);
    s += fmt::format(" speed {:.2f};", r.speed());
  }
  return s;
}

/// Moves the world on by one step: robots on an edge arrive; robots at rest with a path start
/// along its first edge (half way along it at the next instance).
void advance(const Map& m, std::vector<RobotView>& robots, const Plan& plan, double t) {
  for (RobotView& r : robots) {
    const auto& p = plan.paths[r.id];
    if (r.moving()) {
      r.leaving = kNoNode;
      r.remaining_length = r.remaining_time = 0.0;
    } else if (p.size() >= 2) {
      const mrpp::map::Edge& e = m.edge(*m.find_edge(p[0], p[1]));
      r.leaving = p[0];
      r.at = p[1];
      r.remaining_length = e.length / 2;
      r.remaining_time = r.remaining_length / std::min(r.speed(), e.max_speed);
    }
    if (p.size() >= 2) r.planned_for_task = true;
    if (r.moving() || p.size() >= 2) r.idle_since = t;
  }
}

TEST(FragmentProperty, FirstFragmentsAreDisjointAndAvoidHeldNodes) {
  std::mt19937 rng(20240611);
  int plans = 0, with_critical = 0, with_deferral = 0;
  for (int it = 0; it < 200; ++it) {
    const RandomWorld start = random_world(rng);
    for (const FragmentOptions& o : all_options()) {
      for (bool deferral : {false, true}) {
        // A fresh copy of the robots (the map is shared), planned over four instances.
        std::vector<RobotView> robots = start.robots;
        FragmentPlanner fp = make_fp(o, deferral);
        double t = 0.0;
        for (int instance = 0; instance < 4; ++instance, t += 7.0) {
          const PlanningContext ctx{start.map.get(), t, robots};
          const Plan plan = fp.plan(ctx);
          ++plans;
          with_critical += !plan.critical.empty();
          with_deferral += !plan.deferrals.empty();
          const auto bad = plan_violations(ctx, plan);
          if (!bad.empty()) {
            ADD_FAILURE() << "iteration " << it << ", " << label(o) << ", deferral " << deferral
                          << ", instance " << instance << ": " << bad.front() << "\n"
                          << describe(start);
            return;
          }
          // Critical points are exactly the nodes on two or more routes (deferral off: every
          // route is the concatenation of its fragments), and each owner routes through it.
          if (!deferral) {
            std::map<NodeId, std::set<RobotId>> users;
            for (RobotId r = 0; r < robots.size(); ++r) {
              for (const auto& f : fp.last_fragments()[r])
                for (NodeId v : f) users[v].insert(r);
              if (!plan.paths[r].empty()) {
                ASSERT_FALSE(fp.last_fragments()[r].empty());
                ASSERT_EQ(plan.paths[r], fp.last_fragments()[r].front());
              }
            }
            std::vector<NodeId> expected;
            for (const auto& [v, u] : users) {
              if (u.size() < 2) continue;
              expected.push_back(v);
              const RobotId owner = fp.last_owner(v);
              EXPECT_TRUE(u.count(owner)) << "iteration " << it << " node v" << v;
              if (o.own_goal_owned) {
                for (RobotId r : u) {
                  if (robots[r].goal == v) {
                    EXPECT_EQ(owner, r) << "iteration " << it;
                  }
                }
              }
            }
            EXPECT_EQ(plan.critical, expected) << "iteration " << it << ", " << label(o);
          }
          advance(*start.map, robots, plan, t + 7.0);
        }
      }
    }
  }
  RecordProperty("plans", plans);
  RecordProperty("plans_with_critical_points", with_critical);
  RecordProperty("plans_with_deferrals", with_deferral);
  EXPECT_GT(with_critical, plans / 10);  // the random states do contend
}

// The checker itself: hand-made unsafe plans on the T-junction are caught.
TEST(FragmentProperty, CheckerCatchesUnsafePlans) {
  Scene s(kTJunction);
  s.add({.name = "A", .at = "W1", .goal = "E1"});
  s.add({.name = "B", .at = "S2", .goal = "E2"});
  auto ids = [&](Names n) {
    std::vector<NodeId> out;
    for (const auto& x : n) out.push_back(s.id(x));
    return out;
  };
  Plan plan;
  plan.paths = {ids({"W1", "W2", "J"}), ids({"S2", "S1", "J"})};  // both through J
  EXPECT_FALSE(plan_violations(s.ctx(), plan).empty());
  plan.paths = {ids({"W1", "W2", "J", "S1", "S2"}), {}};  // into B's node
  EXPECT_FALSE(plan_violations(s.ctx(), plan).empty());
  plan.paths = {ids({"W2", "J"}), {}};  // not from A's node
  EXPECT_FALSE(plan_violations(s.ctx(), plan).empty());
  plan.paths = {ids({"W1", "J"}), {}};  // no such edge
  EXPECT_FALSE(plan_violations(s.ctx(), plan).empty());
  plan.paths = {ids({"W1", "W2", "W1"}), {}};  // back over its own node
  EXPECT_EQ(plan_violations(s.ctx(), plan),
            (std::vector<std::string>{"robot 'A': path visits 'W1' twice"}));
  plan.paths = {ids({"W1", "W2", "J"}), ids({"S2", "S1"})};
  EXPECT_TRUE(plan_violations(s.ctx(), plan).empty());
}

// ---- 8. spatial deferral of a head-on deadlock in a dead-end row -------------------------------

// On kDeadEndRow: A deep in the row at d3 wants out, to h4 (d3 d2 d1 h5 h4, 17 m); B at d1 wants
// in, to d4 (d1 d2 d3 d4, 12 m). Each one's only way enters the node the other holds: both are
// passive, and they wait for each other (A -> B via d1, B -> A via d3): a wait-for cycle.
// Once both have been idle for cycle_confirm_s (5 s) it is a deadlock of kind "cycle". The side
// node: the nearest free node reachable now that is on neither desired route and nobody's goal.
//   A from d3: d2 (on both routes), d4 (B's route and goal); d1 is held: nothing.
//   B from d1 (node ids by drawing order h1 h2 h3 h4 h5 h6 d1..d4): h5 4 m (on A's route),
//   d2 4 m (on both), then h2 4+4 = 8 m: free, on no route, nobody's goal -> B goes to h2.
//   (h6 at 9 m would do too; h4 at 9 m is A's goal and on A's route.)
// B's path is d1 h5 h2, reserved against everybody: A's way out still enters d1 -> A waits.
// Next, B at h2 (t = 15): B holds there while A's way crosses B's own; A drives out alone,
// d3 d2 d1 h5 h4. Then A, at h4 with a new task (t = 40, begun after the deferral), no longer
// needs B's way: the deferral ends and B drives in, h2 h5 d1 d2 d3 d4, while A goes to h1.
TEST(FragmentDeferral, HeadOnDeadlockInADeadEndRow) {
  for (const FragmentOptions& o : all_options()) {
    SCOPED_TRACE(label(o));
    Scene s(kDeadEndRow);
    const RobotId a = s.add({.name = "A", .at = "d3", .goal = "h4", .planned = true});
    const RobotId b = s.add({.name = "B", .at = "d1", .goal = "d4", .planned = true});
    FragmentPlanner fp = make_fp(o, /*deferral=*/true);

    // t = 4: idle for 4 s < 5 s: no deadlock yet; both passive.
    Plan plan = plan_checked(fp, s, 4.0, true);
    EXPECT_TRUE(plan.deadlocks.empty());
    EXPECT_TRUE(plan.paths[a].empty());
    EXPECT_TRUE(plan.paths[b].empty());

    // t = 10: the cycle is confirmed; B is sent to h2.
    plan = fp.plan(s.ctx(10.0));
    expect_safe(s.ctx(10.0), plan);
    ASSERT_EQ(plan.deadlocks.size(), 1u);
    EXPECT_EQ(plan.deadlocks[0].kind, mrpp::planning::DeadlockKind::kCycle);
    EXPECT_EQ(plan.deadlocks[0].robots, (std::vector<RobotId>{a, b}));
    ASSERT_EQ(plan.deferrals.size(), 1u);
    EXPECT_EQ(plan.deferrals[0].first, b);
    EXPECT_EQ(s.map().node(plan.deferrals[0].second).name, "h2");
    EXPECT_EQ(s.names(plan.paths[b]), (Names{"d1", "h5", "h2"}));
    EXPECT_TRUE(plan.paths[a].empty());

    // t = 15: B has reached h2 and holds it; A drives out.
    s.robot(b).at = s.id("h2");
    s.robot(b).idle_since = 15.0;
    plan = fp.plan(s.ctx(15.0));
    expect_safe(s.ctx(15.0), plan);
    EXPECT_TRUE(plan.deadlocks.empty());
    EXPECT_TRUE(plan.paths[b].empty());
    EXPECT_EQ(s.names(plan.paths[a]), (Names{"d3", "d2", "d1", "h5", "h4"}));

    // t = 40: A at h4 with a new task to h1 (given at 35 s): B resumes.
    s.robot(a).at = s.id("h4");
    s.robot(a).goal = s.id("h1");
    s.robot(a).task_start_time = 35.0;
    s.robot(a).planned_for_task = false;
    s.robot(a).idle_since = 40.0;
    s.robot(b).idle_since = 40.0;
    plan = plan_checked(fp, s, 40.0, true);
    EXPECT_TRUE(plan.deferrals.empty());
    EXPECT_EQ(s.names(plan.paths[a]), (Names{"h4", "h1"}));
    EXPECT_EQ(s.names(plan.paths[b]), (Names{"h2", "h5", "d1", "d2", "d3", "d4"}));
  }
}

TEST(FragmentDeferral, PriorityGoesToTheTrappedRobotAndItsWayIsKept) {
  // T waits deep in the dead-end row (d3, for h1) and P outside it (h3, for d2), both for longer
  // than twice the stall timeout behind H, who is driving out (on d1 -> h5) and so no blocker.
  // Both are candidates for priority; P has waited longer, but its goal d2 lies on T's way:
  // parked there it would trap T again. T gets it. T's way is held (by H), so T waits, and with
  // reserve_way the free rest of its way (its goal h1 included) is kept from N, at h2 for h1.
  for (bool reserve : {true, false}) {
    SCOPED_TRACE(reserve ? "reserve_way" : "no reserve_way");
    Scene s(kDeadEndRow);
    const RobotId t = s.add({.name = "T", .at = "d3", .goal = "h1", .planned = true});
    const RobotId p =
        s.add({.name = "P", .at = "h3", .goal = "d2", .planned = true, .idle_since = -10.0});
    s.add({.name = "H",
           .at = "h5",
           .goal = "h6",
           .leaving = "d1",
           .remaining_length = 2.0,
           .planned = true,
           .idle_since = 130.0});
    const RobotId n = s.add({.name = "N", .at = "h2", .goal = "h1", .idle_since = 130.0});
    DeferralParams d;
    d.reserve_way = reserve;
    FragmentPlanner fp("fragment-space-time", FragmentOptions{}, d);
    const Plan plan = fp.plan(s.ctx(130.0));
    expect_safe(s.ctx(130.0), plan);
    EXPECT_EQ(plan.prioritised, (std::vector<RobotId>{t}));
    EXPECT_TRUE(plan.paths[t].empty());  // its way is held: it waits
    EXPECT_TRUE(plan.paths[p].empty());  // P's way is held too
    if (reserve) {
      EXPECT_TRUE(plan.paths[n].empty()) << "N took T's way";
    } else {
      EXPECT_EQ(s.names(plan.paths[n]), (Names{"h2", "h1"}));
    }
  }
}

}  // namespace
