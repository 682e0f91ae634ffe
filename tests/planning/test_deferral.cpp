// The rules of spatial deferral, each worked by hand on a small ASCII map (tests/support), and
// the ping-pong cases seen on real farms turned into small maps. The resolver is driven directly:
// each robot's desired route is its empty-map shortest route, as BasePlanner gives it.
#include <gtest/gtest.h>

#include <algorithm>
#include <deque>
#include <string>
#include <utility>
#include <vector>

#include "mrpp/map/map.hpp"
#include "mrpp/planning/deferral.hpp"
#include "mrpp/routing/permissions.hpp"
#include "mrpp/routing/route_search.hpp"
#include "support/ascii_map.hpp"
#include "support/scene.hpp"

namespace {

using namespace mrpp::test::scene_names;  // NOLINT(google-build-using-namespace)
using mrpp::planning::DeadlockKind;
using mrpp::planning::DeadlockResolution;
using mrpp::planning::DeferralResolver;
using mrpp::planning::DeferralResult;

using mrpp::test::RobotSetup;

/// A scene (tests/support/scene.hpp) whose robots are all planned for their tasks, driven
/// through the resolver directly.
class Scene : public mrpp::test::Scene {
 public:
  explicit Scene(const std::string& picture) : mrpp::test::Scene(picture), search_(map()) {}

  RobotId add(RobotSetup s) {
    s.planned = true;
    return mrpp::test::Scene::add(s);
  }

  /// One planning instance at time t.
  DeferralResult update(DeferralResolver& resolver, double t) {
    holder_.assign(map().node_count(), kNoRobot);
    routes_.assign(robots().size(), {});
    for (const RobotView& r : robots()) {
      holder_[r.at] = r.id;
      if (r.goal == kNoNode || r.goal == r.at) continue;
      mrpp::routing::SearchOptions o;
      o.permissions = r.permissions;
      if (auto route = search_.shortest(r.at, r.goal, o)) routes_[r.id] = route->nodes;
    }
    const DeferralResolver::DesiredRoute desired = [this](const RobotView& r) {
      return std::span<const NodeId>(routes_[r.id]);
    };
    return resolver.update(ctx(t), holder_, search_, desired);
  }

  /// The deferrals as "robot->node" texts.
  std::vector<std::string> deferrals(const DeferralResult& d) const {
    std::vector<std::string> out;
    for (auto [r, n] : d.deferrals) out.push_back(robot_name(r) + "->" + name(n));
    return out;
  }

 private:
  mrpp::routing::RouteSearch search_;
  std::vector<RobotId> holder_;
  std::vector<std::vector<NodeId>> routes_;
};

using Texts = std::vector<std::string>;

// Every rule on: the root blocker and never deeper are off by default (measured: they cost
// throughput over the farm family, docs/planners.md) but are what these tests check.
DeferralParams rules() {
  DeferralParams p;
  p.root_blocker = true;
  p.never_deeper = true;
  return p;
}

// A headland h1 h2 h3 with a dead-end row d1..d5 off h2 (5 m a column, 2 m a line).
const char* const kRow = R"(
h1---h2---h3
     |
     d1
     |
     d2
     |
     d3
     |
     d4
     |
     d5
)";

// Rule: never deeper into the dead-end row the robot stands in, unless its goal lies there.
// (On Clock House a robot was sent one node deeper into its own row again and again.)
// X at d3 wants out (to h1); Y at d2 wants in (to d4). Each holds a node on the other's way: a
// wait-for cycle, confirmed after 5 s idle. By distance alone X would go: d5 is 4 m away, free,
// on nobody's way and nobody's goal (d4 is Y's goal, passable). But d5 is deeper in X's own row
// and X's goal is outside it. Y, from d2: d1 and h2 are on X's way, h1 is X's goal; h3 (4 + 4 +
// 5 = 13 m) is free -> Y is sent to h3, out of the way.
TEST(Deferral, NeverDeeperIntoItsOwnDeadEnd) {
  Scene s(kRow);
  const RobotId x = s.add({.name = "X", .at = "d3", .goal = "h1"});
  s.add({.name = "Y", .at = "d2", .goal = "d4"});
  DeferralResolver resolver(rules());
  EXPECT_TRUE(s.update(resolver, 4.0).deadlocks.empty());  // idle 4 s < 5 s: no deadlock yet
  const DeferralResult r = s.update(resolver, 10.0);
  ASSERT_EQ(r.deadlocks.size(), 1u);
  EXPECT_EQ(r.deadlocks[0].kind, DeadlockKind::kCycle);
  EXPECT_EQ(r.deadlocks[0].resolution, DeadlockResolution::kDeferral);
  EXPECT_EQ(s.deferrals(r), (Texts{"Y->h3"}));
  EXPECT_FALSE(resolver.is_deferred(x));
}

