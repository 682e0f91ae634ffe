// The PBS planner (mrpp/planners/pbs.hpp, paper Alg. PBSPlanner FindRoutes): hand-worked cases on
// tiny graphs drawn below, the safety step, random mid-run states, and lifelong simulations.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "mrpp/core/error.hpp"
#include "mrpp/io/map_file.hpp"
#include "mrpp/map/default_map.hpp"
#include "mrpp/map/map.hpp"
#include "mrpp/planners/pbs.hpp"
#include "mrpp/planners/registry.hpp"
#include "mrpp/planning/plan_check.hpp"
#include "mrpp/planning/planner.hpp"
#include "mrpp/sim/fleet.hpp"
#include "mrpp/sim/simulator.hpp"
#include "support/scene.hpp"

namespace {

using namespace mrpp::test::scene_names;  // NOLINT(google-build-using-namespace)
using mrpp::map::MapBuilder;
using mrpp::planners::PbsParams;
using mrpp::planners::PbsPlanner;
using mrpp::planners::PbsRule;
using mrpp::planners::PbsSearch;

struct NodeSpec {
  const char* name;
  double x, y;
};

Map build_map(std::initializer_list<NodeSpec> nodes,
              std::initializer_list<std::pair<const char*, const char*>> edges) {
  MapBuilder b("pbs test graph");
  for (const NodeSpec& n : nodes) b.add_node(n.name, n.x, n.y);
  for (const auto& [from, to] : edges) b.add_two_way_edge(from, to);
  return std::move(b).build();
}

/// A planning instance by hand (tests/support/scene.hpp): robots r0, r1, ... at rest on the
/// nodes given.
class Scene : public mrpp::test::Scene {
 public:
  explicit Scene(Map m) : mrpp::test::Scene(std::move(m)) {}

