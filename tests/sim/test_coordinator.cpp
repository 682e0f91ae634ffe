// The step API (mrpp::sim::Coordinator): positions, goals and planning instances driven by hand,
// its checks of bad robots, nodes, edges, goals and positions, and the plans it returns.

#include "mrpp/sim/coordinator.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "mrpp/core/error.hpp"
#include "support/ascii_map.hpp"

namespace {

using mrpp::ConfigError;
using mrpp::NodeId;
using mrpp::RobotId;
using mrpp::UnknownNameError;
using mrpp::sim::Coordinator;
using mrpp::sim::RobotSpec;

// A corridor a1..a4 with a side row b2-b3 that only narrow robots fit (0.5 m envelope).
std::shared_ptr<const mrpp::map::Map> corridor() {
  mrpp::test::AsciiMapOptions o;
  mrpp::map::EdgeSpec narrow;
  narrow.envelope_width = 0.5;
  o.specs[mrpp::test::pair_key("a2", "b2")] = narrow;
  o.specs[mrpp::test::pair_key("b2", "b3")] = narrow;
  o.specs[mrpp::test::pair_key("b3", "a3")] = narrow;
  return std::make_shared<const mrpp::map::Map>(mrpp::test::ascii_map("corridor", R"(
a1---a2---a3---a4
     |    |
     b2---b3
)",
                                                                      o));
}

RobotSpec robot(std::string name, double width = 0.0, std::string start = {}) {
  RobotSpec r;
  r.name = std::move(name);
  r.profile.width = width;
  r.start = std::move(start);
  return r;
}

template <typename E, typename F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  ADD_FAILURE() << "no exception of the expected type";
  return {};
}

class CoordinatorTest : public ::testing::Test {
 protected:
  NodeId n(const char* name) const { return map_->node_id(name); }
  mrpp::EdgeId e(const char* a, const char* b) const { return *map_->find_edge(n(a), n(b)); }
  std::vector<std::string> names(const std::vector<NodeId>& path) const {
    std::vector<std::string> out;
    for (NodeId v : path) out.push_back(map_->node(v).name);
    return out;
  }

  std::shared_ptr<const mrpp::map::Map> map_ = corridor();
};

TEST_F(CoordinatorTest, ReleasesTheRouteToTheGoalFromWhereTheRobotStands) {
  Coordinator c(map_, {robot("r0")}, "pp-name");
  c.update_at_node(0, n("a1"), 0.0);
  c.set_goal(0, n("a4"), 0.0);
  EXPECT_DOUBLE_EQ(c.state(0).optimal_length, 15.0);
  const auto plan = c.plan(0.0);
  ASSERT_EQ(plan.paths.size(), 1u);
  EXPECT_EQ(names(plan.paths[0]), (std::vector<std::string>{"a1", "a2", "a3", "a4"}));
  EXPECT_TRUE(c.state(0).planned_for_task);
  // On its way: it plans from the end of its edge, and is released the rest of its way.
  c.update_on_edge(0, e("a1", "a2"), 0.0);
  EXPECT_EQ(c.state(0).at, n("a2"));
  EXPECT_EQ(c.state(0).leaving, n("a1"));
  EXPECT_DOUBLE_EQ(c.state(0).progress.arrival, 5.0 / 0.8);
  const auto later = c.plan(1.0);
  ASSERT_FALSE(later.paths[0].empty());
  EXPECT_EQ(names(later.paths[0]).front(), "a2");
  EXPECT_EQ(names(later.paths[0]).back(), "a4");
}