// The exception: deeper is allowed when the robot's own goal lies in that row.
// Y at d1 wants d5 but P stands parked (no task) at d3; W at h2 wants d1, where Y stands. Y has
// stood still for 70 s behind P: a stall; the group is Y and P (standing still), W has not
// waited long enough to count. P has nowhere to go: d4 and d5 are deeper in its row (and it has no
// goal), d2 is on Y's way. Y may go to d2 (deeper, but its goal d5 is in this row; on its own
// way, which the first, strictest pass avoids): d2 is on nobody else's way -> Y goes to d2 and W
// can reach d1.
TEST(Deferral, DeeperIsAllowedWhenTheGoalLiesInTheRow) {
  Scene s(kRow);
  s.add({.name = "Y", .at = "d1", .goal = "d5"});
  s.add({.name = "P", .at = "d3"});
  s.add({.name = "W", .at = "h2", .goal = "d1", .idle_since = 40.0});
  DeferralResolver resolver(rules());
  const DeferralResult r = s.update(resolver, 70.0);
  ASSERT_EQ(r.deadlocks.size(), 1u);
  EXPECT_EQ(r.deadlocks[0].kind, DeadlockKind::kStall);
  EXPECT_EQ(s.deferrals(r), (Texts{"Y->d2"}));
}

// Rule: when no robot of the deadlock has a side node, the report says so.
// A short row h1 d1 d2: A at d2 wants h1, B at d1 wants d2. A cannot go deeper (nothing
// there), B's only other node h1 is A's goal: nothing can be done.
TEST(Deferral, NoSideNodeIsReported) {
  Scene s(R"(
h1
|
d1
|
d2
)");
  s.add({.name = "A", .at = "d2", .goal = "h1"});
  s.add({.name = "B", .at = "d1", .goal = "d2"});
  DeferralResolver resolver(rules());
  const DeferralResult r = s.update(resolver, 10.0);
  ASSERT_EQ(r.deadlocks.size(), 1u);
  EXPECT_EQ(r.deadlocks[0].resolution, DeadlockResolution::kNone);
  EXPECT_TRUE(r.deadlocks[0].no_side_node);
  EXPECT_TRUE(r.deferrals.empty());
}

// Rule: move the root blocker, the robot whose move frees the most waiting robots.
//        y1        y2
//        |         |
//   w1---j1---b1---j2---w2        (w1 is 3 m from j1, the other hops 5 m; lines 2 m apart)
//        |         |
//        x1        x2
// W1 at w1 wants x2 (w1 j1 b1 j2 x2) and W2 at w2 wants x1 (w2 j2 b1 j1 x1): both wait for B at
// b1. B wants w1 (b1 j1 w1): it waits for W1, a wait-for cycle W1 <-> B. W1's nearest side node
// is y1 (3 + 4 = 7 m); B's is 9 m away (y1 or y2). Nearest first would move W1, which frees B
// only; moving B frees W1 and W2 -> B goes, to y1 or y2.
TEST(Deferral, TheRootBlockerMoves) {
  Scene s(R"(
     y1        y2
     |         |
  w1-j1---b1---j2---w2
     |         |
     x1        x2
)");
  s.add({.name = "W1", .at = "w1", .goal = "x2"});
  const RobotId b = s.add({.name = "B", .at = "b1", .goal = "w1"});
  s.add({.name = "W2", .at = "w2", .goal = "x1"});
  DeferralResolver resolver(rules());
  const DeferralResult r = s.update(resolver, 10.0);
  ASSERT_EQ(r.deferrals.size(), 1u);
  EXPECT_EQ(r.deferrals[0].first, b) << s.deferrals(r)[0];
  const std::string side = s.name(r.deferrals[0].second);
  EXPECT_TRUE(side == "y1" || side == "y2") << side;
}

// Rule: never park on a node on another waiting robot's way.
// (On a farm, a robot alternated for 20 minutes between a headland node, where it blocked one
// waiting robot, and its row mouth, where it blocked another.)
//   w1---p1---z1---q1---s1---t1
//             |
//             m1
//             |
//             w2
// Z at z1 wants w1; W1 at w1 wants s1: a wait-for cycle. W2 at w2 wants p1 (w2 m1 z1 p1): it
// waits too, but is no part of the cycle. W1 has no side node (its only neighbour p1 is on both
// ways). For Z: p1 and q1 are on W1's way, s1 is W1's goal, m1 (4 m) is free but on W2's way:
// parked there Z would block W2 instead. t1 (15 m) is on nobody's way -> Z goes to t1.
TEST(Deferral, NeverParksOnAnotherWaitingRobotsWay) {
  Scene s(R"(
w1---p1---z1---q1---s1---t1
          |
          m1
          |
          w2
)");
  s.add({.name = "Z", .at = "z1", .goal = "w1"});
  s.add({.name = "W1", .at = "w1", .goal = "s1"});
  s.add({.name = "W2", .at = "w2", .goal = "p1", .idle_since = 8.0});
  DeferralResolver resolver(rules());
  const DeferralResult r = s.update(resolver, 10.0);
  EXPECT_EQ(s.deferrals(r), (Texts{"Z->t1"}));
}