  void add(const std::string& at, const std::string& goal) {
    mrpp::test::Scene::add({fmt::format("r{}", robots().size()), at, goal});
  }
  Names path(const Plan& plan, RobotId id) const { return names(plan.paths[id]); }
};

PbsPlanner make_pbs(int max_attempts = PbsParams{}.max_attempts,
                    PbsSearch search = PbsSearch::kFifo) {
  // Deferral off: these cases test PBS alone (it would not trigger at t = 0 anyway).
  return PbsPlanner(PbsParams{.max_attempts = max_attempts, .search = search},
                    mrpp::planning::DeferralParams{.enabled = false});
}

std::vector<PbsRule> rules(std::initializer_list<std::pair<RobotId, RobotId>> pairs) {
  std::vector<PbsRule> out;
  for (auto [a, b] : pairs) out.push_back({a, b});
  return out;
}

void expect_safe(const Scene& s, const Plan& plan) {
  const auto bad = mrpp::planning::plan_violations(s.ctx(), plan);
  EXPECT_TRUE(bad.empty()) << bad.front();
}

// Head-on in a corridor with a siding:
//
//   A --- B --- C --- D --- E --- F        r0: A -> E
//               |                          r1: F -> S
//               S
//
// Root (no rules): r0 A B C D E and r1 F E D C S share C, D, E: one conflict (r0, r1).
//   attempt 2, {r0<r1}: r1 must avoid A..E; from F its only way is E: no route. 0 conflicts,
//                       1 fail (best so far).
//   attempt 3, {r1<r0}: r0 must avoid F E D C S; from A it cannot pass C: no route. 0 conflicts,
//                       1 fail, later: not better. No conflict left, the queue is empty.
// PBS here is space-only: a route blocks all its nodes for its whole duration, so the siding
// cannot help; one robot waits, and the earliest candidate wins the tie.
TEST(Pbs, HeadOnWithSidingOneRobotWaits) {
  Scene s(build_map(
      {{"A", 0, 0}, {"B", 1, 0}, {"C", 2, 0}, {"D", 3, 0}, {"E", 4, 0}, {"F", 5, 0}, {"S", 2, -1}},
      {{"A", "B"}, {"B", "C"}, {"C", "D"}, {"D", "E"}, {"E", "F"}, {"C", "S"}}));
  s.add("A", "E");
  s.add("F", "S");
  PbsPlanner pbs = make_pbs();
  const Plan plan = pbs.plan(s.ctx());
  EXPECT_EQ(s.path(plan, 0), (Names{"A", "B", "C", "D", "E"}));
  EXPECT_TRUE(plan.paths[1].empty());
  const auto& st = pbs.last_stats();
  EXPECT_EQ(st.attempts, 3);
  EXPECT_EQ(st.best_attempt, 2);
  EXPECT_EQ(st.rules, rules({{0, 1}}));
  EXPECT_EQ(st.conflicts, 0);
  EXPECT_EQ(st.fails, 1);
  EXPECT_EQ(st.unavoidable_fails, 0);
  EXPECT_FALSE(st.solved);
  EXPECT_TRUE(st.made_to_wait.empty());
  expect_safe(s, plan);
}

// A crossroads with a detour, where the name order is the wrong one:
//
//              X
//              |
//   P -------- M -------- Q               r0: P -> Q (short way P M Q, or round by L1 L2)
//   |          |          |               r1: X -> Y (only through M)
//   |          Y          |
//   |                     |
//   L1 ------------------ L2
//
// Root: r0 P M Q and r1 X M Y share M.
//   attempt 2, {r0<r1}: r1 cannot avoid M: 0 conflicts, 1 fail.
//   attempt 3, {r1<r0}: r0 avoids X M Y and goes round: P L1 L2 Q. 0 conflicts, 0 fails: done.
// (PP by name would have made r1 wait.)
Map crossroads() {
  return build_map(
      {{"P", 0, 0},
       {"M", 2, 0},
       {"Q", 4, 0},
       {"X", 2, 1},
       {"Y", 2, -1},
       {"L1", 0, -2},
       {"L2", 4, -2}},
      {{"P", "M"}, {"M", "Q"}, {"X", "M"}, {"M", "Y"}, {"P", "L1"}, {"L1", "L2"}, {"L2", "Q"}});
}

TEST(Pbs, CrossroadsFindsTheOrderThatLetsBothGo) {
  Scene s(crossroads());
  s.add("P", "Q");
  s.add("X", "Y");
  PbsPlanner pbs = make_pbs();
  const Plan plan = pbs.plan(s.ctx());
  EXPECT_EQ(s.path(plan, 0), (Names{"P", "L1", "L2", "Q"}));
  EXPECT_EQ(s.path(plan, 1), (Names{"X", "M", "Y"}));
  const auto& st = pbs.last_stats();
  EXPECT_EQ(st.attempts, 3);
  EXPECT_EQ(st.best_attempt, 3);
  EXPECT_EQ(st.rules, rules({{1, 0}}));
  EXPECT_EQ(st.order, (std::vector<RobotId>{1, 0}));
  EXPECT_TRUE(st.solved);
  expect_safe(s, plan);
}

// max_attempts = 1 tests the root only: the conflict at M stays, and the safety step makes the
// lower-ranked robot (r1, after r0 by name) wait. With 2 attempts the best candidate is
// {r0<r1}, in which r1 has no route at all (a fail, not a robot made to wait).
TEST(Pbs, OneAttemptLeavesAConflictAndTheLowerRobotWaits) {
  Scene s(crossroads());
  s.add("P", "Q");
  s.add("X", "Y");
  PbsPlanner one = make_pbs(1);
  Plan plan = one.plan(s.ctx());
  EXPECT_EQ(s.path(plan, 0), (Names{"P", "M", "Q"}));
  EXPECT_TRUE(plan.paths[1].empty());
  EXPECT_EQ(one.last_stats().attempts, 1);
  EXPECT_EQ(one.last_stats().conflicts, 1);
  EXPECT_TRUE(one.last_stats().rules.empty());
  EXPECT_EQ(one.last_stats().made_to_wait, (std::vector<RobotId>{1}));
  expect_safe(s, plan);

  PbsPlanner two = make_pbs(2);
  plan = two.plan(s.ctx());
  EXPECT_EQ(s.path(plan, 0), (Names{"P", "M", "Q"}));
  EXPECT_TRUE(plan.paths[1].empty());
  EXPECT_EQ(two.last_stats().rules, rules({{0, 1}}));
  EXPECT_EQ(two.last_stats().conflicts, 0);
  EXPECT_EQ(two.last_stats().fails, 1);
  EXPECT_TRUE(two.last_stats().made_to_wait.empty());
}

// The safety step waits robots in rank order, only for robots that keep their routes:
//
//        P         Q                       r0: P -> B   (P A B)
//        |         |                       r1: R -> D   (R A B C D)
//   R -- A -- B -- C -- D                  r2: Q -> D   (Q C D)
//
// With max_attempts = 1 the root has the conflicts (r0, r1) and (r1, r2). r0 keeps its route, r1
// shares A and B with it and waits; r2 then shares nothing with a handed-out route and goes.
TEST(Pbs, SafetyStepStopsOnlyRobotsBelowAKeptRoute) {
  Scene s(build_map(
      {{"R", 0, 0}, {"A", 1, 0}, {"B", 2, 0}, {"C", 3, 0}, {"D", 4, 0}, {"P", 1, 1}, {"Q", 3, 1}},
      {{"R", "A"}, {"A", "B"}, {"B", "C"}, {"C", "D"}, {"P", "A"}, {"Q", "C"}}));
  s.add("P", "B");
  s.add("R", "D");
  s.add("Q", "D");
  PbsPlanner pbs = make_pbs(1);
  const Plan plan = pbs.plan(s.ctx());
  EXPECT_EQ(pbs.last_stats().conflicts, 2);
  EXPECT_EQ(s.path(plan, 0), (Names{"P", "A", "B"}));
  EXPECT_TRUE(plan.paths[1].empty());
  EXPECT_EQ(s.path(plan, 2), (Names{"Q", "C", "D"}));
  EXPECT_EQ(pbs.last_stats().made_to_wait, (std::vector<RobotId>{1}));
  expect_safe(s, plan);
}

// A T-junction where the robot in the stem wants the node the other stands on:
//
//   A --- B --- J --- C --- D              r0: A -> D
//               |                          r1: F -> A (A is held by r0)
//               E
//               |
//               F
//
// r1 has no route even with no rules (its goal is held): an unavoidable fail. The root has no
// conflict and only that fail, so no rule set can do better and the search stops at once.
TEST(Pbs, TJunctionStopsAtOnceWhenOnlyUnavoidableFailsRemain) {
  Scene s(build_map(
      {{"A", 0, 0}, {"B", 1, 0}, {"J", 2, 0}, {"C", 3, 0}, {"D", 4, 0}, {"E", 2, -1}, {"F", 2, -2}},
      {{"A", "B"}, {"B", "J"}, {"J", "C"}, {"C", "D"}, {"J", "E"}, {"E", "F"}}));
  s.add("A", "D");
  s.add("F", "A");
  PbsPlanner pbs = make_pbs();
  const Plan plan = pbs.plan(s.ctx());
  EXPECT_EQ(s.path(plan, 0), (Names{"A", "B", "J", "C", "D"}));
  EXPECT_TRUE(plan.paths[1].empty());
  const auto& st = pbs.last_stats();
  EXPECT_EQ(st.attempts, 1);
  EXPECT_EQ(st.unavoidable_fails, 1);
  EXPECT_TRUE(st.solved);
  EXPECT_TRUE(st.rules.empty());
}

// Three robots through one hub:
//
//   NE  N              r0: N  -> S
//     \ |              r1: W  -> E
//   W - O - E          r2: NE -> SW
//     / |
//   SW  S
//
// Every route needs O: the root has the conflicts (r0,r1), (r0,r2), (r1,r2); (r0,r1) branches.
//   2 {r0<r1}:        r1 fails; r2 still meets r0: 1 conflict (r0,r2), 1 fail
//   3 {r1<r0}:        order r1 r0 r2; r0 fails; (r1,r2): 1 conflict, 1 fail
//   4 {r0<r1, r0<r2}: r1, r2 fail: 0 conflicts, 2 fails  <- best
//   5 {r0<r1, r2<r0}: order r2 r0 r1; r0 and r1 fail: 0 conflicts, 2 fails
//   6 {r1<r0, r1<r2}: r0, r2 fail: 0 conflicts, 2 fails
//   7 {r1<r0, r2<r1}: r1, r0 fail: 0 conflicts, 2 fails; the queue is empty.
TEST(Pbs, ThreeRobotsThroughAHub) {
  Scene s(build_map({{"O", 0, 0},
                     {"N", 0, 1},
                     {"S", 0, -1},
                     {"W", -1, 0},
                     {"E", 1, 0},
                     {"NE", 1, 1},
                     {"SW", -1, -1}},
                    {{"O", "N"}, {"O", "S"}, {"O", "W"}, {"O", "E"}, {"O", "NE"}, {"O", "SW"}}));
  s.add("N", "S");
  s.add("W", "E");
  s.add("NE", "SW");
  // Depth-first (search=lifo) tests {r0<r1, r0<r2} third, right after its parent {r0<r1}, and
  // ends with the same plan after the same 7 rule sets.
  for (auto [search, best_attempt] : {std::pair{PbsSearch::kFifo, 4}, {PbsSearch::kLifo, 3}}) {
    PbsPlanner pbs = make_pbs(PbsParams{}.max_attempts, search);
    const Plan plan = pbs.plan(s.ctx());
    EXPECT_EQ(s.path(plan, 0), (Names{"N", "O", "S"}));
    EXPECT_TRUE(plan.paths[1].empty());
    EXPECT_TRUE(plan.paths[2].empty());
    const auto& st = pbs.last_stats();
    EXPECT_EQ(st.attempts, 7);
    EXPECT_EQ(st.best_attempt, best_attempt);
    EXPECT_EQ(st.rules, rules({{0, 1}, {0, 2}}));
    EXPECT_EQ(st.conflicts, 0);
    EXPECT_EQ(st.fails, 2);
    expect_safe(s, plan);
  }
  // Three attempts stop after {r1<r0}: the best is {r0<r1} with its conflict (r0, r2) left, so
  // r2, ranked below r0, is made to wait.
  PbsPlanner three = make_pbs(3);
  const Plan plan = three.plan(s.ctx());
  EXPECT_EQ(three.last_stats().best_attempt, 2);
  EXPECT_EQ(three.last_stats().conflicts, 1);
  EXPECT_EQ(three.last_stats().made_to_wait, (std::vector<RobotId>{2}));
  EXPECT_EQ(s.path(plan, 0), (Names{"N", "O", "S"}));
  expect_safe(s, plan);
}

TEST(Pbs, CheckerReportsSharedAndHeldNodes) {
  Scene s(crossroads());
  s.add("P", "Q");
  s.add("X", "Y");
  const PlanningContext ctx = s.ctx();
  const Map& m = *ctx.map;
  Plan plan;
  plan.paths = {{m.node_id("P"), m.node_id("M"), m.node_id("Q")},
                {m.node_id("X"), m.node_id("M"), m.node_id("Y")}};
  auto bad = mrpp::planning::plan_violations(ctx, plan);
  ASSERT_EQ(bad.size(), 1u);
  EXPECT_NE(bad[0].find("share node 'M'"), std::string::npos) << bad[0];
  plan.paths = {{m.node_id("P"), m.node_id("M"), m.node_id("X")}, {}};
  bad = mrpp::planning::plan_violations(ctx, plan);
  ASSERT_EQ(bad.size(), 1u);
  EXPECT_NE(bad[0].find("held by robot 'r1'"), std::string::npos) << bad[0];
}

TEST(Pbs, RegistryDeclaresItsParameters) {
  const auto& info = mrpp::planners::planner_info("pbs");
  EXPECT_EQ(info.label, "PBS");
  auto has = [&](const std::string& name) {
    return std::any_of(info.params.begin(), info.params.end(),
                       [&](const auto& p) { return p.name == name; });
  };
  EXPECT_TRUE(has("max_attempts"));
  EXPECT_TRUE(has("search"));
  EXPECT_EQ(mrpp::planners::make_planner("pbs", {{"max_attempts", "3"}})->name(), "pbs");
  EXPECT_THROW(mrpp::planners::make_planner("pbs", {{"max_attempts", "0"}}), mrpp::ConfigError);
  EXPECT_THROW(mrpp::planners::make_planner("pbs", {{"search", "x"}}), mrpp::ConfigError);
}

// Random mid-run states on the default map (robots at distinct nodes, distinct free goals, some
// on an edge): every plan is safe, whatever the budget.
TEST(Pbs, RandomStatesGiveSafePlans) {
  const Map& m = *mrpp::map::default_map();
  const auto perms = mrpp::routing::EdgePermissions::all(m);
  const mrpp::routing::RobotProfile profile;
  std::mt19937 rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    const std::size_t n = 4 + trial % 12;
    std::vector<NodeId> nodes(m.node_count());
    for (NodeId v = 0; v < nodes.size(); ++v) nodes[v] = v;
    std::shuffle(nodes.begin(), nodes.end(), rng);
    std::vector<char> held(m.node_count(), 0);
    std::deque<std::string> names;
    std::vector<RobotView> robots(n);
    for (std::size_t i = 0; i < n; ++i) held[nodes[i]] = 1;
    std::size_t next_goal = n;
    for (std::size_t i = 0; i < n; ++i) {
      RobotView& r = robots[i];
      names.push_back(fmt::format("r{}", i));
      r.id = static_cast<RobotId>(i);
      r.name = &names.back();
      r.profile = &profile;
      r.permissions = &perms;
      r.at = nodes[i];
      r.planned_for_task = i % 2 == 0;
      if (i % 3 == 0) {  // on an edge into `at`
        for (NodeId nb : m.neighbours(r.at)) {
          if (!held[nb] && m.find_edge(nb, r.at)) {
            r.leaving = nb;
            held[nb] = 1;
            break;
          }
        }
      }
      while (held[nodes[next_goal]]) ++next_goal;
      r.goal = i % 7 == 6 ? mrpp::kNoNode : nodes[next_goal++];
    }
    const PlanningContext ctx{&m, 0.0, robots};
    for (PbsSearch search : {PbsSearch::kFifo, PbsSearch::kLifo}) {
      for (int attempts : {1, 4, 16, 64}) {
        PbsPlanner pbs = make_pbs(attempts, search);
        const Plan plan = pbs.plan(ctx);
        const auto bad = mrpp::planning::plan_violations(ctx, plan);
        ASSERT_TRUE(bad.empty()) << "trial " << trial << ", " << attempts
                                 << " attempts: " << bad.front();
        EXPECT_LE(pbs.last_stats().attempts, attempts);
        EXPECT_GE(pbs.last_stats().fails, pbs.last_stats().unavoidable_fails);
      }
    }
  }
}

