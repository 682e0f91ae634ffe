#pragma once
// A fewest-hops path by breadth-first search: the independent oracle the corridor tests use for a
// robot's way on small random maps (the planners' own route search is what they test).

#include <algorithm>
#include <queue>
#include <vector>

#include "mrpp/map/map.hpp"

namespace mrpp::test {

/// Fewest-hops path from `from` to `to` (both included); `to` must be reachable.
inline std::vector<NodeId> bfs_path(const map::Map& m, NodeId from, NodeId to) {
  std::vector<NodeId> parent(m.node_count(), kNoNode);
  std::queue<NodeId> q;
  q.push(from);
  parent[from] = from;
  while (!q.empty()) {
    const NodeId u = q.front();
    q.pop();
    if (u == to) break;
    for (const auto& a : m.arcs(u)) {
      if (parent[a.to] == kNoNode) {
        parent[a.to] = u;
        q.push(a.to);
      }
    }
  }
  std::vector<NodeId> path;
  for (NodeId x = to; x != from; x = parent[x]) path.push_back(x);
  path.push_back(from);
  std::reverse(path.begin(), path.end());
  return path;
}

}  // namespace mrpp::test
