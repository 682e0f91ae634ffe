// Hand-worked cases for the paper's BasePlanner (Section III-A): GetGroups, the five GetPriorities
// heuristics, and the order and routes of the Prioritised Planner (Section III-C) on tiny maps.
// Every expected value below is worked out by hand in the comments, from the paper's algorithms
// and the departures documented in base_planner.hpp.

#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "mrpp/map/polytunnel.hpp"
#include "mrpp/planners/registry.hpp"
#include "mrpp/planning/base_planner.hpp"
#include "mrpp/planning/planner.hpp"
#include "mrpp/routing/permissions.hpp"
#include "mrpp/routing/route_search.hpp"
#include "support/ascii_map.hpp"
#include "support/scene.hpp"

namespace {

using namespace mrpp::test::scene_names;  // NOLINT(google-build-using-namespace)
using mrpp::planning::BasePlanner;
using mrpp::planning::Heuristic;

/// BasePlanner with its protected building blocks made public; no deferral.
class ExposedPlanner : public BasePlanner {
 public:
  ExposedPlanner() : BasePlanner(mrpp::planning::DeferralParams{.enabled = false}) {}
  std::string_view name() const override { return "exposed"; }
  using BasePlanner::allow_routing;
  using BasePlanner::begin_instance;
  using BasePlanner::distance_to_goal;
  using BasePlanner::get_groups;
  using BasePlanner::get_priorities;
  using BasePlanner::held_by_others;
  using BasePlanner::route_for_active;

 protected:
  void plan_core(const PlanningContext&, mrpp::planning::Plan&) override {}
};

/// A fleet of robot views over (a copy of) one map: a scene (tests/support/scene.hpp) with the
/// calls these tests make.
class Fleet : public mrpp::test::Scene {
 public:
  explicit Fleet(const mrpp::map::Map& m) : mrpp::test::Scene(mrpp::map::Map(m)) {}

