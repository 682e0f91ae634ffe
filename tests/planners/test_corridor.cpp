// The Corridor Planner (mrpp/planners/corridor.hpp): hand-worked corridor cases drawn below, and a
// property test of its safety model against an independent brute-force search of every
// interleaving of robot moves on small random corridor maps.
//
// The rules the hand working applies:
//  1. A robot's claim is its empty-map shortest route to its goal, and, when the goal lies in a
//     dead end, the way back out to the mouth.
//  2. i waits for j when j stands on i's claim (after where i stands) or j holds a corridor i's
//     claim enters that cannot be shared (dead ends: any other holder; through corridors: the
//     opposite direction). A robot is completable when no cycle of waiting is reachable from it.
//  3. Robots holding grants are planned first, then by task start time. Each walks its route over
//     free nodes, taking a grant at each corridor it may share; it stops at the furthest node from
//     which (with those grants) it is completable; stopping nowhere beyond, it stays.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <deque>
#include <map>
#include <queue>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "mrpp/map/map.hpp"
#include "mrpp/planners/corridor.hpp"
#include "mrpp/planners/corridor_time_windows.hpp"
#include "mrpp/planners/registry.hpp"
#include "mrpp/planning/planner.hpp"
#include "mrpp/routing/permissions.hpp"
#include "support/ascii_map.hpp"
#include "support/graph_paths.hpp"
#include "support/random_maps.hpp"
#include "support/scene.hpp"

namespace {

using namespace mrpp::test::scene_names;  // NOLINT(google-build-using-namespace)
using mrpp::planners::CorridorOptions;
using mrpp::planners::CorridorPlanner;
using mrpp::planners::CorridorSafety;
using mrpp::planners::CorridorTable;

// The scene scaffold (tests/support/scene.hpp), under the names these cases have always used.
using RobotSetup = mrpp::test::RobotSetup;
using Scene = mrpp::test::Scene;

// Without a time window (horizon_s 0) unless asked: robots reserve their whole free way, which is
// what the hand working below follows; the time-window cases set one.
CorridorPlanner make_planner(bool share_dead_ends = true, double horizon_s = 0.0) {
  DeferralParams d;
  d.enabled = false;  // the cases below are about the corridor rules alone
  CorridorOptions o;
  o.share_dead_ends = share_dead_ends;
  o.horizon_s = horizon_s;
  return CorridorPlanner(o, d);
}

/// Paths never share a node and never enter a node another robot holds.
void expect_disjoint(const PlanningContext& ctx, const Plan& plan) {
  std::map<NodeId, RobotId> used;
  for (const RobotView& r : ctx.robots) {
    used[r.at] = r.id;
    if (r.leaving != kNoNode) used[r.leaving] = r.id;
  }
  for (const RobotView& r : ctx.robots) {
    const auto& p = plan.paths[r.id];
    for (std::size_t k = 0; k < p.size(); ++k) {
      auto [it, fresh] = used.emplace(p[k], r.id);
      EXPECT_TRUE(fresh || it->second == r.id)
          << *r.name << " drives through " << ctx.map->node(p[k]).name << " used by "
          << *ctx.robots[it->second].name;
    }
  }
}

// ---- 1. a dead-end row: one robot at a time, the others wait off its way out -------------------

// h3 is the only branching node: h1-h2, h4-h5 and d1-d2-d3 are dead-end corridors off it.
const char* const kDeadEnd = R"(
h1-----h2-----h3-----h4-----h5
              |
              d1
              |
              d2
              |
              d3
)";