// Lifelong runs: never a collision, some throughput, and the same seed gives the same trace.
mrpp::sim::SimulationResult run(std::shared_ptr<const Map> m, std::uint64_t seed,
                                std::ostream* trace = nullptr) {
  mrpp::sim::SimulationConfig c;
  c.map = std::move(m);
  c.fleet = mrpp::sim::uniform_fleet(10, 0.8);
  c.planner = "pbs";
  c.duration = 1800.0;
  c.seed = seed;
  c.trace = trace;
  return mrpp::sim::run_simulation(c);
}

std::shared_ptr<const Map> default_map_ptr() {
  return mrpp::map::default_map();
}

std::shared_ptr<const Map> clockhouse() {
  static const auto m = std::make_shared<const Map>(mrpp::io::read_map(
      std::filesystem::path(MRPP_DATA_DIR) / "maps" / "clockhouse_transportation_rowtagged.tmap2"));
  return m;
}

void expect_lifelong_ok(const std::shared_ptr<const Map>& m) {
  for (std::uint64_t seed : {1, 2, 3}) {
    const auto r = run(m, seed);
    EXPECT_EQ(r.metrics.collisions(), 0) << m->name() << " seed " << seed;
    EXPECT_GT(r.metrics.throughput, 0) << m->name() << " seed " << seed;
  }
}

TEST(PbsSimulation, DefaultMapTenRobotsNoCollisions) {
  expect_lifelong_ok(default_map_ptr());
}

TEST(PbsSimulation, ClockHouseTenRobotsNoCollisions) {
  expect_lifelong_ok(clockhouse());
}

TEST(PbsSimulation, SameSeedSameTrace) {
  for (const auto& m : {default_map_ptr(), clockhouse()}) {
    std::ostringstream a, b;
    run(m, 2, &a);
    run(m, 2, &b);
    EXPECT_FALSE(a.str().empty());
    EXPECT_TRUE(a.str() == b.str()) << m->name() << ": traces differ";
  }
}

}  // namespace
