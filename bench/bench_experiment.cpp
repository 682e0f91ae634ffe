// The paper's whole grid as one benchmark: 7 planners x fleets 5-10 x 1 seed x one simulated hour
// on the embedded default map, run on 2 worker threads (`mrpp experiment --jobs 2`).
// Target: under 10 s of wall time.
#include <benchmark/benchmark.h>

#include "mrpp/experiment/runner.hpp"
#include "mrpp/map/default_map.hpp"
#include "mrpp/planners/registry.hpp"
#include "mrpp/planning/planner.hpp"

namespace {

void BM_PaperGridJobs2(benchmark::State& state) {
  mrpp::experiment::ExperimentSpec spec;
  spec.map = mrpp::map::default_map();
  for (const auto& p : mrpp::planners::planner_registry()) spec.planners.push_back(p.name);
  spec.robots = {5, 6, 7, 8, 9, 10};
  spec.seeds = {1};
  spec.duration_s = 3600.0;
  spec.jobs = static_cast<int>(state.range(0));
  std::size_t trials = 0;
  for (auto _ : state) {
    auto results = mrpp::experiment::run_experiment(spec);
    trials = results.size();
    benchmark::DoNotOptimize(results);
  }
  state.counters["trials"] = static_cast<double>(trials);
}
BENCHMARK(BM_PaperGridJobs2)->Arg(2)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