// A at h1 -> d3 (task start 0), B at h5 -> d2 (task start 1). Nobody holds a grant, so A goes
// first: its claim h1 h2 h3 d1 d2 d3 d2 d1 h3 is free, it takes the grants of h1..h2 (standing in
// it) and d1..d3, and stops at its goal d3 (completable: nobody stands on d3 d2 d1 h3).
// B: h4 (grant of h4..h5, which nobody else holds), then h3, taken by A's path: it stops at h4.
// There, B waits for A (A holds the dead end d1..d3) but A does not wait for B (h4 is not on
// A's claim): completable, so B drives h5 -> h4 and waits there, off A's way.
// (With dead ends granted one at a time, share_dead_ends=false.)
TEST(CorridorHandWorked, DeadEndIsGrantedToOneRobotAndTheOtherWaitsOffItsWay) {
  Scene s(kDeadEnd);
  const RobotId a = s.add({"A", "h1", "d3", "", 0.0});
  const RobotId b = s.add({"B", "h5", "d2", "", 1.0});
  CorridorPlanner p = make_planner(false);
  const Plan plan = p.plan(s.ctx());
  expect_disjoint(s.ctx(), plan);
  EXPECT_EQ(s.names(plan.paths[a]), (Names{"h1", "h2", "h3", "d1", "d2", "d3"}));
  EXPECT_EQ(s.names(plan.paths[b]), (Names{"h5", "h4"}));
  const int row = p.table().corridor_of(s.id("d1"));
  ASSERT_GE(row, 0);
  EXPECT_TRUE(p.table().exclusive(row));
  EXPECT_EQ(p.table().mouth(row), s.id("h3"));
  EXPECT_EQ(p.safety().holders(row), (std::vector<RobotId>{a}));
  // For the trace: A holds h1..h2 (it stands in it) and the row; B holds h4..h5.
  std::map<std::string, std::vector<RobotId>> grants;
  for (const auto& g : plan.grants) grants[g.resource] = g.robots;
  EXPECT_EQ(grants.size(), 3u);
  EXPECT_EQ(grants[p.table().label(row)], (std::vector<RobotId>{a}));
  EXPECT_EQ(grants[p.table().label(p.table().corridor_of(s.id("h4")))], (std::vector<RobotId>{b}));
}

// The next instance, with dead ends granted one at a time (share_dead_ends=false): A at rest at
// d2 (driving on to d3), B at h4 at rest. B's walk: h3 is free now; d1 is free too but in the dead
// end A holds: no grant (B is queued for it). Furthest: h3. From h3 B would wait for A (the
// grant), and A for B (B would stand on h3, on A's way back out: d3 d2 d1 h3): a cycle, so B may
// not stop on h3, and there is nothing between h4 and h3: B stays at h4. A keeps the rest of its
// path.
TEST(CorridorHandWorked, NoRobotWaitsOnTheMouthOfARowAnotherHolds) {
  Scene s(kDeadEnd);
  const RobotId a = s.add({"A", "h1", "d3", "", 0.0});
  const RobotId b = s.add({"B", "h5", "d2", "", 1.0});
  CorridorPlanner p = make_planner(false);
  (void)p.plan(s.ctx());
  s.place(a, "d2");
  s.place(b, "h4");
  const Plan plan = p.plan(s.ctx(10.0));
  expect_disjoint(s.ctx(10.0), plan);
  EXPECT_EQ(s.names(plan.paths[a]), (Names{"d2", "d3"}));
  EXPECT_TRUE(plan.paths[b].empty());
  std::vector<RobotId> w;
  p.safety().waits_for(b, w);
  EXPECT_EQ(w, (std::vector<RobotId>{a}));
  ASSERT_EQ(plan.queues.size(), 1u);  // B was refused the row
  EXPECT_EQ(plan.queues[0].resource, p.table().label(p.table().corridor_of(s.id("d1"))));
  EXPECT_EQ(plan.queues[0].robots, (std::vector<RobotId>{b}));
}

