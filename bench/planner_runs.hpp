#pragma once
// What the planner benchmarks share: one planning state planned again and again under a cache
// policy, and every planning instance of a real run.

#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>
#include <string>
#include <utility>

#include "mrpp/io/map_file.hpp"
#include "mrpp/map/map.hpp"
#include "mrpp/planners/registry.hpp"
#include "mrpp/planning/planner.hpp"
#include "mrpp/sim/fleet.hpp"
#include "mrpp/sim/simulator.hpp"

namespace mrpp::bench {

/// Clock House (743 nodes, dead-end rows off a single-track headland), read once.
inline std::shared_ptr<const mrpp::map::Map> clockhouse() {
  static const auto m = std::make_shared<const mrpp::map::Map>(mrpp::io::read_map(
      std::filesystem::path(MRPP_DATA_DIR) / "maps" / "clockhouse_transportation_rowtagged.tmap2"));
  return m;
}

/// warm: the same planner plans the same state again and again (every robot keeps the path it
/// was given: the floor); cold: reset() before every instance; fresh: a new planner every
/// instance (also sizes its per-map buffers).
enum class Cache { kWarm, kCold, kFresh };

/// Plans `ctx` with the registered planner `name` once (warming it), then once per benchmark
/// iteration under `cache`. Returns the last plan.
inline mrpp::planning::Plan plan_each_iteration(benchmark::State& state, const std::string& name,
                                                const mrpp::planning::PlanningContext& ctx,
                                                Cache cache) {
  auto planner = mrpp::planners::make_planner(name);
  mrpp::planning::Plan last = planner->plan(ctx);
  for (auto _ : state) {
    if (cache == Cache::kCold) planner->reset();
    if (cache == Cache::kFresh) planner = mrpp::planners::make_planner(name);
    last = planner->plan(ctx);
    benchmark::DoNotOptimize(last);
  }
  return last;
}

/// A run of `robots` identical robots at 0.8 m/s with `planner` for `duration` s, seed 1.
inline mrpp::sim::SimulationConfig run_config(std::shared_ptr<const mrpp::map::Map> map, int robots,
                                              std::string planner, double duration) {
  mrpp::sim::SimulationConfig cfg;
  cfg.map = std::move(map);
  cfg.fleet = mrpp::sim::uniform_fleet(robots, 0.8);
  cfg.planner = std::move(planner);
  cfg.duration = duration;
  cfg.seed = 1;
  return cfg;
}

/// Runs `cfg` once per iteration. Counters: planning instances, the median and 95th percentile
/// instance (wall microseconds, as the simulator measures them), collisions.
inline void simulate_each_iteration(benchmark::State& state,
                                    const mrpp::sim::SimulationConfig& cfg) {
  mrpp::sim::SimulationResult last;
  for (auto _ : state) {
    last = mrpp::sim::run_simulation(cfg);
    benchmark::DoNotOptimize(last);
  }
  state.counters["plan_calls"] = last.metrics.plan_calls;
  state.counters["plan_us_p50"] = last.metrics.plan_us_p50;
  state.counters["plan_us_p95"] = last.metrics.plan_us_p95;
  state.counters["collisions"] = last.metrics.collisions();
}

}  // namespace mrpp::bench
