// The row-mouth hold (src/planning/row_mouth_hold.cpp, option hold_row_mouth): a robot may not
// enter a dead-end row while a robot inside must still come out past it. Each case is drawn as a
// small ASCII map and worked by hand; the trap cases are run with the hold off as well, to show
// they are traps without it. The Fragment Planner (space-time) is the planner under test: it is
// the one the hold was made for.
//
// Distances: 5 m per headland column step (h0---h1), 4 m per row step (two lines); speed 1 m/s.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "mrpp/planners/fragment.hpp"
#include "mrpp/planning/deferral.hpp"
#include "mrpp/planning/plan_check.hpp"
#include "support/scene.hpp"

namespace {

using namespace mrpp::test::scene_names;  // NOLINT(google-build-using-namespace)
using mrpp::planners::FragmentMetric;
using mrpp::planners::FragmentOptions;
using mrpp::planners::FragmentPlanner;

// A single-track headland h0..h4 with a dead-end row d1..d4 off h2.
const char* const kRow = R"(
h0---h1---h2---h3---h4
          |
          d1
          |
          d2
          |
          d3
          |
          d4
)";

/// Robots at rest on a hand-drawn map (a Scene, tests/support/scene.hpp), each with a list of
/// goals it is given one after the other; `step()` plans one instance and moves every robot one
/// node along its path (all edges of the maps below are driven in one step of 5 s).
class Farm : public mrpp::test::Scene {
 public:
  using Scene::Scene;

  RobotId add(const std::string& name, const std::string& at, const Names& goals) {
    const RobotId r = Scene::add({.name = name, .at = at, .speed = 1.0});
    std::vector<NodeId> g;
    for (const std::string& n : goals) g.push_back(id(n));
    goals_.push_back(g);
    done_at_.push_back({});
    next_goal(r);
    return r;
  }

  PlanningContext ctx() const { return Scene::ctx(time_); }
  /// r has stood still since t (s).
  void idle_since(RobotId r, double t) { robot(r).idle_since = t; }
  void set_time(double t) { time_ = t; }
  /// When each of r's tasks was completed (s).
  const std::vector<double>& done_at(RobotId r) const { return done_at_[r]; }

  /// One instance: plan, check the plan is safe, move, hand out the next goals.
  Plan step(FragmentPlanner& fp) {
    const PlanningContext c = ctx();
    Plan plan = fp.plan(c);
    const auto bad = mrpp::planning::plan_violations(c, plan);
    EXPECT_TRUE(bad.empty()) << bad.front();
    time_ += 5.0;
    for (RobotId k = 0; k < robots().size(); ++k) {
      RobotView& r = robot(k);
      const std::vector<NodeId>& p = plan.paths[r.id];
      if (p.size() >= 2) {
        r.at = p[1];
        r.planned_for_task = true;
        r.idle_since = time_;
      }
      if (r.goal != kNoNode && r.at == r.goal) {
        done_at_[r.id].push_back(time_);
        next_goal(r.id);
      }
    }
    return plan;
  }

 private:
  void next_goal(RobotId r) {
    RobotView& v = robot(r);
    const std::size_t k = done_at_[r].size();
    v.goal = k < goals_[r].size() ? goals_[r][k] : kNoNode;
    v.task_start_time = time_;
    v.planned_for_task = false;
    v.idle_since = time_;
  }

  std::vector<std::vector<NodeId>> goals_;
  std::vector<std::vector<double>> done_at_;
  double time_ = 0.0;
};

DeferralParams with_hold(bool on) {
  DeferralParams p = mrpp::planning::registry_deferral_defaults();
  p.hold_row_mouth = on;
  return p;
}

std::unique_ptr<FragmentPlanner> space_time(bool hold) {
  FragmentOptions o;
  o.metric = FragmentMetric::kTime;
  return std::make_unique<FragmentPlanner>("fragment-space-time", o, with_hold(hold));
}

// The trap's robots on kRow (below): A at d3 must come out to h0, B at h3 is given d2.
struct Trap : Farm {
  Trap() : Farm(kRow) {}
  const RobotId a = add("A", "d3", {"h0"});
  const RobotId b = add("B", "h3", {"d2"});
};