  /// Adds a robot at rest at `at` with goal `goal` ("" for none); returns its view to adjust
  /// (valid until the next add).
  RobotView& add(const std::string& name, const std::string& at, const std::string& goal,
                 double speed = 1.0) {
    return robot(Scene::add({.name = name, .at = at, .goal = goal, .speed = speed}));
  }
  NodeId node(const std::string& n) const { return id(n); }
  RobotView& view(RobotId r) { return robot(r); }
  PlanningContext context(double t = 100.0) {
    for (RobotId r = 0; r < robots().size(); ++r) robot(r).idle_since = t;
    return ctx(t);
  }
  Names names(const std::vector<RobotId>& ids) const {
    Names out;
    for (RobotId r : ids) out.push_back(robot_name(r));
    return out;
  }
  Names path(const std::vector<NodeId>& p) const { return Scene::names(p); }
};

// ---- GetGroups ----------------------------------------------------------------------------------

//   a----b----c----d----e
const char* const kLine = "a----b----c----d----e\n";

TEST(BasePlannerGroups, NewActiveActiveInactive) {
  const auto m = mrpp::test::ascii_map("line", kLine);
  Fleet f(m);
  f.add("no_goal", "a", "");                            // no goal: inactive
  f.add("at_goal", "b", "b");                           // at rest on its goal: inactive
  f.add("fresh", "c", "e");                             // goal, no path yet for it: new active
  f.add("driving", "d", "a").planned_for_task = true;   // goal and a path for it: active
  RobotView& last_edge = f.add("last_edge", "e", "e");  // on d->e towards its goal e: active
  last_edge.leaving = f.node("d");
  last_edge.remaining_length = 2.0;
  last_edge.planned_for_task = true;
  RobotView& moving_new = f.add("moving_new", "c", "a");  // moving, never planned: new active
  moving_new.leaving = f.node("b");
  ExposedPlanner p;
  const auto ctx = f.context();
  p.begin_instance(ctx);
  const auto g = p.get_groups(ctx);
  EXPECT_EQ(f.names(g.new_active), (Names{"fresh", "moving_new"}));
  EXPECT_EQ(f.names(g.active), (Names{"driving", "last_edge"}));
  EXPECT_EQ(f.names(g.inactive), (Names{"no_goal", "at_goal"}));
}

TEST(BasePlannerGroups, AllowRouting) {
  // Algorithm 3: no goal, or already there: no routing.
  const auto m = mrpp::test::ascii_map("line", kLine);
  Fleet f(m);
  f.add("none", "a", "");
  f.add("there", "b", "b");
  f.add("go", "c", "e");
  ExposedPlanner p;
  const auto ctx = f.context();
  p.begin_instance(ctx);
  EXPECT_FALSE(p.allow_routing(ctx.robots[0]));
  EXPECT_FALSE(p.allow_routing(ctx.robots[1]));
  EXPECT_TRUE(p.allow_routing(ctx.robots[2]));
}

TEST(BasePlannerRouteForActive, SkippingUnreachableGoalsNeverLosesARoute) {
  // route_for_active skips the search when the robot's goal lies in no piece of free space next
  // to it. Crowded small farms (dead-end rows: many goals cut off) must give exactly what a plain
  // search over the same filtered map gives, route or none, and the same length.
  mrpp::map::PolytunnelParams pp;
  pp.tunnels = 2;
  pp.rows_per_tunnel = 4;
  pp.nodes_per_row = 6;
  const auto m = mrpp::map::generate_polytunnel(pp);
  int compared = 0, unreachable = 0;
  for (unsigned seed = 1; seed <= 40; ++seed) {
    std::mt19937 rng(seed);
    std::vector<NodeId> nodes(m.node_count());
    for (NodeId v = 0; v < nodes.size(); ++v) nodes[v] = v;
    std::shuffle(nodes.begin(), nodes.end(), rng);
    Fleet f(m);
    const std::size_t robots = 12;
    for (std::size_t i = 0; i < robots; ++i) {
      RobotView& r = f.add(std::string("r").append(std::to_string(i)), m.node(nodes[i]).name,
                           m.node(nodes[robots + i]).name);
      if (i % 3 == 0) {  // on an edge from a neighbour nobody holds
        for (NodeId nb : m.neighbours(r.at)) {
          if (std::find(nodes.begin(), nodes.begin() + 2 * robots, nb) !=
              nodes.begin() + 2 * robots)
            continue;
          if (!m.find_edge(nb, r.at)) continue;
          r.leaving = nb;
          break;
        }
      }
    }
    ExposedPlanner p;
    const auto ctx = f.context();
    p.begin_instance(ctx);
    mrpp::routing::RouteSearch plain(m);
    for (const RobotView& r : ctx.robots) {
      const auto& blocked = p.held_by_others(r.id);
      mrpp::routing::SearchOptions so;
      so.permissions = r.permissions;
      so.blocked = &blocked;
      const auto want = plain.shortest(r.at, r.goal, so);
      const auto got = p.route_for_active(r, &p.held_by_others(r.id));
      ASSERT_EQ(got.has_value(), want.has_value()) << "seed " << seed << " robot " << r.id;
      ++compared;
      if (!want) {
        ++unreachable;
        continue;
      }
      EXPECT_NEAR(got->length, want->length, 1e-9);
    }
  }
  EXPECT_EQ(compared, 40 * 12);
  EXPECT_GT(unreachable, 20);  // the sample must exercise the skip, not only open farms
}

/// Routes every robot on its plain filtered map and checks each answer against a fresh search on
/// the same map: reused routes must be exactly as short, and "none" exactly when there is none.
class CheckingPlanner : public BasePlanner {
 public:
  CheckingPlanner() : BasePlanner(mrpp::planning::DeferralParams{.enabled = false}) {}
  std::string_view name() const override { return "checking"; }
  int compared = 0, mismatched = 0;