// With shared dead ends (the default), A at d2 coming from d1 (which it still holds), B at h4:
// no grant conflict in d1..d3, only positions. A is planned first and will stand at d3 (its claim
// from there: d3 d2 d1 h3). B's walk: h3, then d1, which A still holds: furthest h3. From h3 B's
// claim h3 d1 d2 d1 h3 passes nobody (A will stand on d3), while A's way out passes h3: A waits for
// B, B for nobody. So B may go to h3 and then into the row ahead of A: the deeper robot leaves
// last.
TEST(CorridorHandWorked, ASharedDeadEndIsLeftDeepestLast) {
  Scene s(kDeadEnd);
  const RobotId a = s.add({"A", "h1", "d3", "", 0.0});
  const RobotId b = s.add({"B", "h5", "d2", "", 1.0});
  CorridorPlanner p = make_planner(true);
  (void)p.plan(s.ctx());
  s.place(a, "d2", "d1");
  s.place(b, "h4");
  const Plan plan = p.plan(s.ctx(10.0));
  expect_disjoint(s.ctx(10.0), plan);
  EXPECT_EQ(s.names(plan.paths[a]), (Names{"d2", "d3"}));
  EXPECT_EQ(s.names(plan.paths[b]), (Names{"h4", "h3"}));
  std::vector<RobotId> w;
  p.safety().waits_for(a, w);
  EXPECT_EQ(w, (std::vector<RobotId>{b}));
  p.safety().waits_for(b, w);
  EXPECT_TRUE(w.empty());
}

// ---- 2. a through corridor: convoys one way, never head-on ----------------------------------

// a4 and b3 branch (three neighbours each); r1-r2 is a through corridor between them; the loops
// a1 a2 a3 and b1 b2 b4 hang off a4 and b3.
const char* const kThrough = R"(
a1-----a2                   b1-----b2
|      |                    |      |
a3-----a4-----r1-----r2-----b3-----b4
)";

// Instance 1: A at a4 -> b1 (task start 0), C at a3 -> b1's neighbour b2 (task start 1).
// A: r1 (grant of r1..r2 eastwards), r2, b3, b1 (grant of the loop b1..b4): all free; at its goal
// b1 its claim is empty, so it is completable there: path a4 r1 r2 b3 b1. C: a4 is on A's path:
// C stays.
// Instance 2: A at r2 (coming from r1, which it still holds), C at a3. C: a4, then r1 (held):
// furthest a4, where C waits for A (standing on r2, on C's claim), which is completable: C drives
// to a4. Instance 3: A at b3 (coming from r2), C at a4: r1 is in the corridor A holds eastwards;
// C goes east too, so it joins the convoy; r2 is held: C stops at r1.
TEST(CorridorHandWorked, SameDirectionRobotsFollowAsAConvoy) {
  Scene s(kThrough);
  const RobotId a = s.add({"A", "a4", "b1", "", 0.0});
  const RobotId c = s.add({"C", "a3", "b2", "", 1.0});
  CorridorPlanner p = make_planner();
  Plan plan = p.plan(s.ctx());
  expect_disjoint(s.ctx(), plan);
  EXPECT_EQ(s.names(plan.paths[a]), (Names{"a4", "r1", "r2", "b3", "b1"}));
  EXPECT_TRUE(plan.paths[c].empty());
  const int row = p.table().corridor_of(s.id("r1"));
  ASSERT_GE(row, 0);
  EXPECT_FALSE(p.table().exclusive(row));
  const int east = p.table().step_direction(row, s.id("a4"), s.id("r1"));
  ASSERT_NE(east, 0);
  EXPECT_EQ(p.table().step_direction(row, s.id("r2"), s.id("b3")), east);
  EXPECT_EQ(p.safety().direction(a, row), east);

  s.place(a, "r2", "r1");
  plan = p.plan(s.ctx(5.0));
  expect_disjoint(s.ctx(5.0), plan);
  EXPECT_EQ(s.names(plan.paths[c]), (Names{"a3", "a4"}));

  s.place(a, "b3", "r2");
  s.place(c, "a4");
  plan = p.plan(s.ctx(10.0));
  expect_disjoint(s.ctx(10.0), plan);
  EXPECT_EQ(s.names(plan.paths[c]), (Names{"a4", "r1"}));
  EXPECT_EQ(p.safety().holders(row), (std::vector<RobotId>{a, c}));
  EXPECT_EQ(p.safety().direction(c, row), east);
}

