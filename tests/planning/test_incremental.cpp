// Incremental replanning is exact: every planner, with filtered searches repeated while none of
// the nodes they read changed, gives the same plan at every instance as the same planner searching
// every time (BasePlanner::set_incremental(false)), over random walks of crowded farms and of
// random maps (trees with chords: dead ends, branches, loops) with fleets of mixed speeds.

#include <gtest/gtest.h>

#include <deque>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "mrpp/map/polytunnel.hpp"
#include "mrpp/planners/registry.hpp"
#include "mrpp/planning/base_planner.hpp"
#include "mrpp/planning/planner.hpp"
#include "mrpp/routing/permissions.hpp"
#include "support/random_maps.hpp"

namespace {

using mrpp::kNoNode;
using mrpp::NodeId;
using mrpp::RobotId;
using mrpp::planning::RobotView;

/// Robots on a farm, moved one edge at a time along what the planner gave them (never into a
/// node another robot holds), with a new random goal on arrival.
class World {
 public:
  /// `speeds`: each robot's speed is drawn from these (one speed: a uniform fleet).
  World(const mrpp::map::Map& m, std::size_t robots, unsigned seed,
        const std::vector<double>& speeds = {0.8})
      : map_(m), all_(mrpp::routing::EdgePermissions::all(m)), rng_(seed) {
    std::vector<NodeId> nodes(m.node_count());
    for (NodeId v = 0; v < nodes.size(); ++v) nodes[v] = v;
    std::shuffle(nodes.begin(), nodes.end(), rng_);
    for (std::size_t i = 0; i < robots; ++i) {
      names_.push_back(std::string("r").append(std::to_string(i)));
      RobotView v;
      v.id = static_cast<RobotId>(i);
      v.name = &names_.back();
      profiles_.emplace_back();
      profiles_.back().speed = speeds[rng_() % speeds.size()];
      v.profile = &profiles_.back();
      v.permissions = &all_;
      v.at = nodes[i];
      v.goal = nodes[robots + i];
      views_.push_back(v);
    }
  }
  mrpp::planning::PlanningContext context(double t) {
    for (RobotView& v : views_) v.idle_since = t;
    return {&map_, t, views_};
  }
  /// Moves a few random robots a step along `plan`.
  void step(const mrpp::planning::Plan& plan) {
    const std::size_t movers = 1 + rng_() % 4;
    for (std::size_t k = 0; k < movers; ++k) {
      RobotView& r = views_[rng_() % views_.size()];
      if (r.leaving != kNoNode) {  // arrives
        r.leaving = kNoNode;
        r.remaining_length = r.remaining_time = 0.0;
      } else if (plan.paths[r.id].size() >= 2 && !held(plan.paths[r.id][1], r.id)) {
        r.leaving = r.at;
        r.at = plan.paths[r.id][1];
        r.remaining_length = r.remaining_time = 1.0;
        r.planned_for_task = true;
      }
      if (r.goal == r.at && r.leaving == kNoNode) {
        r.goal = static_cast<NodeId>(rng_() % map_.node_count());
        r.planned_for_task = false;
      }
    }
  }