// The trap. A at d3 must come out to h0 (way d3 d2 d1 h2 h1 h0); B at h3 is given d2, in A's row.
// FP space-time gives each shared node to whoever arrives first: A reaches d2 in 4 s and d1 in
// 8 s (B: 13 s, 9 s), B reaches h2 in 5 s (A: 12 s). Without the hold both drive (A to d1, B to
// h2) and then stand nose to nose: A needs h2, B needs d1. With the hold, B's way enters the row
// A must leave, so B waits short of A's way: at h3 (h2, the mouth, is on A's way). It is given
// no path, and A, uncontested, is given its whole way out.
TEST(RowMouthHold, NewcomerWaitsShortOfTheWayOut) {
  for (const bool hold : {false, true}) {
    SCOPED_TRACE(hold ? "hold on" : "hold off");
    Trap f;
    auto fp = space_time(hold);
    const Plan p = f.step(*fp);
    if (hold) {
      EXPECT_LT(p.paths[f.b].size(), 2u) << "B must not move towards the mouth";
      EXPECT_EQ(f.names(p.paths[f.a]), (Names{"d3", "d2", "d1", "h2", "h1", "h0"}));
    } else {
      EXPECT_EQ(f.names(p.paths[f.b]), (Names{"h3", "h2"}));  // the trap: B takes the mouth
      EXPECT_EQ(f.names(p.paths[f.a]), (Names{"d3", "d2", "d1"}));
    }
  }
}

// The same, run until both are done. With the hold A comes out in its free-run time (5 moves:
// done at 25 s) and B goes in behind it; nobody is ever deadlocked. Without it A is stuck at d1
// behind B at h2 until spatial deferral sends one of them aside (a wait-for cycle, confirmed
// after 5 s): A's task takes longer and a deadlock is reported.
TEST(RowMouthHold, RobotInsideComesOutFirst) {
  for (const bool hold : {false, true}) {
    SCOPED_TRACE(hold ? "hold on" : "hold off");
    Trap f;
    auto fp = space_time(hold);
    int deadlocks = 0;
    for (int k = 0; k < 40; ++k) deadlocks += static_cast<int>(f.step(*fp).deadlocks.size());
    ASSERT_EQ(f.done_at(f.a).size(), 1u);
    ASSERT_EQ(f.done_at(f.b).size(), 1u);
    if (hold) {
      EXPECT_EQ(f.done_at(f.a)[0], 25.0);
      EXPECT_EQ(deadlocks, 0);
    } else {
      EXPECT_GT(f.done_at(f.a)[0], 25.0);
      EXPECT_GT(deadlocks, 0);
    }
  }
}

// A robot inside that has stood still for stall_timeout_s (60 s) itself holds nobody: it is not
// coming out soon, and newcomers held for it would only jam the headland (the deadlock rules deal
// with it). A at d3 has stood still since 0 s behind C, parked at h1 on its way out; at 100 s B
// at h3, given d2, takes the mouth as it would without the hold (with A fresh, it would wait).
TEST(RowMouthHold, StalledRobotInsideHoldsNobody) {
  for (const double a_idle_since : {100.0, 0.0}) {
    SCOPED_TRACE(a_idle_since);
    Farm f(kRow);
    const RobotId a = f.add("A", "d3", {"h0"});
    f.add("C", "h1", {});
    const RobotId b = f.add("B", "h3", {"d2"});
    f.set_time(100.0);
    f.idle_since(a, a_idle_since);
    f.idle_since(b, 100.0);
    auto fp = space_time(true);
    const Plan p = f.step(*fp);
    if (a_idle_since == 0.0) {
      ASSERT_GE(p.paths[b].size(), 2u);
      EXPECT_EQ(f.name(p.paths[b][1]), "h2");
    } else {
      EXPECT_LT(p.paths[b].size(), 2u);
    }
  }
}

// Waiting short of the way, not in place: B comes from the far side (h4 to d1); A at d2 goes out
// to h0. B's way h4 h3 h2 d1 meets A's way (d2 d1 h2 h1 h0) first at h2, so B may drive to h3 and
// no further while A is inside.
TEST(RowMouthHold, WaitsAtTheLastNodeOffTheWay) {
  Farm f(kRow);
  const RobotId a = f.add("A", "d3", {"h0"});
  const RobotId b = f.add("B", "h4", {"d1"});
  auto fp = space_time(true);
  const Plan p = f.step(*fp);
  EXPECT_EQ(f.names(p.paths[b]), (Names{"h4", "h3"}));
  f.step(*fp);
  EXPECT_EQ(f.name(f.robot(b).at), "h3");
  EXPECT_EQ(f.name(f.robot(a).at), "d1");
  const Plan q = f.step(*fp);
  EXPECT_LT(q.paths[b].size(), 2u);  // A is at d1: still inside, B still waits at h3
}

