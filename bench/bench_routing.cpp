// One shortest path on the embedded default map (target: under 20 microseconds), by
// distance and by time, between fixed pseudo-random node pairs.
#include <benchmark/benchmark.h>

#include <random>

#include "mrpp/map/default_map.hpp"
#include "mrpp/routing/route_search.hpp"

namespace {

void shortest_path(benchmark::State& state, mrpp::routing::CostMetric metric) {
  const mrpp::map::Map& m = *mrpp::map::default_map();
  mrpp::routing::RouteSearch search(m);
  std::mt19937 rng(42);
  std::vector<std::pair<mrpp::NodeId, mrpp::NodeId>> queries(256);
  for (auto& q : queries) {
    q = {static_cast<mrpp::NodeId>(rng() % m.node_count()),
         static_cast<mrpp::NodeId>(rng() % m.node_count())};
  }
  mrpp::routing::SearchOptions so;
  so.metric = metric;
  so.speed = 0.8;
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& [s, g] = queries[i++ % queries.size()];
    benchmark::DoNotOptimize(search.shortest(s, g, so));
  }
}

void BM_ShortestPathDefaultMapDistance(benchmark::State& state) {
  shortest_path(state, mrpp::routing::CostMetric::kDistance);
}
void BM_ShortestPathDefaultMapTime(benchmark::State& state) {
  shortest_path(state, mrpp::routing::CostMetric::kTime);
}
BENCHMARK(BM_ShortestPathDefaultMapDistance)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ShortestPathDefaultMapTime)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