 private:
  bool held(NodeId v, RobotId self) const {
    for (const RobotView& o : views_) {
      if (o.id != self && (o.at == v || o.leaving == v)) return true;
    }
    return false;
  }
  const mrpp::map::Map& map_;
  mrpp::routing::EdgePermissions all_;
  std::deque<mrpp::routing::RobotProfile> profiles_;
  std::deque<std::string> names_;
  std::vector<RobotView> views_;
  std::mt19937 rng_;
};

mrpp::map::Map farm(mrpp::map::RowEnds ends, std::size_t lanes) {
  mrpp::map::PolytunnelParams p;
  p.tunnels = 2;
  p.rows_per_tunnel = 4;
  p.nodes_per_row = 8;
  p.row_ends = ends;
  p.headland_lanes = lanes;
  return mrpp::map::generate_polytunnel(p);
}

/// Plans `instances` instances of `world` with both planners, moving the world along the
/// incremental plan; every plan must be the same.
void expect_same_plans(World& world, mrpp::planning::BasePlanner& fast,
                       mrpp::planning::BasePlanner& full, int instances, const std::string& what) {
  for (int i = 0; i < instances; ++i) {
    const auto ctx = world.context(10.0 + i);
    const auto a = fast.plan(ctx);
    const auto b = full.plan(ctx);
    ASSERT_EQ(a.paths, b.paths) << what << " instance " << i;
    ASSERT_EQ(a.critical, b.critical) << what << " instance " << i;
    ASSERT_EQ(a.deferrals, b.deferrals) << what << " instance " << i;
    ASSERT_EQ(a.prioritised, b.prioritised) << what << " instance " << i;
    world.step(a);
  }
}

std::unique_ptr<mrpp::planning::BasePlanner> make(const std::string& name, bool incremental) {
  std::unique_ptr<mrpp::planning::Planner> p = mrpp::planners::make_planner(name);
  auto* base = dynamic_cast<mrpp::planning::BasePlanner*>(p.get());
  if (!base) return nullptr;
  p.release();
  base->set_incremental(incremental);
  return std::unique_ptr<mrpp::planning::BasePlanner>(base);
}

TEST(IncrementalReplanning, SamePlansAsSearchingEveryTimeForEveryPlanner) {
  const std::vector<mrpp::map::Map> farms = {farm(mrpp::map::RowEnds::kOpen, 2),
                                             farm(mrpp::map::RowEnds::kDeadEnd, 1),
                                             farm(mrpp::map::RowEnds::kOpen, 1)};
  for (const auto& info : mrpp::planners::planner_registry()) {
    std::size_t repeated = 0, instances = 0;
    for (std::size_t f = 0; f < farms.size(); ++f) {
      for (unsigned seed = 1; seed <= 3; ++seed) {
        World world(farms[f], 16, seed);
        auto fast = make(info.name, true);
        auto full = make(info.name, false);
        ASSERT_TRUE(fast && full) << info.name << " is not a BasePlanner";
        expect_same_plans(
            world, *fast, *full, 250,
            info.name + " farm " + std::to_string(f) + " seed " + std::to_string(seed));
        if (HasFatalFailure()) return;
        instances += 250;
        repeated += fast->repeated_searches();
        EXPECT_EQ(full->repeated_searches(), 0u) << info.name;
      }
    }
    EXPECT_EQ(instances, farms.size() * 3 * 250u);
    // The fragment planners search the plain filtered map, where searches are repeated.
    if (info.name.rfind("fragment", 0) == 0) {
      EXPECT_GT(repeated, 5u) << info.name;
    }
  }
}

}  // namespace

namespace {

TEST(IncrementalReplanning, SamePlansAsSearchingEveryTimeOnRandomMapsAndFleets) {
  // Random maps of 16-48 nodes, 3-10 robots of mixed speeds at random nodes with random goals,
  // walked for 200 instances (robots half way along edges, waiting, arriving, new tasks).
  std::mt19937 rng(2026);
  std::size_t repeated = 0;
  for (int trial = 0; trial < 8; ++trial) {
    const mrpp::map::Map m = mrpp::test::random_tree_map(rng, "random", 16, 48, 10);
    const std::size_t robots = 3 + rng() % std::min<std::size_t>(8, m.node_count() / 3 - 2);
    for (const auto& info : mrpp::planners::planner_registry()) {
      World world(m, robots, static_cast<unsigned>(rng()), {0.5, 0.8, 1.2});
      auto fast = make(info.name, true);
      auto full = make(info.name, false);
      ASSERT_TRUE(fast && full) << info.name << " is not a BasePlanner";
      expect_same_plans(world, *fast, *full, 200,
                        info.name + " trial " + std::to_string(trial) + " (" +
                            std::to_string(m.node_count()) + " nodes, " + std::to_string(robots) +
                            " robots)");
      if (HasFatalFailure()) return;
      if (info.name.rfind("fragment", 0) == 0) repeated += fast->repeated_searches();
      EXPECT_EQ(full->repeated_searches(), 0u) << info.name;
    }
  }
  EXPECT_GT(repeated, 5u);  // the incremental path really ran
}

}  // namespace