// A at a4 -> b1 (task start 0) takes r1..r2 eastwards (as above). D at b4 -> a3 (task start 1)
// goes west: its walk reaches b3, which is on A's path, so it stays; it waits for A, whose grant
// it cannot share (opposite direction), and A, at its goal, waits for nobody.
TEST(CorridorHandWorked, OppositeDirectionsNeverShareACorridor) {
  Scene s(kThrough);
  const RobotId a = s.add({"A", "a4", "b1", "", 0.0});
  const RobotId d = s.add({"D", "b4", "a3", "", 1.0});
  CorridorPlanner p = make_planner();
  Plan plan = p.plan(s.ctx());
  expect_disjoint(s.ctx(), plan);
  EXPECT_EQ(s.names(plan.paths[a]), (Names{"a4", "r1", "r2", "b3", "b1"}));
  EXPECT_TRUE(plan.paths[d].empty());
  const int row = p.table().corridor_of(s.id("r1"));
  EXPECT_TRUE(plan.queues.empty());  // D's walk ends at b3, before the corridor
  const int east = p.table().step_direction(row, s.id("a4"), s.id("r1"));
  ASSERT_NE(east, 0);
  EXPECT_FALSE(p.safety().compatible(d, row, -east));
  EXPECT_TRUE(p.safety().compatible(d, row, east));
  std::vector<RobotId> w;
  p.safety().waits_for(d, w);
  EXPECT_EQ(w, (std::vector<RobotId>{a}));
}

// ---- 3. time windows: a robot going the other way passes while the first is still far ------

// a4 and b3 branch; r1-r2 is a through corridor between them; a1, a2, b1 and e1..e4 are dead
// ends. Every edge is 7 m (a4-a2, b3-b1: 4 m) at 1 m/s; robots drive 0.8 m/s: 8.75 s per 7 m.
const char* const kWindow = R"(
a1-----a4-----r1-----r2-----b3-----e1-----e2-----e3-----e4
       |                    |
       a2                   b1
)";

// D comes from the e-side going west through r1..r2 to a2 (task start 0: planned first); A at a1
// goes east through it to b1. With a 20 s window:
//  - D near (at e1: b3 at 8.75 s, r2 at 17.5 s): r2 is inside its window, so D takes r1..r2
//    westwards and drives to r2 (nobody stands on its claim r2 r1 a4 a2 a4). A reaches a4 at
//    8.75 s and r1 at 17.5 s, but r1..r2 is held the other way: A is queued there. It would stop
//    at a4, on D's claim (D waits for A standing there, A for D's grant: a cycle), so it stays.
//  - D far (at e4: e3 8.75 s, e2 17.5 s, e1 26.25 s): the corridor is beyond its window, so D
//    drives e3 e2 and asks for nothing more. A takes r1..r2 eastwards and drives a4 r1 (r2 at
//    26.25 s is beyond its window), completable there (nobody stands on r1 r2 b3 b1 b3; D waits
//    for A, not A for D): it goes through first.
//  - D far without a window (horizon_s 0): D reserves its whole free way e3 .. a2, taking
//    r1..r2 westwards and a4, so A cannot even leave a1.
TEST(CorridorTimeWindow, OppositeRobotStillOutsideItsWindowLetsTheCorridorGoTheOtherWay) {
  Scene s(kWindow);
  const RobotId d = s.add({"D", "e4", "a2", "", 0.0});
  const RobotId a = s.add({"A", "a1", "b1", "", 1.0});
  CorridorPlanner p = make_planner(true, 20.0);
  const Plan plan = p.plan(s.ctx());
  expect_disjoint(s.ctx(), plan);
  EXPECT_EQ(s.names(plan.paths[d]), (Names{"e4", "e3", "e2"}));
  EXPECT_EQ(s.names(plan.paths[a]), (Names{"a1", "a4", "r1"}));
  const int row = p.table().corridor_of(s.id("r1"));
  ASSERT_GE(row, 0);
  EXPECT_FALSE(p.table().exclusive(row));
  const int east = p.table().step_direction(row, s.id("a4"), s.id("r1"));
  ASSERT_NE(east, 0);
  EXPECT_EQ(p.safety().holders(row), (std::vector<RobotId>{a}));
  EXPECT_EQ(p.safety().direction(a, row), east);
  EXPECT_TRUE(plan.queues.empty());
}

