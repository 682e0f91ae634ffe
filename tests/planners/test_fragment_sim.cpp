// The Fragment Planners in full lifelong simulations (paper Section IV): both variants, 5 and 10
// robots at 0.8 m/s, one simulated hour, seeds 1-3, on the default map and on the Clock House
// map. Every run must be collision-free, complete tasks, and end with no robot stuck (standing
// still with a goal for over 300 s when the hour ends). The longest time any robot stood still
// with a goal is reported (RecordProperty longest_stuck_s, and one line on stdout per run).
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
  EXPECT_EQ(m.robots_stuck_at_end, 0)
      << "reproduce: mrpp simulate with planner " << planner << ", " << robots
      << " robots at 0.8 m/s, seed " << seed << ", 3600 s, map " << map_name;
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
