// Simulation speed: one simulated hour with 10 robots (0.8 m/s, seed 1) on the default map, no
// trace, for every registered planner (target: well under a second of wall time per hour).
// Counters: sim_s_per_wall_s = simulated seconds / wall seconds over all iterations, and
// sim_s_per_cpu_s the same per CPU second of the process (robust to other jobs on shared cores).
//
//   build-fp/bench_sim --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>
#include <memory>
#include <string>

#include "mrpp/map/default_map.hpp"
#include "mrpp/planners/registry.hpp"
#include "mrpp/planning/planner.hpp"
#include "mrpp/sim/fleet.hpp"
#include "mrpp/sim/simulator.hpp"

namespace {

void run(benchmark::State& state, const std::string& planner) {
  mrpp::sim::SimulationConfig cfg;
  cfg.map = mrpp::map::default_map();
  cfg.fleet = mrpp::sim::uniform_fleet(10, 0.8);
  cfg.planner = planner;
  cfg.duration = 3600.0;
  cfg.seed = 1;
  double wall = 0.0, cpu = 0.0, simulated = 0.0;
  mrpp::sim::SimulationResult last;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    last = mrpp::sim::run_simulation(cfg);
    cpu += static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    simulated += cfg.duration;
    benchmark::DoNotOptimize(last);
  }
  state.counters["sim_s_per_wall_s"] = wall > 0.0 ? simulated / wall : 0.0;
  // The same per CPU second of this process (the cores are shared: wall time includes waiting).
  state.counters["sim_s_per_cpu_s"] = cpu > 0.0 ? simulated / cpu : 0.0;
  state.counters["throughput"] = last.metrics.throughput;
  state.counters["plan_calls"] = last.metrics.plan_calls;
  state.counters["plan_us_p50"] = last.metrics.plan_us_p50;
  state.counters["collisions"] = last.metrics.collisions();
}

}  // namespace

int main(int argc, char** argv) {
  for (const auto& info : mrpp::planners::planner_registry()) {
    const std::string name = "BM_sim_1h_10_robots_default_map/" + info.name;
    benchmark::RegisterBenchmark(name.c_str(),
                                 [planner = info.name](benchmark::State& s) { run(s, planner); })
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