TEST(CorridorTimeWindow, OppositeRobotInsideItsWindowKeepsTheCorridorAndTheOtherWaits) {
  Scene s(kWindow);
  const RobotId d = s.add({"D", "e1", "a2", "", 0.0});
  const RobotId a = s.add({"A", "a1", "b1", "", 1.0});
  CorridorPlanner p = make_planner(true, 20.0);
  const Plan plan = p.plan(s.ctx());
  expect_disjoint(s.ctx(), plan);
  EXPECT_EQ(s.names(plan.paths[d]), (Names{"e1", "b3", "r2"}));
  EXPECT_TRUE(plan.paths[a].empty());
  const int row = p.table().corridor_of(s.id("r1"));
  ASSERT_GE(row, 0);
  const int east = p.table().step_direction(row, s.id("a4"), s.id("r1"));
  EXPECT_EQ(p.safety().holders(row), (std::vector<RobotId>{d}));
  EXPECT_EQ(p.safety().direction(d, row), -east);
  ASSERT_EQ(plan.queues.size(), 1u);
  EXPECT_EQ(plan.queues[0].resource, p.table().label(row));
  EXPECT_EQ(plan.queues[0].robots, (std::vector<RobotId>{a}));
}

TEST(CorridorTimeWindow, WithoutAWindowTheFarRobotReservesItsWholeWayAndTheOtherWaits) {
  Scene s(kWindow);
  const RobotId d = s.add({"D", "e4", "a2", "", 0.0});
  const RobotId a = s.add({"A", "a1", "b1", "", 1.0});
  CorridorPlanner p = make_planner(true, 0.0);
  const Plan plan = p.plan(s.ctx());
  expect_disjoint(s.ctx(), plan);
  EXPECT_EQ(s.names(plan.paths[d]), (Names{"e4", "e3", "e2", "e1", "b3", "r2", "r1", "a4", "a2"}));
  EXPECT_TRUE(plan.paths[a].empty());
  const int row = p.table().corridor_of(s.id("r1"));
  EXPECT_EQ(p.safety().holders(row), (std::vector<RobotId>{d}));
}

// The window counts what is left of the edge a robot is on, and always lets it reserve the next
// node.
TEST(CorridorTimeWindow, WindowPrefixTimesTheWayByTheRobotsSpeedAndTheEdgeLimits) {
  mrpp::test::AsciiMapOptions o;
  o.specs[mrpp::test::pair_key("r1", "r2")].max_speed = 0.35;  // 7 m at 0.35 m/s: 20 s
  const Map m = mrpp::test::ascii_map("window", kWindow, o);
  mrpp::routing::RobotProfile prof;  // 0.8 m/s
  RobotView r;
  r.profile = &prof;
  std::vector<NodeId> way;
  for (const char* n : {"a1", "a4", "r1", "r2", "b3"}) way.push_back(m.node_id(n));
  using mrpp::planners::window_prefix;
  // a4 at 8.75 s, r1 at 17.5 s, r2 at 37.5 s (the slow edge), b3 at 46.25 s.
  EXPECT_EQ(window_prefix(m, r, way, 20.0, 2), 3u);
  EXPECT_EQ(window_prefix(m, r, way, 40.0, 2), 4u);
  EXPECT_EQ(window_prefix(m, r, way, 1.0, 2), 2u);
  EXPECT_EQ(window_prefix(m, r, way, 0.0, 2), 5u);
  r.remaining_time = 5.0;  // still 5 s to a1
  EXPECT_EQ(window_prefix(m, r, way, 20.0, 2), 2u);
  EXPECT_DOUBLE_EQ(mrpp::planners::step_time(m, r, m.node_id("r1"), m.node_id("r2")), 20.0);
}

