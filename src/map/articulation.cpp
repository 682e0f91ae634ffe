// Articulation points of the map's undirected graph (Tarjan's low-link method, iteratively).
#include <algorithm>
#include <cstdint>

#include "map/structure.hpp"

namespace mrpp::map::detail {

std::vector<char> find_articulation_points(const Map& m) {
  const std::size_t n = m.node_count();
  std::vector<char> articulation(n, 0);
  std::vector<int> disc(n, -1), low(n, 0);
  std::vector<NodeId> parent(n, kNoNode);
  std::vector<std::uint32_t> next_child(n, 0);
  int timer = 0;
  for (NodeId root = 0; root < n; ++root) {
    if (disc[root] != -1) continue;
    int root_children = 0;
    std::vector<NodeId> stack{root};
    disc[root] = low[root] = timer++;
    while (!stack.empty()) {
      NodeId u = stack.back();
      auto nbs = m.neighbours(u);
      if (next_child[u] < nbs.size()) {
        NodeId v = nbs[next_child[u]++];
        if (disc[v] == -1) {
          parent[v] = u;
          disc[v] = low[v] = timer++;
          if (u == root) ++root_children;
          stack.push_back(v);
        } else if (v != parent[u]) {
          low[u] = std::min(low[u], disc[v]);
        }
      } else {
        stack.pop_back();
        NodeId p = parent[u];
        if (p != kNoNode) {
          low[p] = std::min(low[p], low[u]);
          if (p != root && low[u] >= disc[p]) articulation[p] = 1;
        }
      }
    }
    // The root of a search tree is an articulation point when it has two or more subtrees.
    if (root_children > 1) articulation[root] = 1;
  }
  return articulation;
}

}  // namespace mrpp::map::detail
