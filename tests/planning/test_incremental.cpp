// Incremental replanning is exact: every planner, with filtered searches repeated while none of
// the nodes they read changed, gives the same plan at every instance as the same planner searching
// every time (BasePlanner::set_incremental(false)), over random walks of crowded farms.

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

namespace {

using mrpp::kNoNode;
using mrpp::NodeId;
using mrpp::RobotId;
using mrpp::planning::RobotView;

/// Robots on a farm, moved one edge at a time along what the planner gave them (never into a
/// node another robot holds), with a new random goal on arrival.
class World {
 public:
  World(const mrpp::map::Map& m, std::size_t robots, unsigned seed)
      : map_(m), all_(mrpp::routing::EdgePermissions::all(m)), rng_(seed) {
    profile_.speed = 0.8;
    std::vector<NodeId> nodes(m.node_count());
    for (NodeId v = 0; v < nodes.size(); ++v) nodes[v] = v;
    std::shuffle(nodes.begin(), nodes.end(), rng_);
    for (std::size_t i = 0; i < robots; ++i) {
      names_.push_back(std::string("r").append(std::to_string(i)));
      RobotView v;
      v.id = static_cast<RobotId>(i);
      v.name = &names_.back();
      v.profile = &profile_;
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
  mrpp::routing::RobotProfile profile_;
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
        for (int i = 0; i < 250; ++i) {
          const auto ctx = world.context(10.0 + i);
          const auto a = fast->plan(ctx);
          const auto b = full->plan(ctx);
          ++instances;
          ASSERT_EQ(a.paths, b.paths)
              << info.name << " farm " << f << " seed " << seed << " instance " << i;
          ASSERT_EQ(a.critical, b.critical) << info.name << " instance " << i;
          ASSERT_EQ(a.deferrals, b.deferrals) << info.name << " instance " << i;
          ASSERT_EQ(a.prioritised, b.prioritised) << info.name << " instance " << i;
          world.step(a);
        }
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
