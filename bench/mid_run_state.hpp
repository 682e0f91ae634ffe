#pragma once
// A realistic mid-run planning state, built directly for the planner benchmarks: robots at random
// distinct nodes, a third of them half way along an edge into their node, each with a random
// distinct free goal, half of them already planned for their task. Fixed seed.

#include <fmt/format.h>
#include <memory>

#include <algorithm>
#include <deque>
#include <random>
#include <string>
#include <vector>

#include "mrpp/map/map.hpp"
#include "mrpp/map/polytunnel.hpp"
#include "mrpp/planning/planner.hpp"
#include "mrpp/routing/permissions.hpp"

namespace mrpp::bench {

using mrpp::NodeId;
using mrpp::RobotId;

struct MidRunState {
  const mrpp::map::Map* map;
  mrpp::routing::EdgePermissions perms;
  mrpp::routing::RobotProfile profile;
  std::deque<std::string> names;
  std::vector<mrpp::planning::RobotView> robots;

  MidRunState(const mrpp::map::Map& m, std::size_t n, unsigned seed)
      : map(&m), perms(mrpp::routing::EdgePermissions::all(m)) {
    std::mt19937 rng(seed);
    std::vector<NodeId> nodes(m.node_count());
    for (NodeId v = 0; v < nodes.size(); ++v) nodes[v] = v;
    std::shuffle(nodes.begin(), nodes.end(), rng);
    std::vector<char> taken(m.node_count(), 0);
    for (std::size_t i = 0; i < n; ++i) taken[nodes[i]] = 1;
    robots.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      auto& r = robots[i];
      names.push_back(fmt::format("r{}", i));
      r.id = static_cast<RobotId>(i);
      r.name = &names.back();
      r.profile = &profile;
      r.permissions = &perms;
      r.at = nodes[i];
      r.planned_for_task = rng() % 2 == 0;
      if (rng() % 3 == 0) {  // on an edge from a free neighbour, half way along
        for (NodeId nb : m.neighbours(r.at)) {
          auto e = m.find_edge(nb, r.at);
          if (taken[nb] || !e) continue;
          r.leaving = nb;
          taken[nb] = 1;
          r.remaining_length = m.edge(*e).length / 2;
          r.remaining_time = r.remaining_length / std::min(profile.speed, m.edge(*e).max_speed);
          break;
        }
      }
    }
    std::size_t next = n;
    for (auto& r : robots) {
      while (taken[nodes[next]]) ++next;
      r.goal = nodes[next++];
    }
  }
  mrpp::planning::PlanningContext ctx() const { return {map, 0.0, robots}; }
};

/// The benchmarks' generated farms: `tunnels` tunnels x 20 rows x 46 nodes (460 m rows) with
/// two-lane headlands.
inline mrpp::map::Map bench_farm(const char* name, std::size_t tunnels) {
  mrpp::map::PolytunnelParams p;
  p.name = name;
  p.tunnels = tunnels;
  p.rows_per_tunnel = 20;
  p.nodes_per_row = 46;
  p.row_length = 460.0;
  return mrpp::map::generate_polytunnel(p);
}

/// The benchmarks' large farm: 10 tunnels, 10,006 nodes. Built once.
inline std::shared_ptr<const mrpp::map::Map> farm_10k() {
  static const auto m = std::make_shared<const mrpp::map::Map>(bench_farm("farm_10k", 10));
  return m;
}

/// The scale ladder's largest farm: 50 tunnels, 50,006 nodes. Built once.
inline std::shared_ptr<const mrpp::map::Map> farm_50k() {
  static const auto m = std::make_shared<const mrpp::map::Map>(bench_farm("farm_50k", 50));
  return m;
}

}  // namespace mrpp::bench
