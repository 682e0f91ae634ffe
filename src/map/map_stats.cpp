#include "mrpp/map/map_stats.hpp"

#include <algorithm>
#include <limits>
#include <nlohmann/json.hpp>

namespace mrpp::map {

MapStats compute_stats(const Map& m) {
  MapStats s;
  s.name = m.name();
  s.nodes = m.node_count();
  s.directed_edges = m.edge_count();
  for (EdgeId e = 0; e < m.edge_count(); ++e) {
    if (m.edge(e).reverse != kNoEdge && m.edge(e).reverse > e) ++s.two_way_pairs;
  }
  s.directed_length_m = m.total_directed_length();
  s.undirected_length_m = m.total_undirected_length();
  std::size_t le2 = 0;
  for (NodeId n = 0; n < m.node_count(); ++n) {
    ++s.degree_histogram[m.undirected_degree(n)];
    if (m.undirected_degree(n) <= 2) ++le2;
  }
  s.share_degree_le2 = s.nodes ? static_cast<double>(le2) / static_cast<double>(s.nodes) : 0.0;
  s.articulation_points = m.articulation_points().size();
  s.corridors = m.corridors().size();
  for (const Corridor& c : m.corridors()) {
    if (c.length > s.longest_corridor_m) {
      s.longest_corridor_m = c.length;
      s.longest_corridor_nodes = c.nodes.size();
    }
    if (m.undirected_degree(c.nodes.front()) == 1 || m.undirected_degree(c.nodes.back()) == 1)
      ++s.dead_end_corridors;
  }
  s.crossing_pairs = m.crossing_pairs().size();
  // Weakly connected components, by union-find over edges.
  std::vector<NodeId> parent(m.node_count());
  for (NodeId n = 0; n < m.node_count(); ++n) parent[n] = n;
  auto find = [&](NodeId x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const Edge& e : m.edges()) parent[find(e.from)] = find(e.to);
  for (NodeId n = 0; n < m.node_count(); ++n) {
    if (find(n) == n) ++s.weak_components;
  }
  if (m.edge_count() > 0) {
    s.min_max_speed = std::numeric_limits<double>::infinity();
    for (const Edge& e : m.edges()) {
      s.min_max_speed = std::min(s.min_max_speed, e.max_speed);
      s.max_max_speed = std::max(s.max_max_speed, e.max_speed);
    }
  }
  return s;
}

void to_json(nlohmann::json& j, const MapStats& s) {
  nlohmann::json hist = nlohmann::json::object();
  for (auto [d, c] : s.degree_histogram) hist[std::to_string(d)] = c;
  j = {{"name", s.name},
       {"nodes", s.nodes},
       {"directed_edges", s.directed_edges},
       {"two_way_pairs", s.two_way_pairs},
       {"directed_length_m", s.directed_length_m},
       {"undirected_length_m", s.undirected_length_m},
       {"degree_histogram", hist},
       {"share_degree_le2", s.share_degree_le2},
       {"articulation_points", s.articulation_points},
       {"corridors", s.corridors},
       {"longest_corridor_m", s.longest_corridor_m},
       {"longest_corridor_nodes", s.longest_corridor_nodes},
       {"dead_end_corridors", s.dead_end_corridors},
       {"crossing_pairs", s.crossing_pairs},
       {"weak_components", s.weak_components},
       {"edge_speed_min", s.min_max_speed},
       {"edge_speed_max", s.max_max_speed}};
}

}  // namespace mrpp::map