// Rule: remember recent deferrals, so that the same robot is not sent back and forth between the
// same nodes.
//   p1---x1---y1---q1---r1
//        |
//        k1
// W at p1 wants q1 (p1 x1 y1 q1) and has waited 70 s behind Z, parked at x1: a stall. Z frees W;
// y1 is on W's way, k1 (4 m) is free -> Z goes to k1. Later Z is back at x1 and W is stalled
// again: k1 is still the nearest free node off W's way, but Z was sent x1 -> k1 within the memory
// window: it goes to r1 (15 m) instead. With no memory (defer_memory_s = 0) it is k1 again.
TEST(Deferral, RemembersRecentDeferrals) {
  for (double memory : {300.0, 0.0}) {
    SCOPED_TRACE(memory);
    Scene s(R"(
p1---x1---y1---q1---r1
     |
     k1
)");
    s.add({.name = "W", .at = "p1", .goal = "q1"});
    const RobotId z = s.add({.name = "Z", .at = "x1"});
    DeferralParams p = rules();
    p.memory_s = memory;
    DeferralResolver resolver(p);
    EXPECT_EQ(s.deferrals(s.update(resolver, 70.0)), (Texts{"Z->k1"}));
    // Z reaches k1 and holds it for hold_max_s; meanwhile nobody drives (W has priority but the
    // test moves nobody). Then Z is back at x1.
    s.robot(z).at = s.id("k1");
    s.update(resolver, 75.0);
    s.update(resolver, 140.0);  // held 65 s > hold_max_s: the deferral ends
    EXPECT_FALSE(resolver.is_deferred(z));
    s.robot(z).at = s.id("x1");
    const DeferralResult r = s.update(resolver, 150.0);
    EXPECT_EQ(s.deferrals(r), (Texts{memory > 0 ? "Z->r1" : "Z->k1"}));
  }
}

// Rule: aging. The robot with the oldest task, once older than priority_age_s (1200 s), is
// planned first, and its way is reserved even with reserve_way off: on Clock House newcomers kept
// entering the dead-end row a robot had to leave, and its task stayed open for 40 minutes.
// A at d3 wants h1 (d3 d2 d1 h2 h1), its task given at t = 0; C stands parked at d1, on A's way,
// and A has only just stopped (no stall yet). B at h3 wants d5, its task given at t = 500. At
// t = 1300 A's task is 1300 s old, B's 800 s: A goes first. Its way is held (C at d1), so A
// waits, but the free rest of its way (d2, h2, h1) is reserved: B may not enter the row. At
// t = 1100 nobody's task is old enough; with priority_age_s = 0 there is no aging at all.
TEST(Deferral, TheOldestTaskGoesFirstWithItsWayReserved) {
  for (const auto& [t, age] : {std::pair{1300.0, 1200.0}, {1100.0, 1200.0}, {1300.0, 0.0}}) {
    SCOPED_TRACE(testing::Message() << "t " << t << " priority_age_s " << age);
    Scene s(kRow);
    const RobotId a = s.add({.name = "A", .at = "d3", .goal = "h1", .idle_since = t});
    s.add({.name = "C", .at = "d1"});
    const RobotId b = s.add({.name = "B", .at = "h3", .goal = "d5", .idle_since = t});
    s.robot(b).task_start_time = 500.0;
    DeferralParams p;
    p.priority_age_s = age;
    p.reserve_way = false;  // the registry default
    DeferralResolver resolver(p);
    const DeferralResult r = s.update(resolver, t);
    EXPECT_TRUE(r.deadlocks.empty());
    const bool aged = age > 0.0 && t - 0.0 >= age;
    EXPECT_EQ(r.prioritised, aged ? std::vector<RobotId>{a} : std::vector<RobotId>{});
    EXPECT_EQ(r.effective[a].goal, aged ? kNoNode : s.id("h1"));
    EXPECT_EQ(r.effective[b].goal, s.id("d5"));
    std::vector<std::string> reserved;
    for (NodeId n : r.reserved) reserved.push_back(s.name(n));
    std::sort(reserved.begin(), reserved.end());
    EXPECT_EQ(reserved, aged ? (Texts{"d2", "d3", "h1", "h2"}) : Texts{});
  }
}

}  // namespace
