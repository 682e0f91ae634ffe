#include "mrpp/routing/route_search.hpp"

#include <algorithm>
#include <cmath>

namespace mrpp::routing {

RouteSearch::RouteSearch(const map::Map& m) : map_(&m), labels_(m.node_count()) {}

std::optional<Route> RouteSearch::shortest(NodeId start, NodeId goal,
                                           const SearchOptions& options) {
  const map::Map& m = *map_;
  expanded_ = 0;
  if (start >= m.node_count() || goal >= m.node_count()) return std::nullopt;
  if (options.blocked && goal != start && options.blocked->contains(goal)) return std::nullopt;
  if (++generation_ == 0) {
    for (Label& l : labels_) l.seen = l.closed = 0;
    generation_ = 1;
  }
  const bool by_time = options.metric == CostMetric::kTime;
  // Admissible: straight line at the fastest speed any edge allows this robot.
  const double h_speed = by_time ? std::min(options.speed, m.max_edge_speed()) : 1.0;
  const map::Point gp = m.position(goal);
  auto h = [&](NodeId n) {
    const map::Point& a = m.position(n);
    const double dx = a.x - gp.x, dy = a.y - gp.y;  // sqrt, not hypot: this is the hot loop
    return std::sqrt(dx * dx + dy * dy) / h_speed;
  };
  // Min-heap on f, ties broken by larger g (deeper first), then node id: deterministic.
  auto worse = [](const QueueItem& a, const QueueItem& b) {
    if (a.f != b.f) return a.f > b.f;
    if (a.g != b.g) return a.g < b.g;
    return a.node > b.node;
  };
  const EdgePermissions* permissions = options.permissions;
  const NodeSet* blocked = options.blocked;
  heap_.clear();
  labels_[start] = {0.0, kNoNode, generation_, 0};
  heap_.push_back({h(start), 0.0, start});
  bool found = false;
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), worse);
    const QueueItem item = heap_.back();
    heap_.pop_back();
    const NodeId u = item.node;
    Label& lu = labels_[u];
    if (lu.closed == generation_ || item.g > lu.g) continue;
    lu.closed = generation_;
    ++expanded_;
    if (u == goal) {
      found = true;
      break;
    }
    for (const map::Arc& arc : m.arcs(u)) {
      if (permissions && !permissions->allows(arc.edge)) continue;
      const NodeId v = arc.to;
      if (blocked && blocked->contains(v)) continue;
      Label& lv = labels_[v];
      if (lv.closed == generation_) continue;
      const double cost =
          by_time ? arc.length / std::min(options.speed, arc.max_speed) : arc.length;
      const double ng = item.g + cost;
      if (lv.seen != generation_ || ng < lv.g) {
        lv = {ng, u, generation_, 0};
        heap_.push_back({ng + h(v), ng, v});
        std::push_heap(heap_.begin(), heap_.end(), worse);
      }
    }
  }
  if (!found) return std::nullopt;
  Route r;
  for (NodeId n = goal; n != kNoNode; n = labels_[n].parent) r.nodes.push_back(n);
  std::reverse(r.nodes.begin(), r.nodes.end());
  for (std::size_t i = 1; i < r.nodes.size(); ++i) {
    const map::Edge& ed = m.edge(*m.find_edge(r.nodes[i - 1], r.nodes[i]));
    r.length += ed.length;
    r.time += traversal_time(ed, options.speed);
  }
  return r;
}

double route_prefix_distance(const map::Map& m, std::span<const NodeId> route, NodeId v) {
  double d = 0.0;
  for (std::size_t i = 0; i < route.size(); ++i) {
    if (route[i] == v) return d;
    if (i + 1 < route.size()) d += m.edge(*m.find_edge(route[i], route[i + 1])).length;
  }
  return std::numeric_limits<double>::infinity();
}

double route_prefix_time(const map::Map& m, std::span<const NodeId> route, NodeId v, double speed) {
  double t = 0.0;
  for (std::size_t i = 0; i < route.size(); ++i) {
    if (route[i] == v) return t;
    if (i + 1 < route.size())
      t += traversal_time(m.edge(*m.find_edge(route[i], route[i + 1])), speed);
  }
  return std::numeric_limits<double>::infinity();
}

double route_length(const map::Map& m, std::span<const NodeId> route) {
  double d = 0.0;
  for (std::size_t i = 1; i < route.size(); ++i)
    d += m.edge(*m.find_edge(route[i - 1], route[i])).length;
  return d;
}

}  // namespace mrpp::routing
