// One PBS planning instance in a mid-run state: 10 robots on the default map (414 nodes), and 200
// robots on a generated farm of about 10,000 nodes. The states are built directly (running the
// simulator for a while is not possible from outside): robots at random distinct nodes, a third
// of them on an edge into their node, each with a random distinct free goal; fixed seeds.
//
//   build-pbs/bench_pbs --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <algorithm>
#include <deque>
#include <random>
#include <string>
#include <vector>

#include "mid_run_state.hpp"
#include "mrpp/map/default_map.hpp"
#include "mrpp/planners/pbs.hpp"

namespace {

using mrpp::NodeId;
using mrpp::RobotId;

using State = mrpp::bench::MidRunState;

// state.range(0): max_attempts (1: the root candidate alone, i.e. the cost of routing everyone
// once).
void run(benchmark::State& state, const mrpp::map::Map& m, std::size_t robots, unsigned seed) {
  const State s(m, robots, seed);
  mrpp::planners::PbsPlanner pbs(
      mrpp::planners::PbsParams{.max_attempts = static_cast<int>(state.range(0))});
  const auto ctx = s.ctx();
  for (auto _ : state) benchmark::DoNotOptimize(pbs.plan(ctx));
  const auto& st = pbs.last_stats();
  state.counters["nodes"] = static_cast<double>(m.node_count());
  state.counters["attempts"] = st.attempts;
  state.counters["conflicts_left"] = st.conflicts;
  state.counters["made_to_wait"] = static_cast<double>(st.made_to_wait.size());
  state.counters["fails"] = st.fails;
  state.counters["unavoidable_fails"] = st.unavoidable_fails;
}

void BM_pbs_default_map_10_robots(benchmark::State& state) {
  run(state, *mrpp::map::default_map(), 10, 1);
}
BENCHMARK(BM_pbs_default_map_10_robots)
    ->Arg(mrpp::planners::PbsParams{}.max_attempts)
    ->Arg(1)
    ->Unit(benchmark::kMicrosecond);

void BM_pbs_farm_10k_200_robots(benchmark::State& state) {
  run(state, *mrpp::bench::farm_10k(), 200, 2);
}
BENCHMARK(BM_pbs_farm_10k_200_robots)
    ->Arg(mrpp::planners::PbsParams{}.max_attempts)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
