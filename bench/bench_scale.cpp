// The scale ladder: one Fragment Planner (space-time, default parameters) on farms and fleets
// growing together, each rung cold and in a running simulation.
//
//   rung     robots  farm                                   nodes
//   paper        10  the default farm (generator defaults)    414
//   paper        10  Clock House (data/maps)                  the real map
//   10k         200  10 tunnels x 20 rows x 46 nodes        10,006
//   50k       1,000  50 tunnels x 20 rows x 46 nodes        50,006
//
//  - cold: a mid-run state (bench/mid_run_state.hpp), the planner reset() before every instance:
//    every robot's route is searched. CPU time per instance (Google Benchmark's CPU column).
//  - in_run: every planning instance of one simulation (seed 1) of `sim_s` simulated seconds.
//    Counters cpu_us_p50 / cpu_us_p95: the median and 95th percentile instance, CPU microseconds
//    of the planner call (BasePlanner::record_cpu_times); wall_us_p50 / wall_us_p95: the same as
//    the simulator times them (wall clock: on a busy machine far above CPU). sim_s_per_cpu_s:
//    simulated seconds per CPU second of the whole run (planning and simulation). The 1,000-robot
//    run is 20 simulated seconds (an hour costs CPU hours before incremental replanning);
//    scripts/scale.sh runs longer ones through the CLI.
//
//   build/bench_scale --benchmark_filter=cold --benchmark_repetitions=3
//       --benchmark_report_aggregates_only=true
//   build/bench_scale --benchmark_filter=in_run

#include <benchmark/benchmark.h>

#include <ctime>
#include <filesystem>
#include <memory>
#include <vector>

#include "mid_run_state.hpp"
#include "mrpp/io/tmap2.hpp"
#include "mrpp/map/default_map.hpp"
#include "mrpp/metrics/metrics.hpp"
#include "mrpp/planners/registry.hpp"
#include "mrpp/planning/base_planner.hpp"
#include "mrpp/planning/planner.hpp"
#include "mrpp/sim/fleet.hpp"
#include "mrpp/sim/simulator.hpp"
#include "planner_runs.hpp"

namespace {

using mrpp::bench::clockhouse;

void cold(benchmark::State& state, const std::shared_ptr<const mrpp::map::Map>& map,
          std::size_t robots) {
  const mrpp::map::Map& m = *map;
  const mrpp::bench::MidRunState s(m, robots, 2);
  mrpp::bench::plan_each_iteration(state, "fragment-space-time", s.ctx(),
                                   mrpp::bench::Cache::kCold);
  state.counters["nodes"] = static_cast<double>(m.node_count());
  state.counters["robots"] = static_cast<double>(robots);
}

void in_run(benchmark::State& state, std::shared_ptr<const mrpp::map::Map> map, int robots,
            double sim_s) {
  const mrpp::sim::SimulationConfig cfg =
      mrpp::bench::run_config(std::move(map), robots, "fragment-space-time", sim_s);
  mrpp::sim::SimulationResult last;
  double cpu_s = 0.0;
  std::vector<double> cpu_us;
  for (auto _ : state) {
    cpu_us.clear();
    mrpp::planning::BasePlanner::record_cpu_times(&cpu_us);
    const std::clock_t c0 = std::clock();
    last = mrpp::sim::run_simulation(cfg);
    cpu_s = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    mrpp::planning::BasePlanner::record_cpu_times(nullptr);
    benchmark::DoNotOptimize(last);
  }
  state.counters["nodes"] = static_cast<double>(cfg.map->node_count());
  state.counters["robots"] = robots;
  state.counters["plan_calls"] = last.metrics.plan_calls;
  state.counters["cpu_us_p50"] = mrpp::metrics::percentile(cpu_us, 50);
  state.counters["cpu_us_p95"] = mrpp::metrics::percentile(cpu_us, 95);
  state.counters["wall_us_p50"] = last.metrics.plan_us_p50;
  state.counters["wall_us_p95"] = last.metrics.plan_us_p95;
  state.counters["sim_s_per_cpu_s"] = sim_s / cpu_s;
  state.counters["collisions"] = last.metrics.collisions();
}

void BM_scale_default_10_cold(benchmark::State& s) {
  cold(s, mrpp::map::default_map(), 10);
}
void BM_scale_clockhouse_10_cold(benchmark::State& s) {
  cold(s, clockhouse(), 10);
}
void BM_scale_10k_200_cold(benchmark::State& s) {
  cold(s, mrpp::bench::farm_10k(), 200);
}
void BM_scale_50k_1000_cold(benchmark::State& s) {
  cold(s, mrpp::bench::farm_50k(), 1000);
}

void BM_scale_default_10_in_run(benchmark::State& s) {
  in_run(s, mrpp::map::default_map(), 10, 3600.0);
}
void BM_scale_clockhouse_10_in_run(benchmark::State& s) {
  in_run(s, clockhouse(), 10, 3600.0);
}
void BM_scale_10k_200_in_run(benchmark::State& s) {
  in_run(s, mrpp::bench::farm_10k(), 200, 180.0);
}
void BM_scale_50k_1000_in_run(benchmark::State& s) {
  in_run(s, mrpp::bench::farm_50k(), 1000, 20.0);
}

BENCHMARK(BM_scale_default_10_cold)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_scale_clockhouse_10_cold)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_scale_10k_200_cold)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_scale_50k_1000_cold)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_scale_default_10_in_run)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_scale_clockhouse_10_in_run)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_scale_10k_200_in_run)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_scale_50k_1000_in_run)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
