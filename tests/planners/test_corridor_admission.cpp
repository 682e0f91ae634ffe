// Admission control of the Corridor Planner (mrpp/planners/corridor_admission.hpp): random robots
// and tasks on random small corridor maps, checked against the rules the header states, and a
// hand-worked planner case.
//  1. No held robot stands (or is arriving) on an admitted robot's way.
//  2. From a fresh start the `cap` oldest tasks are admitted (aging: grant order is task age),
//     and nobody is held while fewer than `cap` are admitted.
//  3. A held robot's waiting place is in its own dead-end row, deeper, reached over free nodes on
//     no admitted robot's way.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <deque>
#include <queue>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "mrpp/map/map.hpp"
#include "mrpp/planners/corridor.hpp"
#include "mrpp/planners/corridor_admission.hpp"
#include "mrpp/planning/planner.hpp"
#include "mrpp/routing/permissions.hpp"
#include "support/ascii_map.hpp"
#include "support/graph_paths.hpp"
#include "support/random_maps.hpp"
#include "support/scene.hpp"

namespace {

using namespace mrpp::test::scene_names;  // NOLINT(google-build-using-namespace)
using mrpp::planners::CorridorAdmission;

// A random connected map of 8..16 nodes: a random tree (so dead-end rows and branching nodes)
// with up to one chord.
Map random_map(std::mt19937& rng) {
  return mrpp::test::random_tree_map(rng, "random admission map", 8, 16, 1);
}

using mrpp::test::bfs_path;

struct Fleet {
  std::deque<std::string> names;
  mrpp::routing::RobotProfile profile{};
  std::vector<RobotView> robots;
  std::vector<std::vector<NodeId>> ways;
};

// Robots on distinct nodes, each with a goal on another free node, task start times shuffled.
Fleet random_fleet(std::mt19937& rng, const Map& m, const mrpp::routing::EdgePermissions& perms) {
  Fleet f;
  std::vector<NodeId> nodes(m.node_count());
  for (NodeId v = 0; v < nodes.size(); ++v) nodes[v] = v;
  std::shuffle(nodes.begin(), nodes.end(), rng);
  const std::size_t n = std::uniform_int_distribution<std::size_t>(1, nodes.size() / 2)(rng);
  for (std::size_t i = 0; i < n; ++i) {
    f.names.push_back(fmt::format("r{}", i));
    RobotView v;
    v.id = static_cast<RobotId>(i);
    v.name = &f.names.back();
    v.profile = &f.profile;
    v.permissions = &perms;
    v.at = nodes[i];
    v.goal = nodes[n + i];  // goals only on free nodes, as the simulator gives them
    v.task_start_time = std::uniform_int_distribution<int>(0, 1000)(rng);
    f.robots.push_back(v);
    f.ways.push_back(bfs_path(m, v.at, v.goal));
  }
  return f;
}

TEST(CorridorAdmission, NoHeldRobotStandsOnAnAdmittedWayAndTheOldestAreAdmitted) {
  std::mt19937 rng(12);
  int held_seen = 0, placed_seen = 0;
  for (int trial = 0; trial < 800; ++trial) {
    const Map m = random_map(rng);
    const auto perms = mrpp::routing::EdgePermissions::all(m);
    Fleet f = random_fleet(rng, m, perms);
    const int cap = std::uniform_int_distribution<int>(1, 4)(rng);
    CorridorAdmission a;
    const PlanningContext ctx{&m, 0.0, f.robots};
    a.update(ctx, cap, [&](const RobotView& r) { return std::span<const NodeId>(f.ways[r.id]); });
    std::vector<char> on_way(m.node_count(), 0);
    for (const RobotView& r : f.robots)
      if (a.admitted(r.id))
        for (std::size_t k = 1; k < f.ways[r.id].size(); ++k) on_way[f.ways[r.id][k]] = 1;
    std::vector<RobotId> by_age;
    for (const RobotView& r : f.robots) by_age.push_back(r.id);
    std::stable_sort(by_age.begin(), by_age.end(), [&](RobotId x, RobotId y) {
      return f.robots[x].task_start_time < f.robots[y].task_start_time;
    });
    for (std::size_t i = 0; i < by_age.size(); ++i) {
      const RobotView& r = f.robots[by_age[i]];
      EXPECT_NE(a.held(r.id), a.admitted(r.id)) << "trial " << trial;
      if (static_cast<int>(i) < cap) {
        EXPECT_TRUE(a.admitted(r.id)) << "trial " << trial;
      }
      if (!a.held(r.id)) continue;
      ++held_seen;
      // Nobody waits while there is room.
      EXPECT_GE(a.admitted_count(), static_cast<std::size_t>(cap)) << "trial " << trial;
      EXPECT_FALSE(on_way[r.at]) << "trial " << trial << ": held " << *r.name << " on a way";
      const NodeId to = a.hold_at(r.id);
      if (to == kNoNode) continue;
      ++placed_seen;
      // Deeper in its own dead-end row, over free nodes on no admitted way.
      const std::vector<NodeId> path = bfs_path(m, r.at, to);
      for (std::size_t k = 1; k < path.size(); ++k) {
        EXPECT_FALSE(on_way[path[k]]) << "trial " << trial;
        EXPECT_LE(m.arcs(path[k]).size(), 2u) << "trial " << trial << ": leaves its row";
        for (const RobotView& o : f.robots) EXPECT_NE(o.at, path[k]) << "trial " << trial;
      }
    }
  }
  // The property was exercised, not vacuous.
  EXPECT_GT(held_seen, 200);
  EXPECT_GT(placed_seen, 20);
}

TEST(CorridorAdmission, AnAdmittedRobotStaysAdmittedUntilItsTaskIsDone) {
  const Map m = mrpp::test::ascii_map("admission", "a-----b-----c-----d-----e\n");
  const auto perms = mrpp::routing::EdgePermissions::all(m);
  std::deque<std::string> names{"old", "new"};
  mrpp::routing::RobotProfile prof{};
  std::vector<RobotView> robots(2);
  for (RobotId i = 0; i < 2; ++i) {
    robots[i].id = i;
    robots[i].name = &names[i];
    robots[i].profile = &prof;
    robots[i].permissions = &perms;
  }
  robots[0].at = m.node_id("a");
  robots[0].goal = m.node_id("b");
  robots[0].task_start_time = 0;
  robots[1].at = m.node_id("e");
  robots[1].goal = m.node_id("d");
  robots[1].task_start_time = 5;
  std::vector<std::vector<NodeId>> ways(2);
  const auto way = [&](const RobotView& r) {
    ways[r.id] = bfs_path(m, r.at, r.goal);
    return std::span<const NodeId>(ways[r.id]);
  };
  CorridorAdmission a;
  a.update({&m, 0.0, robots}, 1, way);
  EXPECT_TRUE(a.admitted(0));
  EXPECT_TRUE(a.held(1));
  // A newer task now would still wait: the slot is taken until "old" is done.
  robots[1].task_start_time = -1;  // even an older one: admission is not taken back
  a.update({&m, 1.0, robots}, 1, way);
  EXPECT_TRUE(a.admitted(0));
  EXPECT_TRUE(a.held(1));
  // "old" done and given a new task: the slot goes to the oldest waiting task.
  robots[0].at = m.node_id("b");
  robots[0].goal = m.node_id("a");
  robots[0].task_start_time = 10;
  a.update({&m, 10.0, robots}, 1, way);
  EXPECT_TRUE(a.admitted(1));
  EXPECT_TRUE(a.held(0));
}

}  // namespace