// ---- 4. passing a robot that stands on a wide place ------------------------------------------

// A ladder: a2, a3, b2 and b3 branch; a1-b1 and a4-b4 are corridors at its ends. Rungs are 2 m,
// the rest 7 m.
const char* const kLadder = R"(
a1-----a2-----a3-----a4
|      |      |      |
b1-----b2-----b3-----b4
)";

// A at a1 -> a3 (14 m along the top); B stands still on the branching node a2 (planned after A).
// The way round, a1 b1 b2 b3 a3, is 18 m: 4 m more. With pass_slack_m 20 A's claim goes round B
// (its whole way: no time window here); with pass_slack_m 3 it does not, and a2 being held, A
// stays.
TEST(CorridorPassing, ARobotGoesRoundOneStandingOnABranchingNodeWhenTheWayRoundIsShort) {
  for (const double slack : {20.0, 3.0}) {
    Scene s(kLadder);
    const RobotId a = s.add({"A", "a1", "a3", "", 0.0});
    s.add({"B", "a2", "b4", "", 5.0});
    DeferralParams d;
    d.enabled = false;
    CorridorOptions o;
    o.horizon_s = 0.0;
    o.pass_slack_m = slack;
    CorridorPlanner p(o, d);
    const Plan plan = p.plan(s.ctx());
    expect_disjoint(s.ctx(), plan);
    if (slack > 4.0) {
      EXPECT_EQ(s.names(plan.paths[a]), (Names{"a1", "b1", "b2", "b3", "a3"})) << slack;
    } else {
      EXPECT_TRUE(plan.paths[a].empty()) << slack;
    }
  }
}

// ---- 3. the safety model against brute force ------------------------------------------------

// A random connected map of 7..12 nodes: a random tree with up to two chords, so it has dead
// ends, through corridors and branching nodes.
Map random_map(std::mt19937& rng) {
  return mrpp::test::random_tree_map(rng, "random corridor map", 7, 12, 2);
}

using mrpp::test::bfs_path;

struct ModelRobot {
  std::vector<NodeId> claim;
  std::vector<std::pair<int, int>> grants;  // corridor, direction
};

