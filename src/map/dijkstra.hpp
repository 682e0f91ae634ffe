#pragma once
// Exact single-source costs over a whole map (no search state kept): the landmark tables and the
// liveness metrics' costs to a goal. Planning's searches are routing::RouteSearch.

#include <functional>
#include <limits>
#include <queue>
#include <utility>
#include <vector>

#include "mrpp/map/map.hpp"

namespace mrpp::map::detail {

/// Costs from `source` forwards along out-edges, or (forwards false) to `source` backwards along
/// in-edges, into `dist` (infinity where unreachable). `cost(EdgeId)` is an edge's cost; an edge
/// costing infinity is never taken.
template <class Cost>
void dijkstra(const Map& m, NodeId source, bool forwards, Cost&& cost, std::vector<double>& dist) {
  dist.assign(m.node_count(), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, NodeId>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  dist[source] = 0.0;
  queue.emplace(0.0, source);
  while (!queue.empty()) {
    const auto [d, u] = queue.top();
    queue.pop();
    if (d > dist[u]) continue;
    for (EdgeId e : forwards ? m.out_edges(u) : m.in_edges(u)) {
      const Edge& ed = m.edge(e);
      const NodeId v = forwards ? ed.to : ed.from;
      const double nd = d + cost(e);
      if (nd < dist[v]) {
        dist[v] = nd;
        queue.emplace(nd, v);
      }
    }
  }
}

}  // namespace mrpp::map::detail