// A newcomer already on the way out is sent aside, off it. A at d2 goes out to h0 through h2;
// B stands at h2 (the mouth) and wants d3. Holding B where it stands would block A; B is sent to
// the nearest node off A's way and off every goal: h3 (h1, h0 are on A's way).
TEST(RowMouthHold, NewcomerOnTheWayOutIsSentAside) {
  Farm f(kRow);
  f.add("A", "d2", {"h0"});
  const RobotId b = f.add("B", "h2", {"d3"});
  auto fp = space_time(true);
  const Plan p = f.step(*fp);
  ASSERT_EQ(p.deferrals.size(), 1u);
  EXPECT_EQ(p.deferrals[0].first, b);
  EXPECT_EQ(f.name(p.deferrals[0].second), "h3");
  EXPECT_EQ(f.names(p.paths[b]), (Names{"h2", "h3"}));
}

// Two rows, each robot going to the other's row: A in row r (r1 r2 off h1) wants s2, B in row s
// (s1 s2 off h3) wants r2. Each is inside a row it must leave and each would enter the other's:
// holding both would be a deadlock of the hold's own making. Zones are taken oldest task first
// and an active zone's owner is never held: A (task given first, now at r1) keeps its zone; B,
// standing on A's way (on A's goal s2), is sent aside off it, to h4 (s1, h3, h2 are on A's
// way). Run on, both tasks are done.
TEST(RowMouthHold, NeverHoldsTwoRobotsForEachOther) {
  const char* const two_rows = R"(
h0---h1---h2---h3---h4
     |         |
     r1        s1
     |         |
     r2        s2
)";
  Farm f(two_rows);
  const RobotId a = f.add("A", "r2", {"s2"});
  f.step(*space_time(true));  // A drives to r1; its task is now the older
  const RobotId b = f.add("B", "s2", {"r2"});
  auto fp = space_time(true);
  const Plan p = f.step(*fp);
  ASSERT_EQ(p.deferrals.size(), 1u);
  EXPECT_EQ(p.deferrals[0].first, b);
  EXPECT_EQ(f.name(p.deferrals[0].second), "h4");
  for (int k = 0; k < 40; ++k) f.step(*fp);
  EXPECT_EQ(f.done_at(a).size(), 1u);
  EXPECT_EQ(f.done_at(b).size(), 1u);
}

// Through rows are not dead ends: with hold_row_mouth alone, a robot inside a through row holds
// nobody (it could leave by the other end); hold_single_track extends the hold to them. A at t3
// goes out at the top to h2 (t3 t2 t1 h1 h2, 17 m; round the bottom 25 m); B at h0 is given t1,
// entering the same row from the top. Without the extension B takes h1 (it arrives in 5 s, A in
// 12 s) and meets A head-on; with it, h1 is on A's way and B waits at h0.
TEST(RowMouthHold, ThroughRowsNeedTheSingleTrackOption) {
  const char* const ladder = R"(
h0---h1---h2
|    |    |
a1   t1   b1
|    |    |
a2   t2   b2
|    |    |
a3   t3   b3
|    |    |
g0---g1---g2
)";
  for (const bool single_track : {false, true}) {
    SCOPED_TRACE(single_track ? "hold_single_track on" : "hold_row_mouth only");
    Farm f(ladder);
    f.add("A", "t3", {"h2"});
    const RobotId b = f.add("B", "h0", {"t1"});
    FragmentOptions o;
    o.metric = FragmentMetric::kTime;
    DeferralParams d = with_hold(true);
    d.hold_single_track = single_track;
    FragmentPlanner fp("fragment-space-time", o, d);
    const Plan p = f.step(fp);
    if (single_track) {
      EXPECT_LT(p.paths[b].size(), 2u);
    } else {
      EXPECT_EQ(f.names(p.paths[b]), (Names{"h0", "h1"}));
    }
  }
}

}  // namespace
