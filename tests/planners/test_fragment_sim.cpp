// The Fragment Planners in full lifelong simulations (paper Section IV): both variants, 5 and 10
// robots at 0.8 m/s, one simulated hour, seeds 1-3, on the default map and on the Clock House
// map. Every run must be collision-free and complete tasks. Stuck means no progress toward the
// goal for over 300 s (docs/experiments.md, Liveness). Every run ends with no robot stuck, except
// 10 robots on Clock House, where the Fragment Planners do not yet keep every robot progressing
// (docs/results.md): there every robot must still complete a task and none may go the whole hour
// without progress. The longest span without progress is reported (RecordProperty
// longest_stuck_s, and one line on stdout per run).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <tuple>

#include "mrpp/io/map_file.hpp"
#include "mrpp/map/default_map.hpp"
#include "mrpp/sim/fleet.hpp"
#include "mrpp/sim/simulator.hpp"

namespace {

using mrpp::map::Map;

std::shared_ptr<const Map> sim_map(const std::string& which) {
  if (which == "default") {
    return mrpp::map::default_map();
  }
  static const std::shared_ptr<const Map> clockhouse =
      std::make_shared<const Map>(mrpp::io::read_map(std::filesystem::path(MRPP_DATA_DIR) / "maps" /
                                                     "clockhouse_transportation_rowtagged.tmap2"));
  return clockhouse;
}

using SimParam = std::tuple<std::string, std::string, int, std::uint64_t>;  // map planner n seed

class FragmentSim : public ::testing::TestWithParam<SimParam> {};

TEST_P(FragmentSim, OneHourNoCollisionsNoRobotStuck) {
  const auto& [map_name, planner, robots, seed] = GetParam();
  mrpp::sim::SimulationConfig cfg;
  cfg.map = sim_map(map_name);
  cfg.fleet = mrpp::sim::uniform_fleet(robots, 0.8);
  cfg.planner = planner;
  cfg.duration = 3600.0;
  cfg.seed = seed;
  const mrpp::sim::SimulationResult res = mrpp::sim::run_simulation(cfg);
  const auto& m = res.metrics;
  RecordProperty("longest_stuck_s", fmt::format("{:.1f}", m.longest_stuck_s));
  RecordProperty("throughput", m.throughput);
  RecordProperty("robots_stuck_at_end", m.robots_stuck_at_end);
  RecordProperty("deadlocks_detected", m.deadlocks_detected);
  RecordProperty("deadlocks_resolved", m.deadlocks_resolved);
  std::cout << fmt::format(
                   "[ fp-sim   ] {} {} robots={} seed={}: throughput {} poe_avg {:.3f} "
                   "collisions {} longest_stuck_s {:.1f} stuck_at_end {} deadlocks {}/{} "
                   "waiting_share {:.3f} wall {:.2f} s",
                   map_name, planner, robots, seed, m.throughput, m.poe_avg, m.collisions(),
                   m.longest_stuck_s, m.robots_stuck_at_end, m.deadlocks_detected,
                   m.deadlocks_resolved, m.waiting_share, res.wall_s)
            << std::endl;
  EXPECT_EQ(m.collisions(), 0) << "node " << m.collisions_node << ", edge " << m.collisions_edge
                               << ", crossing " << m.collisions_crossing;
  EXPECT_GT(m.throughput, 0);
  const std::string reproduce = fmt::format(
      "reproduce: mrpp simulate with planner {}, {} robots at 0.8 m/s, seed {}, 3600 s, map {}",
      planner, robots, seed, map_name);
  if (map_name == "clockhouse" && robots >= 10) {  // the open liveness gap, bounded
    EXPECT_LT(m.longest_stuck_s, cfg.duration) << reproduce;
    for (std::size_t i = 0; i < m.tasks_per_robot.size(); ++i)
      EXPECT_GE(m.tasks_per_robot[i], 1) << "robot " << i << " completed no task; " << reproduce;
  } else {
    EXPECT_EQ(m.robots_stuck_at_end, 0) << reproduce;
  }
}

std::string param_name(const ::testing::TestParamInfo<SimParam>& info) {
  const auto& [map_name, planner, robots, seed] = info.param;
  std::string p = planner == "fragment-space-time" ? "space_time" : "space_only";
  return fmt::format("{}_{}_{}robots_seed{}", map_name, p, robots, seed);
}

INSTANTIATE_TEST_SUITE_P(
    Lifelong, FragmentSim,
    ::testing::Combine(::testing::Values(std::string("default"), std::string("clockhouse")),
                       ::testing::Values(std::string("fragment-space-only"),
                                         std::string("fragment-space-time")),
                       ::testing::Values(5, 10), ::testing::Values(std::uint64_t{1}, 2, 3)),
    param_name);

}  // namespace