TEST_F(CoordinatorTest, ANarrowRobotMayTakeTheNarrowRowAWideOneMayNot) {
  Coordinator c(map_, {robot("narrow", 0.4), robot("wide", 1.0)}, "naive");
  EXPECT_EQ(c.profile_classes().size(), 2u);
  EXPECT_NE(c.class_index(0), c.class_index(1));
  c.update_on_edge(0, e("a2", "b2"), 0.0);
  EXPECT_EQ(message_of<ConfigError>([&] { c.update_on_edge(1, e("a2", "b2"), 0.0); }),
            "robot 'wide' (type 'default', width 1 m) may not use edge 'a2' -> 'b2'");
  c.update_at_node(1, n("a1"), 0.0);
  EXPECT_EQ(message_of<ConfigError>([&] { c.set_goal(1, n("b3"), 0.0); }),
            "robot 'wide' cannot reach goal 'b3' from 'a1'");
}

TEST_F(CoordinatorTest, NamesBadRobotsNodesAndEdges) {
  Coordinator c(map_, {robot("r0"), robot("r1")}, "pp-name");
  EXPECT_EQ(c.robot_id("r1"), 1u);
  EXPECT_EQ(message_of<UnknownNameError>([&] { (void)c.robot_id("r7"); }),
            "no robot named 'r7' (robots: r0, r1)");
  EXPECT_EQ(message_of<UnknownNameError>([&] { c.update_at_node(2, n("a1"), 0.0); }),
            "no robot number 2 (the fleet has 2 robots)");
  EXPECT_EQ(message_of<UnknownNameError>([&] { c.update_at_node(0, 99, 0.0); }),
            "robot 'r0': no node number 99 on map 'corridor'");
  EXPECT_EQ(message_of<UnknownNameError>([&] { c.update_on_edge(0, 999, 0.0); }),
            "robot 'r0': no edge number 999 on map 'corridor'");
  EXPECT_EQ(message_of<ConfigError>([&] { c.update_at_node(0, n("a1"), -1.0); }),
            "time must be a non-negative number of seconds, got -1");
  EXPECT_EQ(message_of<ConfigError>([&] { c.update_on_edge(0, e("a1", "a2"), 0.0, -2.0); }),
            "robot 'r0': remaining time must be a non-negative number, got -2");
}

TEST_F(CoordinatorTest, GoalsNeedAPositionAndAnotherNode) {
  Coordinator c(map_, {robot("r0")}, "pp-name");
  EXPECT_EQ(message_of<ConfigError>([&] { c.set_goal(0, n("a4"), 0.0); }),
            "robot 'r0' has no position yet: report where it is first");
  EXPECT_EQ(message_of<ConfigError>([&] { (void)c.plan(0.0); }),
            "robot 'r0' has no position yet: report where it is first");
  c.update_at_node(0, n("a4"), 0.0);
  EXPECT_EQ(message_of<ConfigError>([&] { c.set_goal(0, n("a4"), 0.0); }),
            "robot 'r0' is already at goal 'a4'");
  // No goal: nothing to do, it waits.
  EXPECT_TRUE(c.plan(0.0).paths[0].empty());
  c.set_goal(0, n("a1"), 2.0);
  EXPECT_EQ(c.state(0).task_start_time, 2.0);
  EXPECT_FALSE(c.plan(2.0).paths[0].empty());
  c.clear_goal(0);
  EXPECT_EQ(c.state(0).goal, mrpp::kNoNode);
  EXPECT_TRUE(c.plan(3.0).paths[0].empty());
  EXPECT_EQ(message_of<ConfigError>([&] { (void)c.plan(2.5); }),
            "planning time 2.5 is before the previous planning time 3");
}

TEST_F(CoordinatorTest, TwoRobotsOnOneNodeAreRefusedUnlessThePlannerCollides) {
  Coordinator c(map_, {robot("r0"), robot("r1")}, "fragment-space-time");
  c.update_at_node(0, n("a2"), 0.0);
  c.update_on_edge(1, e("a1", "a2"), 0.0);  // holds a1 and a2
  EXPECT_EQ(message_of<ConfigError>([&] { (void)c.plan(0.0); }),
            "robots 'r0' and 'r1' both hold node 'a2'");
  c.update_at_node(1, n("a1"), 0.0);
  EXPECT_NO_THROW((void)c.plan(0.0));

  Coordinator naive(map_, {robot("r0"), robot("r1")}, "naive");
  naive.update_at_node(0, n("a2"), 0.0);
  naive.update_at_node(1, n("a2"), 0.0);
  EXPECT_NO_THROW((void)naive.plan(0.0));
}

