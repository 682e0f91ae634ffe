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
#include "mrpp/planning/planner.hpp"
#include "planner_runs.hpp"

namespace {

using mrpp::bench::Cache;
using mrpp::bench::clockhouse;

void run(benchmark::State& state, const mrpp::map::Map& m, std::size_t robots, unsigned seed,
         Cache cache) {
  const mrpp::bench::MidRunState s(m, robots, seed);
  const mrpp::planning::Plan last =
      mrpp::bench::plan_each_iteration(state, "corridor", s.ctx(), cache);
  double moving = 0;
  for (const auto& p : last.paths) moving += p.size() >= 2 ? 1 : 0;
  state.counters["robots_given_a_path"] = moving;
  state.counters["nodes"] = static_cast<double>(m.node_count());
}

void BM_corridor_clockhouse_10_robots_warm(benchmark::State& state) {
  run(state, *clockhouse(), 10, 1, Cache::kWarm);
}
void BM_corridor_clockhouse_10_robots_cold(benchmark::State& state) {
  run(state, *clockhouse(), 10, 1, Cache::kCold);
}
void BM_corridor_clockhouse_10_robots_fresh(benchmark::State& state) {
  run(state, *clockhouse(), 10, 1, Cache::kFresh);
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

void BM_corridor_clockhouse_10_robots_in_run(benchmark::State& state) {
  mrpp::bench::simulate_each_iteration(
      state, mrpp::bench::run_config(clockhouse(), 10, "corridor", 3600.0));
}
void BM_corridor_farm_10k_200_robots_in_run(benchmark::State& state) {
  mrpp::bench::simulate_each_iteration(
      state, mrpp::bench::run_config(mrpp::bench::farm_10k(), 200, "corridor", 180.0));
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