 protected:
  void plan_core(const PlanningContext& ctx, mrpp::planning::Plan& plan) override {
    if (!fresh_) fresh_.emplace(*ctx.map);
    for (const RobotView& r : ctx.robots) {
      if (!allow_routing(r)) continue;
      const auto got = route_for_active(r, &held_by_others(r.id));
      mrpp::routing::SearchOptions so;
      so.permissions = r.permissions;
      so.blocked = &held_by_others(r.id);
      const auto want = fresh_->shortest(r.at, r.goal, so);
      ++compared;
      if (got.has_value() != want.has_value() ||
          (got && std::abs(got->length - want->length) > 1e-9))
        ++mismatched;
      if (got) plan.paths[r.id] = got->nodes;
    }
  }

 private:
  std::optional<mrpp::routing::RouteSearch> fresh_;
};

TEST(BasePlannerRouteForActive, ReusedFilteredRoutesAreAsShortAsAFreshSearch) {
  // A crowded small farm: robots step along their routes one edge at a time (half way along an
  // edge, then on its end node), never into a held node, and get a new random goal on arrival.
  mrpp::map::PolytunnelParams pp;
  pp.tunnels = 2;
  pp.rows_per_tunnel = 4;
  pp.nodes_per_row = 8;
  const auto m = mrpp::map::generate_polytunnel(pp);
  std::mt19937 rng(5);
  std::vector<NodeId> nodes(m.node_count());
  for (NodeId v = 0; v < nodes.size(); ++v) nodes[v] = v;
  std::shuffle(nodes.begin(), nodes.end(), rng);
  Fleet f(m);
  const std::size_t robots = 14;
  for (std::size_t i = 0; i < robots; ++i)
    f.add(std::string("r").append(std::to_string(i)), m.node(nodes[i]).name,
          m.node(nodes[robots + i]).name);
  CheckingPlanner p;
  auto held = [&](NodeId v, RobotId self) {
    const auto ctx = f.context();
    for (const RobotView& o : ctx.robots) {
      if (o.id != self && (o.at == v || o.leaving == v)) return true;
    }
    return false;
  };
  for (int step = 0; step < 400; ++step) {
    auto ctx = f.context(100.0 + step);
    const auto plan = p.plan(ctx);
    RobotView& r = f.view(static_cast<RobotId>(step % robots));  // one robot moves
    if (r.leaving != kNoNode) {                                  // arrives
      r.leaving = kNoNode;
      r.remaining_length = 0.0;
      if (r.at == r.goal) r.goal = nodes[rng() % nodes.size()];
    } else if (plan.paths[r.id].size() >= 2 && !held(plan.paths[r.id][1], r.id)) {
      r.leaving = r.at;
      r.at = plan.paths[r.id][1];
      r.remaining_length = 1.0;
      r.planned_for_task = true;
    }
    if (r.goal == r.at && r.leaving == kNoNode) r.goal = nodes[rng() % nodes.size()];
  }
  EXPECT_GT(p.compared, 2000);
  EXPECT_EQ(p.mismatched, 0);
  EXPECT_GT(p.reused_filtered_routes(), 200u);  // the reuse really ran
}

// ---- GetPriorities ------------------------------------------------------------------------------

// Columns are metres, lines 2 m apart:
//   a(0,0) -5- b(5,0) -5- c(10,0) -5- d(15,0) -5- e(20,0)
//                         c -4- f(10,-4) -4- g(10,-8)
// a-b and b-c allow 2 m/s, every other edge 1 m/s.
const char* const kTee = R"(a----b----c----d----e
          |
          f
          |
          g
)";

struct TeeFixture {
  mrpp::map::Map map = [] {
    mrpp::test::AsciiMapOptions o;
    mrpp::map::EdgeSpec fast;
    fast.max_speed = 2.0;
    o.specs[mrpp::test::pair_key("a", "b")] = fast;
    o.specs[mrpp::test::pair_key("b", "c")] = fast;
    return mrpp::test::ascii_map("tee", kTee, o);
  }();
  Fleet fleet{map};
  std::vector<std::vector<NodeId>> routes;