TEST_F(CoordinatorTest, RobotsDoNotRunIntoEachOther) {
  // r1 stands in r0's way at a3 with nowhere to go: r0 is released at most up to a2.
  Coordinator c(map_, {robot("r0", 1.0), robot("r1", 1.0)}, "fragment-space-time");
  c.update_at_node(0, n("a1"), 0.0);
  c.update_at_node(1, n("a3"), 0.0);
  c.set_goal(0, n("a4"), 0.0);
  const auto plan = c.plan(0.0);
  for (NodeId v : plan.paths[0]) EXPECT_NE(map_->node(v).name, "a3");
  EXPECT_TRUE(plan.paths[1].empty());
}

TEST_F(CoordinatorTest, ARobotThatStaysAtItsNodeWaitsSinceTheFirstInstanceItStoodThrough) {
  Coordinator c(map_, {robot("r0")}, "pp-name");
  c.update_at_node(0, n("a1"), 0.0);
  c.set_goal(0, n("a4"), 0.0);
  (void)c.plan(0.0);
  EXPECT_FALSE(c.state(0).idle_since);
  c.update_at_node(0, n("a1"), 1.0);  // it did not leave
  (void)c.plan(1.0);
  ASSERT_TRUE(c.state(0).idle_since);
  EXPECT_EQ(*c.state(0).idle_since, 0.0);
  c.update_on_edge(0, e("a1", "a2"), 1.5);
  EXPECT_FALSE(c.state(0).idle_since);
}

TEST_F(CoordinatorTest, ChecksTheFleetAsTheSimulatorDoes) {
  EXPECT_EQ(message_of<ConfigError>([&] { Coordinator(map_, {}, "pp-name"); }),
            "the fleet has no robots");
  EXPECT_EQ(message_of<UnknownNameError>([&] {
              Coordinator(map_, {robot("r0")}, "fp");
            }).rfind("unknown planner 'fp'", 0),
            0u);
  EXPECT_EQ(
      message_of<UnknownNameError>([&] { Coordinator(map_, {robot("r0", 0, "zz")}, "naive"); }),
      "robot 'r0': start node 'zz' is not on map 'corridor'");
  EXPECT_EQ(message_of<ConfigError>([&] {
              Coordinator(map_, {robot("r0", 0, "a1"), robot("r1", 0, "a1")}, "naive");
            }),
            "robots share start node 'a1'");
  EXPECT_EQ(message_of<ConfigError>([&] {
              Coordinator(map_, {robot("r0"), robot("r0")}, "naive");
            }),
            "two robots are named 'r0'");
  Coordinator c(map_, {robot("r0", 0, "a3")}, "naive");
  EXPECT_EQ(c.state(0).at, n("a3"));
}

TEST_F(CoordinatorTest, TraceFieldsListOnlyTheFragmentsThatChanged) {
  Coordinator c(map_, {robot("r0"), robot("r1")}, "pp-name");
  c.update_at_node(0, n("a1"), 0.0);
  c.update_at_node(1, n("a4"), 0.0);
  c.set_goal(0, n("a2"), 0.0);
  EXPECT_EQ(c.trace_fields(c.plan(0.0)), R"(,"fragments":{"r0":["a1","a2"]})");
  EXPECT_EQ(c.trace_fields(c.plan(1.0)), "");
  c.update_at_node(0, n("a2"), 2.0);
  c.clear_goal(0);
  EXPECT_EQ(c.trace_fields(c.plan(2.0)), R"(,"fragments":{"r0":[]})");
}

}  // namespace
