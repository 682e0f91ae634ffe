#include "mrpp/map/landmarks.hpp"

#include <algorithm>
#include <functional>
#include <queue>
#include <utility>

#include "map/dijkstra.hpp"
#include "mrpp/map/map.hpp"

namespace mrpp::map {

namespace {

// Exact distances from `source` over every edge, forwards (out-edges) or backwards (in-edges).
void dijkstra(const Map& m, NodeId source, bool forwards, std::vector<double>& dist) {
  detail::dijkstra(
      m, source, forwards, [&](EdgeId e) { return m.edge(e).length; }, dist);
}

}  // namespace

Landmarks::Landmarks(const Map& m, std::size_t count) {
  const std::size_t n = m.node_count();
  count_ = std::min(count, n);
  table_.assign(n * 2 * count_, 0.0);
  // Farthest-point order: each landmark is the node farthest from all chosen so far (nodes that
  // none of them reaches count as farthest, so every part of a disconnected map gets one).
  std::vector<double> nearest(n, std::numeric_limits<double>::infinity()), from, to;
  NodeId next = 0;
  if (count_ > 0) {
    dijkstra(m, 0, true, from);
    double far = -1.0;
    for (NodeId v = 0; v < n; ++v) {
      const double d = from[v] == std::numeric_limits<double>::infinity() ? -1.0 : from[v];
      if (d > far) far = d, next = v;
    }
  }
  for (std::size_t l = 0; l < count_; ++l) {
    landmarks_.push_back(next);
    dijkstra(m, next, true, from);
    dijkstra(m, next, false, to);
    for (NodeId v = 0; v < n; ++v) {
      table_[std::size_t{v} * 2 * count_ + 2 * l] = from[v];
      table_[std::size_t{v} * 2 * count_ + 2 * l + 1] = to[v];
      nearest[v] = std::min(nearest[v], from[v]);
    }
    double far = -1.0;
    for (NodeId v = 0; v < n; ++v) {
      if (std::find(landmarks_.begin(), landmarks_.end(), v) != landmarks_.end()) continue;
      if (nearest[v] > far) far = nearest[v], next = v;
    }
  }
}

}  // namespace mrpp::map