  // Three robots, ids not in name order:
  //  id 0 carol: at a, goal e, 2 m/s, task since t=5;  route a b c d e
  //  id 1 alice: at g, goal a, 0.5 m/s, task since t=30; route g f c b a
  //  id 2 bob:   on e->d (2 m left, 2 s), goal c, 1 m/s, task since t=12; route d c
  TeeFixture() {
    fleet.add("carol", "a", "e", 2.0).task_start_time = 5.0;
    fleet.add("alice", "g", "a", 0.5).task_start_time = 30.0;
    RobotView& bob = fleet.add("bob", "d", "c", 1.0);
    bob.task_start_time = 12.0;
    bob.leaving = fleet.node("e");
    bob.remaining_length = 2.0;
    bob.remaining_time = 2.0;
    auto route = [&](std::initializer_list<const char*> ns) {
      std::vector<NodeId> r;
      for (const char* n : ns) r.push_back(fleet.node(n));
      return r;
    };
    routes = {route({"a", "b", "c", "d", "e"}), route({"g", "f", "c", "b", "a"}),
              route({"d", "c"})};
  }
};

Names priorities(TeeFixture& fx, Heuristic h, const char* target = nullptr) {
  ExposedPlanner p;
  const auto ctx = fx.fleet.context();
  p.begin_instance(ctx);
  const std::vector<RobotId> all = {0, 1, 2};
  return fx.fleet.names(
      p.get_priorities(all, h, &fx.routes, target ? fx.fleet.node(target) : kNoNode));
}

TEST(BasePlannerPriorities, Name) {
  // (i) first alphabetically: alice, bob, carol (whatever their ids).
  TeeFixture fx;
  EXPECT_EQ(priorities(fx, Heuristic::kName), (Names{"alice", "bob", "carol"}));
}

TEST(BasePlannerPriorities, TaskStartTime) {
  // (ii) longest on task first: carol (t=5), bob (t=12), alice (t=30).
  TeeFixture fx;
  EXPECT_EQ(priorities(fx, Heuristic::kTaskStartTime), (Names{"carol", "bob", "alice"}));
}

TEST(BasePlannerPriorities, TaskStartTimeTiesGoByName) {
  TeeFixture fx;
  ExposedPlanner p;
  auto ctx = fx.fleet.context();
  std::vector<RobotView> same(ctx.robots.begin(), ctx.robots.end());
  for (RobotView& v : same) v.task_start_time = 7.0;
  const PlanningContext tied{ctx.map, ctx.time, same};
  p.begin_instance(tied);
  const std::vector<RobotId> all = {0, 1, 2};
  EXPECT_EQ(fx.fleet.names(p.get_priorities(all, Heuristic::kTaskStartTime)),
            (Names{"alice", "bob", "carol"}));
}

TEST(BasePlannerPriorities, ClosestFirst) {
  // (iii) closest to its goal on the empty map, plus what is left of the current edge:
  //  carol a->e: 5+5+5+5 = 20;  alice g->a: 4+4+5+5 = 18;  bob d->c: 5, + 2 left on e->d = 7.
  TeeFixture fx;
  EXPECT_EQ(priorities(fx, Heuristic::kClosestFirst), (Names{"bob", "alice", "carol"}));
  ExposedPlanner p;
  const auto ctx = fx.fleet.context();
  p.begin_instance(ctx);
  EXPECT_DOUBLE_EQ(p.distance_to_goal(ctx.robots[0]), 20.0);
  EXPECT_DOUBLE_EQ(p.distance_to_goal(ctx.robots[1]), 18.0);
  EXPECT_DOUBLE_EQ(p.distance_to_goal(ctx.robots[2]), 7.0);
}

TEST(BasePlannerPriorities, DistanceToNode) {
  // (iv) closest to the contended node c along its route, plus what is left of its edge:
  //  carol a-b-c: 10;  alice g-f-c: 8;  bob d-c: 5 + 2 = 7.
  TeeFixture fx;
  EXPECT_EQ(priorities(fx, Heuristic::kDistanceToNode, "c"), (Names{"bob", "alice", "carol"}));
  // Node f is only on alice's route: the others score infinity and follow by name.
  EXPECT_EQ(priorities(fx, Heuristic::kDistanceToNode, "f"), (Names{"alice", "bob", "carol"}));
}