/// Independent brute force over the model's moves: a robot steps to the next node of its claim
/// when no other robot stands there; stepping into a corridor it does not hold, it takes it if
/// every other holder goes the same way through a shareable corridor; stepping out of a corridor
/// it lets it go (a shared dead end needs no agreement, only free nodes); at the end of its claim
/// it leaves (the Banker's "finishes"). True when some order of steps lets every robot finish.
bool all_can_finish(const CorridorTable& t, const std::vector<ModelRobot>& robots) {
  struct State {
    std::vector<int> index;                   // along the claim; -1: finished
    std::vector<std::vector<int>> held, dir;  // per robot, sorted by corridor
    bool operator<(const State& o) const {
      return std::tie(index, held, dir) < std::tie(o.index, o.held, o.dir);
    }
  };
  State start;
  for (const ModelRobot& r : robots) {
    start.index.push_back(r.claim.size() <= 1 ? -1 : 0);
    std::vector<std::pair<int, int>> g = r.grants;
    std::sort(g.begin(), g.end());
    start.held.emplace_back();
    start.dir.emplace_back();
    for (auto [c, d] : g) {
      start.held.back().push_back(c);
      start.dir.back().push_back(d);
    }
    if (start.index.back() < 0) start.held.back().clear(), start.dir.back().clear();
  }
  std::set<State> seen{start};
  std::vector<State> stack{start};
  while (!stack.empty()) {
    State s = stack.back();
    stack.pop_back();
    if (std::all_of(s.index.begin(), s.index.end(), [](int i) { return i < 0; })) return true;
    for (std::size_t i = 0; i < robots.size(); ++i) {
      if (s.index[i] < 0) continue;
      const auto& claim = robots[i].claim;
      const std::size_t k = static_cast<std::size_t>(s.index[i]);
      const NodeId from = claim[k], to = claim[k + 1];
      bool free = true;
      for (std::size_t j = 0; j < robots.size(); ++j) {
        if (j != i && s.index[j] >= 0 &&
            robots[j].claim[static_cast<std::size_t>(s.index[j])] == to)
          free = false;
      }
      if (!free) continue;
      State n = s;
      auto& held = n.held[i];
      auto& dir = n.dir[i];
      const int cf = t.corridor_of(from), ct = t.corridor_of(to);
      if (ct >= 0 && std::find(held.begin(), held.end(), ct) == held.end()) {
        const int d = t.step_direction(ct, from, to);
        bool ok = true;
        for (std::size_t j = 0; j < robots.size(); ++j) {
          if (j == i) continue;
          for (std::size_t g = 0; g < n.held[j].size(); ++g) {
            if (n.held[j][g] == ct && !t.shared(ct) &&
                (t.exclusive(ct) || d == 0 || n.dir[j][g] != d))
              ok = false;
          }
        }
        if (!ok) continue;
        held.push_back(ct);
        dir.push_back(d);
      }
      if (cf >= 0 && cf != ct) {
        auto it = std::find(held.begin(), held.end(), cf);
        if (it != held.end()) {
          dir.erase(dir.begin() + (it - held.begin()));
          held.erase(it);
        }
      }
      if (k + 2 == claim.size()) {
        n.index[i] = -1;
        held.clear();
        dir.clear();
      } else {
        n.index[i] = static_cast<int>(k + 1);
      }
      // Keep the grant lists sorted so equal states compare equal.
      std::vector<std::pair<int, int>> g;
      for (std::size_t x = 0; x < held.size(); ++x) g.emplace_back(held[x], dir[x]);
      std::sort(g.begin(), g.end());
      held.clear();
      dir.clear();
      for (auto [c, d] : g) held.push_back(c), dir.push_back(d);
      if (seen.insert(n).second) stack.push_back(std::move(n));
    }
  }
  return false;
}

/// A random state of 2..4 robots at distinct nodes, each claiming its shortest way to a random
/// goal; robots in a corridor hold it, and some hold the first corridor ahead, where the grant
/// rules allow.
std::vector<ModelRobot> random_state(std::mt19937& rng, const Map& m, const CorridorTable& t,
                                     CorridorSafety& safety) {
  const int count = std::uniform_int_distribution<int>(2, 4)(rng);
  std::vector<NodeId> nodes(m.node_count());
  for (NodeId v = 0; v < nodes.size(); ++v) nodes[v] = v;
  std::shuffle(nodes.begin(), nodes.end(), rng);
  std::vector<ModelRobot> robots(static_cast<std::size_t>(count));
  safety.reset(t, robots.size());
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const NodeId at = nodes[i];
    NodeId goal = nodes[std::uniform_int_distribution<std::size_t>(0, nodes.size() - 1)(rng)];
    robots[i].claim = goal == at ? std::vector<NodeId>{at} : bfs_path(m, at, goal);
    safety.set_claim(static_cast<RobotId>(i), robots[i].claim);
  }
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const auto& claim = robots[i].claim;
    const RobotId r = static_cast<RobotId>(i);
    auto try_grant = [&](int c) {
      const int d = t.way_direction(c, claim);
      if (safety.holds(r, c) || !safety.compatible(r, c, d)) return false;
      safety.grant(r, c, d);
      robots[i].grants.emplace_back(c, d);
      return true;
    };
    const int here = t.corridor_of(claim[0]);
    if (here >= 0 && !try_grant(here)) {  // two robots stand in one corridor against the rules
      robots.clear();
      return robots;
    }
    if (std::bernoulli_distribution(0.5)(rng)) {
      for (std::size_t k = 1; k < claim.size(); ++k) {
        const int c = t.corridor_of(claim[k]);
        if (c >= 0 && c != here) {
          try_grant(c);
          break;
        }
      }
    }
  }
  return robots;
}

