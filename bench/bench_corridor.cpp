// One Corridor Planner planning instance (default parameters, deferral on) in a mid-run state
// (bench/mid_run_state.hpp): 10 robots on Clock House (743 nodes, dead-end rows off a single-track
// headland; target < 100 us) and 200 robots on the generated 10,006-node farm (target < 10 ms).
// Variants, as in bench_fragment.cpp:
//   warm   - the same state planned again and again: every robot keeps the path it was given
//            (the floor);
//   cold   - reset() before every instance: no grants, no kept paths, every route searched;
//   fresh  - a new planner every instance (also sizes its per-map buffers).
// And in_run: every instance of real runs (median and p95 wall microseconds, as the simulator
// measures them): 10 robots for an hour on Clock House, 200 robots for 180 s on the 10k farm.
//
//   build/bench_corridor --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>
#include <string>

#include "mid_run_state.hpp"
#include "mrpp/io/map_file.hpp"
#include "mrpp/planners/registry.hpp"
#include "mrpp/planning/planner.hpp"
#include "mrpp/sim/fleet.hpp"
#include "mrpp/sim/simulator.hpp"

namespace {

std::shared_ptr<const mrpp::map::Map> clockhouse_map() {
  static const auto m = std::make_shared<const mrpp::map::Map>(mrpp::io::read_map(
      std::filesystem::path(MRPP_DATA_DIR) / "maps" / "clockhouse_transportation_rowtagged.tmap2"));
  return m;
}
const mrpp::map::Map& clockhouse() {
  return *clockhouse_map();
}

enum class Cache { kWarm, kCold, kFresh };

void run(benchmark::State& state, const mrpp::map::Map& m, std::size_t robots, unsigned seed,
         Cache cache) {
  const mrpp::bench::MidRunState s(m, robots, seed);
  const auto ctx = s.ctx();
  auto planner = mrpp::planners::make_planner("corridor");
  mrpp::planning::Plan last = planner->plan(ctx);
  for (auto _ : state) {
    if (cache == Cache::kCold) planner->reset();
    if (cache == Cache::kFresh) planner = mrpp::planners::make_planner("corridor");
    last = planner->plan(ctx);
    benchmark::DoNotOptimize(last);
  }
  double moving = 0;
  for (const auto& p : last.paths) moving += p.size() >= 2 ? 1 : 0;
  state.counters["robots_given_a_path"] = moving;
  state.counters["nodes"] = static_cast<double>(m.node_count());
}

void BM_corridor_clockhouse_10_robots_warm(benchmark::State& state) {
  run(state, clockhouse(), 10, 1, Cache::kWarm);
}
void BM_corridor_clockhouse_10_robots_cold(benchmark::State& state) {
  run(state, clockhouse(), 10, 1, Cache::kCold);
}
void BM_corridor_clockhouse_10_robots_fresh(benchmark::State& state) {
  run(state, clockhouse(), 10, 1, Cache::kFresh);
}
void BM_corridor_farm_10k_200_robots_warm(benchmark::State& state) {
  run(state, *mrpp::bench::farm_10k(), 200, 2, Cache::kWarm);
}
void BM_corridor_farm_10k_200_robots_cold(benchmark::State& state) {
  run(state, *mrpp::bench::farm_10k(), 200, 2, Cache::kCold);
}
void BM_corridor_farm_10k_200_robots_fresh(benchmark::State& state) {
  run(state, *mrpp::bench::farm_10k(), 200, 2, Cache::kFresh);
}

void in_run(benchmark::State& state, std::shared_ptr<const mrpp::map::Map> map, std::size_t n,
            double duration) {
  mrpp::sim::SimulationConfig cfg;
  cfg.map = std::move(map);
  cfg.fleet = mrpp::sim::uniform_fleet(n, 0.8);
  cfg.planner = "corridor";
  cfg.duration = duration;
  cfg.seed = 1;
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

void BM_corridor_clockhouse_10_robots_in_run(benchmark::State& state) {
  in_run(state, clockhouse_map(), 10, 3600.0);
}
void BM_corridor_farm_10k_200_robots_in_run(benchmark::State& state) {
  in_run(state, mrpp::bench::farm_10k(), 200, 180.0);
}

BENCHMARK(BM_corridor_clockhouse_10_robots_warm)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_corridor_clockhouse_10_robots_cold)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_corridor_clockhouse_10_robots_fresh)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_corridor_farm_10k_200_robots_warm)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_corridor_farm_10k_200_robots_cold)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_corridor_farm_10k_200_robots_fresh)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_corridor_clockhouse_10_robots_in_run)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_corridor_farm_10k_200_robots_in_run)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
