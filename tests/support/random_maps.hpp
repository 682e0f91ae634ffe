#pragma once
// Small random connected maps for property tests against brute force: a random tree (so dead-end
// rows and branching nodes) with a few random chords (so through corridors and loops).

#include <fmt/format.h>

#include <algorithm>
#include <random>
#include <set>
#include <string>
#include <utility>

#include "mrpp/map/map.hpp"

namespace mrpp::test {

/// Nodes n0, n1, ... (min_nodes to max_nodes of them, 3 m apart on a grid four wide), two-way
/// edges: each node after n0 joins a random earlier one, then 0 to max_chords random chords.
inline map::Map random_tree_map(std::mt19937& rng, const std::string& name, int min_nodes,
                                int max_nodes, int max_chords) {
  const int n = std::uniform_int_distribution<int>(min_nodes, max_nodes)(rng);
  map::MapBuilder b(name);
  for (int i = 0; i < n; ++i) b.add_node(fmt::format("n{}", i), 3.0 * (i % 4), 3.0 * (i / 4));
  std::set<std::pair<int, int>> edges;
  for (int i = 1; i < n; ++i) edges.insert({std::uniform_int_distribution<int>(0, i - 1)(rng), i});
  const int chords = std::uniform_int_distribution<int>(0, max_chords)(rng);
  for (int k = 0; k < chords; ++k) {
    const int i = std::uniform_int_distribution<int>(0, n - 1)(rng);
    const int j = std::uniform_int_distribution<int>(0, n - 1)(rng);
    if (i != j) edges.insert({std::min(i, j), std::max(i, j)});
  }
  for (auto [i, j] : edges) b.add_two_way_edge(fmt::format("n{}", i), fmt::format("n{}", j));
  return std::move(b).build();
}

}  // namespace mrpp::test
