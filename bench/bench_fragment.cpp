// One Fragment Planner (space-time, default parameters: pass=none, own_goal=critical,
// deferral on) planning instance in a mid-run state: 10 robots on the default map (414 nodes;
// target < 100 us) and 200 robots on a generated farm of about 10,000 nodes (target < 10 ms).
// States are built directly: robots at random distinct nodes, a third of them half way along an
// edge into their node, each with a random distinct free goal; half of them already planned for
// their task; fixed seeds.
// Three variants of the same instance:
//   warm   - one planner plans the same state again and again: nothing moved, so every route it
//            found last time is reused (the floor: grouping, critical points, fragments);
//   cold   - the planner is reset() before every instance: every robot's route is searched (the
//            ceiling: what an instance costs when the whole fleet has new tasks);
//   fresh  - a new planner every instance (also sizes its per-map buffers): the first instance of
//            a run.
// And the honest middle, in_run: every instance of a real 200-robot run (median, p95).
//
//   build-fp/bench_fragment --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <algorithm>
#include <deque>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "mid_run_state.hpp"
#include "mrpp/map/default_map.hpp"
#include "mrpp/planners/fragment.hpp"
#include "mrpp/planners/registry.hpp"
#include "mrpp/planning/planner.hpp"
#include "mrpp/routing/node_set.hpp"
#include "mrpp/routing/route_search.hpp"
#include "mrpp/sim/fleet.hpp"
#include "mrpp/sim/simulator.hpp"
#include "planner_runs.hpp"

namespace {

using mrpp::NodeId;
using mrpp::RobotId;

struct State : mrpp::bench::MidRunState {
  using MidRunState::MidRunState;

  /// What the planner's searches face in this state: robots whose empty-map shortest route
  /// enters a node another robot holds (searched again at every instance, warm cache or not),
  /// and the nodes A* expands for those filtered searches and for all empty-map ones.
  struct SearchLoad {
    double blocked = 0, unreachable = 0, expanded_filtered = 0, walked_filtered = 0,
           expanded_unreachable = 0, expanded_empty = 0;
  };
  SearchLoad search_load() const {
    SearchLoad load;
    mrpp::routing::RouteSearch rs(*map);
    mrpp::routing::NodeSet held(map->node_count());
    for (const auto& r : robots) {
      mrpp::routing::SearchOptions so;
      so.permissions = &perms;
      auto route = rs.shortest(r.at, r.goal, so);
      load.expanded_empty += static_cast<double>(rs.last_expanded());
      if (!route) continue;
      held.clear();
      for (const auto& o : robots) {
        if (o.id == r.id) continue;
        held.insert(o.at);
        if (o.leaving != mrpp::kNoNode) held.insert(o.leaving);
      }
      const bool blocked = std::any_of(route->nodes.begin() + 1, route->nodes.end(),
                                       [&](NodeId v) { return held.contains(v); });
      if (!blocked) continue;
      ++load.blocked;
      so.blocked = &held;
      const bool found = rs.shortest(r.at, r.goal, so).has_value();
      load.expanded_filtered += static_cast<double>(rs.last_expanded());
      load.walked_filtered += static_cast<double>(rs.last_skipped());
      if (!found) {
        ++load.unreachable;
        load.expanded_unreachable += static_cast<double>(rs.last_expanded());
      }
    }
    return load;
  }
};

void report(benchmark::State& state, const mrpp::map::Map& m, const State& s,
            const mrpp::planning::Plan& plan) {
  std::size_t driving = 0, driven_nodes = 0;
  for (const auto& p : plan.paths) {
    driving += p.size() >= 2;
    driven_nodes += p.size();
  }
  state.counters["nodes"] = static_cast<double>(m.node_count());
  state.counters["robots"] = static_cast<double>(s.robots.size());
  state.counters["critical"] = static_cast<double>(plan.critical.size());
  state.counters["driving"] = static_cast<double>(driving);
  state.counters["fragment_nodes"] = static_cast<double>(driven_nodes);
  const State::SearchLoad load = s.search_load();
  state.counters["blocked_routes"] = load.blocked;
  state.counters["expanded_filtered"] = load.expanded_filtered;
  state.counters["unreachable"] = load.unreachable;
  state.counters["walked_filtered"] = load.walked_filtered;
  state.counters["expanded_unreachable"] = load.expanded_unreachable;
  state.counters["expanded_empty"] = load.expanded_empty;
}

using mrpp::bench::Cache;

void run(benchmark::State& state, const mrpp::map::Map& m, std::size_t robots, unsigned seed,
         Cache cache) {
  const State s(m, robots, seed);
  const mrpp::planning::Plan last =
      mrpp::bench::plan_each_iteration(state, "fragment-space-time", s.ctx(), cache);
  report(state, m, s, last);
}

void BM_fp_default_map_10_robots_warm(benchmark::State& state) {
  run(state, *mrpp::map::default_map(), 10, 1, Cache::kWarm);
}
void BM_fp_default_map_10_robots_cold(benchmark::State& state) {
  run(state, *mrpp::map::default_map(), 10, 1, Cache::kCold);
}
void BM_fp_default_map_10_robots_fresh(benchmark::State& state) {
  run(state, *mrpp::map::default_map(), 10, 1, Cache::kFresh);
}
void BM_fp_farm_10k_200_robots_warm(benchmark::State& state) {
  run(state, *mrpp::bench::farm_10k(), 200, 2, Cache::kWarm);
}
void BM_fp_farm_10k_200_robots_cold(benchmark::State& state) {
  run(state, *mrpp::bench::farm_10k(), 200, 2, Cache::kCold);
}
void BM_fp_farm_10k_200_robots_fresh(benchmark::State& state) {
  run(state, *mrpp::bench::farm_10k(), 200, 2, Cache::kFresh);
}

// In a running simulation: 200 robots for 180 simulated seconds on the same farm (seed 1), every
// planning instance of the run. Counters: the median and 95th percentile instance (wall
// microseconds, as the simulator measures them). This is what a user's run sees: between two
// instances a robot or two have moved, so most filtered routes are reused.
void BM_fp_farm_10k_200_robots_in_run(benchmark::State& state) {
  mrpp::bench::simulate_each_iteration(
      state, mrpp::bench::run_config(mrpp::bench::farm_10k(), 200, "fragment-space-time", 180.0));
}

BENCHMARK(BM_fp_default_map_10_robots_warm)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_fp_default_map_10_robots_cold)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_fp_default_map_10_robots_fresh)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_fp_farm_10k_200_robots_warm)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_fp_farm_10k_200_robots_cold)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_fp_farm_10k_200_robots_fresh)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_fp_farm_10k_200_robots_in_run)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