TEST(BasePlannerPriorities, TimeToNode) {
  // (v) earliest arrival at c, each edge at min(robot speed, edge limit):
  //  carol (2 m/s) a-b-c at 2 m/s: 2.5 + 2.5 = 5 s;
  //  alice (0.5 m/s) g-f-c: 8 + 8 = 16 s;
  //  bob (1 m/s) d-c: 5 s, + 2 s left on e->d = 7 s.
  // Unlike distance (iv), speed puts fast carol first.
  TeeFixture fx;
  EXPECT_EQ(priorities(fx, Heuristic::kTimeToNode, "c"), (Names{"carol", "bob", "alice"}));
}

TEST(BasePlannerPriorities, TimeToNodeUsesEdgeLimits) {
  // The same with a-b and b-c at the default 1 m/s: carol needs 10 s and falls behind bob (7 s).
  const auto slow = mrpp::test::ascii_map("tee", kTee);
  Fleet fleet(slow);
  fleet.add("carol", "a", "e", 2.0);
  fleet.add("alice", "g", "a", 0.5);
  RobotView& bob = fleet.add("bob", "d", "c", 1.0);
  bob.leaving = fleet.node("e");
  bob.remaining_length = 2.0;
  bob.remaining_time = 2.0;
  std::vector<std::vector<NodeId>> routes;
  for (const Names& r :
       {Names{"a", "b", "c", "d", "e"}, Names{"g", "f", "c", "b", "a"}, Names{"d", "c"}}) {
    routes.emplace_back();
    for (const auto& n : r) routes.back().push_back(fleet.node(n));
  }
  ExposedPlanner p;
  const auto ctx = fleet.context();
  p.begin_instance(ctx);
  const std::vector<RobotId> all = {0, 1, 2};
  EXPECT_EQ(fleet.names(p.get_priorities(all, Heuristic::kTimeToNode, &routes, fleet.node("c"))),
            (Names{"bob", "carol", "alice"}));
}

// ---- Prioritised Planner ------------------------------------------------------------------------

// Columns are metres, lines 2 m apart:
//        p                  p(6,0)
//        |                  p-b 4
//  a-----b-----c            a(0,-4) b(6,-4) c(12,-4): a-b 6, b-c 6
//  |           |            a-d 4, c-e 4
//  d           e
//  |           |            d-f 4, e-h 4
//  f-----g-----h            f(0,-12) g(6,-12) h(12,-12): f-g 6, g-h 6
// The top a-b-c is the short way across; f-g-h below is the detour.
const char* const kCorridor = R"(      p
      |
a-----b-----c
|           |
d           e
|           |
f-----g-----h
)";

// zed stands on the spur p and wants c:  p b c, 4 + 6 = 10 m.
// amy stands on a and wants e:  a b c e, 6 + 6 + 4 = 16 m (the detour a d f g h e is 24 m).
// Both need b and c. Algorithm PrioritisedPlanner: in priority order, each robot is routed
// avoiding B = nodes held by the others ∪ every node of the routes of the robots before it.
//  - amy first: B = {p}; amy gets a b c e. zed: B = {a} ∪ {a, b, c, e}; from p the only way
//    is b: no route, zed waits (empty path).
//  - zed first: B = {a}; zed gets p b c. amy: B = {p} ∪ {p, b, c}; she detours a d f g h e.
struct CorridorRun {
  mrpp::map::Map map = mrpp::test::ascii_map("corridor", kCorridor);
  Fleet fleet{map};
  CorridorRun(double zed_task_t, double amy_task_t) {
    fleet.add("zed", "p", "c").task_start_time = zed_task_t;
    fleet.add("amy", "a", "e").task_start_time = amy_task_t;
  }
  std::map<std::string, Names> plan(const std::string& planner) {
    auto p = mrpp::planners::make_planner(planner, {{"deferral", "false"}});
    const auto ctx = fleet.context();
    const auto result = p->plan(ctx);
    EXPECT_EQ(result.paths.size(), 2u);
    return {{"zed", fleet.path(result.paths.at(0))}, {"amy", fleet.path(result.paths.at(1))}};
  }
};