// Whenever the model calls a state safe, some order of moves lets every robot finish (dead ends
// one at a time in even trials, shared in odd ones).
TEST(CorridorSafetyModel, NeverCallsAStateSafeThatBruteForceFindsDeadlocked) {
  std::mt19937 rng(20261218);
  int safe_states = 0, unsafe_states = 0, unsafe_but_finishable = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const Map m = random_map(rng);
    const CorridorTable t(m, /*share_dead_ends=*/trial % 2 == 1);
    CorridorSafety safety;
    const std::vector<ModelRobot> robots = random_state(rng, m, t, safety);
    if (robots.empty()) continue;
    const bool finishable = all_can_finish(t, robots);
    if (safety.safe()) {
      ++safe_states;
      EXPECT_TRUE(finishable) << "trial " << trial << ": called safe, but deadlocked";
    } else {
      ++unsafe_states;
      unsafe_but_finishable += finishable ? 1 : 0;
    }
  }
  // Both verdicts occur, so the test says something; the model may be cautious (it calls some
  // finishable states unsafe), never reckless.
  EXPECT_GT(safe_states, 100);
  EXPECT_GT(unsafe_states, 20);
  RecordProperty("unsafe_but_finishable", unsafe_but_finishable);
}

// The planner's use: from a safe state, one robot moves forward along its claim (taking the
// corridors it passes where the rules allow); when the model finds that robot completable
// afterwards, the whole state after the move is one from which every robot can finish.
TEST(CorridorSafetyModel, AMoveThatLeavesTheMoverCompletableKeepsTheStateSafe) {
  std::mt19937 rng(7);
  int checked = 0, refused = 0;
  for (int trial = 0; trial < 1500; ++trial) {
    const Map m = random_map(rng);
    const CorridorTable t(m, /*share_dead_ends=*/trial % 2 == 1);
    CorridorSafety safety;
    std::vector<ModelRobot> robots = random_state(rng, m, t, safety);
    if (robots.empty() || !safety.safe()) continue;
    const std::size_t i = std::uniform_int_distribution<std::size_t>(0, robots.size() - 1)(rng);
    ModelRobot& r = robots[i];
    if (r.claim.size() < 2) continue;
    const std::size_t stop = std::uniform_int_distribution<std::size_t>(1, r.claim.size() - 1)(rng);
    bool possible = true;
    for (std::size_t k = 1; k <= stop && possible; ++k) {
      for (std::size_t j = 0; j < robots.size(); ++j) {
        if (j != i && robots[j].claim.front() == r.claim[k]) possible = false;
      }
      const int c = t.corridor_of(r.claim[k]);
      if (c < 0 || safety.holds(static_cast<RobotId>(i), c)) continue;
      const int d = t.step_direction(c, r.claim[k - 1], r.claim[k]);
      if (!safety.compatible(static_cast<RobotId>(i), c, d)) {
        possible = false;
      } else {
        safety.grant(static_cast<RobotId>(i), c, d);
        r.grants.emplace_back(c, d);
      }
    }
    if (!possible) continue;
    // Corridors it has left behind are let go, as the planner does.
    const int now_in = t.corridor_of(r.claim[stop]);
    for (auto it = r.grants.begin(); it != r.grants.end();) {
      bool ahead = it->first == now_in;
      for (std::size_t k = stop; k < r.claim.size() && !ahead; ++k)
        ahead = t.corridor_of(r.claim[k]) == it->first && k == stop + 1;
      if (!ahead) {
        safety.release(static_cast<RobotId>(i), it->first);
        it = r.grants.erase(it);
      } else {
        ++it;
      }
    }
    r.claim.erase(r.claim.begin(), r.claim.begin() + static_cast<std::ptrdiff_t>(stop));
    safety.set_claim(static_cast<RobotId>(i), r.claim);
    if (!safety.completable(static_cast<RobotId>(i))) {
      ++refused;
      continue;
    }
    ++checked;
    EXPECT_TRUE(all_can_finish(t, robots)) << "trial " << trial;
  }
  EXPECT_GT(checked, 200);
  EXPECT_GT(refused, 5);
}

}  // namespace
