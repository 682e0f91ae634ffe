// Uses the installed mrpp the way another program would: the embedded map, a route and a short
// simulation with a registered planner. Prints one line; exits 1 on any disagreement.
#include <cstdio>
#include <cstring>
#include <memory>

#include "mrpp/core/version.hpp"
#include "mrpp/map/default_map.hpp"
#include "mrpp/routing/route_search.hpp"
#include "mrpp/sim/fleet.hpp"
#include "mrpp/sim/simulator.hpp"

int main() {
  if (std::strcmp(mrpp::kVersion, PACKAGE_VERSION) != 0) {
    std::fprintf(stderr, "version header says %s, package config says %s\n", mrpp::kVersion,
                 PACKAGE_VERSION);
    return 1;
  }
  const std::shared_ptr<const mrpp::map::Map> map = mrpp::map::default_map();
  mrpp::routing::RouteSearch search(*map);
  const auto route = search.shortest(0, static_cast<mrpp::NodeId>(map->node_count() - 1));
  if (!route || route->nodes.size() < 2) {
    std::fprintf(stderr, "no route across the default map\n");
    return 1;
  }
  mrpp::sim::SimulationConfig config;
  config.map = map;
  config.planner = "fragment-space-time";
  config.fleet = mrpp::sim::uniform_fleet(3, 0.8);
  config.duration = 900.0;
  const mrpp::sim::SimulationResult result = mrpp::sim::run_simulation(config);
  if (result.metrics.collisions_node + result.metrics.collisions_edge != 0 ||
      result.metrics.throughput <= 0) {
    std::fprintf(stderr, "a fragment planner run with collisions or no task done\n");
    return 1;
  }
  std::printf("mrpp %s: %zu nodes, route of %zu nodes, %d tasks done\n", mrpp::kVersion,
              map->node_count(), route->nodes.size(), result.metrics.throughput);
  return 0;
}