const Names kAmyAcross = {"a", "b", "c", "e"};
const Names kAmyDetour = {"a", "d", "f", "g", "h", "e"};
const Names kZedAcross = {"p", "b", "c"};

TEST(PrioritisedPlanner, NameOrder) {
  // pp-name: amy before zed.
  CorridorRun run(0.0, 0.0);
  const auto paths = run.plan("pp-name");
  EXPECT_EQ(paths.at("amy"), kAmyAcross);
  EXPECT_EQ(paths.at("zed"), Names{});
}

TEST(PrioritisedPlanner, ShortestRouteOrder) {
  // pp-shortest-route: zed (10 m) before amy (16 m).
  CorridorRun run(0.0, 0.0);
  const auto paths = run.plan("pp-shortest-route");
  EXPECT_EQ(paths.at("zed"), kZedAcross);
  EXPECT_EQ(paths.at("amy"), kAmyDetour);
}

TEST(PrioritisedPlanner, TaskStartOrder) {
  // pp-task-start: the robot on its task longest goes first.
  {
    CorridorRun run(/*zed*/ 2.0, /*amy*/ 7.0);  // zed first
    const auto paths = run.plan("pp-task-start");
    EXPECT_EQ(paths.at("zed"), kZedAcross);
    EXPECT_EQ(paths.at("amy"), kAmyDetour);
  }
  {
    CorridorRun run(/*zed*/ 7.0, /*amy*/ 2.0);  // amy first
    const auto paths = run.plan("pp-task-start");
    EXPECT_EQ(paths.at("amy"), kAmyAcross);
    EXPECT_EQ(paths.at("zed"), Names{});
  }
}

TEST(PrioritisedPlanner, ARobotAtRestBlocksTheDetour) {
  // As ShortestRouteOrder, plus idle robot "ida" (no goal) standing on g: its node is held, so
  // after zed takes p b c amy has no way at all and waits; ida is given nothing.
  CorridorRun run(0.0, 0.0);
  run.fleet.add("ida", "g", "");
  auto p = mrpp::planners::make_planner("pp-shortest-route", {{"deferral", "false"}});
  const auto ctx = run.fleet.context();
  const auto result = p->plan(ctx);
  ASSERT_EQ(result.paths.size(), 3u);
  EXPECT_EQ(run.fleet.path(result.paths[0]), kZedAcross);
  EXPECT_EQ(run.fleet.path(result.paths[1]), Names{});
  EXPECT_EQ(run.fleet.path(result.paths[2]), Names{});
}

TEST(PrioritisedPlanner, AMovingRobotIsRoutedFromTheEndOfItsEdge) {
  // amy is on a->b (so holds a and b) when planned; pp-name puts her first: her route starts at b
  // and goes b c e. zed, on p, finds b held and waits.
  CorridorRun run(0.0, 0.0);
  auto ctx0 = run.fleet.context();
  std::vector<RobotView> views(ctx0.robots.begin(), ctx0.robots.end());
  views[1].leaving = run.fleet.node("a");
  views[1].at = run.fleet.node("b");
  views[1].remaining_length = 3.0;
  views[1].remaining_time = 3.0;
  views[1].planned_for_task = true;
  const PlanningContext ctx{ctx0.map, ctx0.time, views};
  auto p = mrpp::planners::make_planner("pp-name", {{"deferral", "false"}});
  const auto result = p->plan(ctx);
  EXPECT_EQ(run.fleet.path(result.paths[1]), (Names{"b", "c", "e"}));
  EXPECT_EQ(run.fleet.path(result.paths[0]), Names{});
}

}  // namespace
