#pragma once
// Summary statistics of a map, as `mrpp map info` shows them.

#include <map>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "mrpp/map/map.hpp"

namespace mrpp::map {

struct MapStats {
  std::string name;
  std::size_t nodes = 0;
  std::size_t directed_edges = 0;
  std::size_t two_way_pairs = 0;     ///< edges whose reverse exists, counted once per pair
  double directed_length_m = 0.0;    ///< sum over directed edges
  double undirected_length_m = 0.0;  ///< each two-way pair counted once
  std::map<int, std::size_t> degree_histogram;  ///< undirected degree -> node count
  double share_degree_le2 = 0.0;                ///< fraction of nodes of undirected degree <= 2
  std::size_t articulation_points = 0;
  std::size_t corridors = 0;
  double longest_corridor_m = 0.0;
  std::size_t longest_corridor_nodes = 0;
  std::size_t dead_end_corridors = 0;  ///< corridors with a dead end (end node of degree 1)
  std::size_t crossing_pairs = 0;
  std::size_t weak_components = 0;
  double min_max_speed = 0.0, max_max_speed = 0.0;  ///< range of edge speed limits, m/s
};

MapStats compute_stats(const Map& m);

/// The JSON object `mrpp map info --json` prints (keys sorted; the degree histogram's keys are
/// the degrees as text). The Python module's Map.info() returns the same.
void to_json(nlohmann::json& j, const MapStats& s);

}  // namespace mrpp::map
