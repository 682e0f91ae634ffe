#pragma once
// A parametric generator of polytunnel farm maps: blocks of long, narrow, single-track rows
// between raised tables, joined at their ends by headlands, plus a road to a packhouse.
//
// Layout (x across the rows, y along them; metres; t0-r0-c0 is at the origin):
//
//     back headland  (h1)   ===+==+==+=====+==+==+===   y = row_length + headland_offset + ...
//                              |  |  |     |  |  |
//     rows, c = nodes_per_row-1|  |  |     |  |  |      row_traversal, row_speed
//       ...                    |  |  |     |  |  |
//     rows, c = 0              |  |  |     |  |  |      y = 0
//     front headland (h0)   ===+==+==+=====+==+==+===   y = -headland_offset - k * lane_spacing
//                              tunnel 0    tunnel 1       (lane k = 0 is next to the rows)
//                                     |
//                                   road                move_base, road_speed
//                                     |
//                                 packhouse
//
// Node names (stable; every index counts from 0):
//   t<T>-r<R>-c<C>    row R of tunnel T, cell C (C = 0 at the front headland)
//   t<T>-h<H>-<R>     headland H (0 = front, 1 = back), the node at the end of row R, lane 0
//   t<T>-h<H>-<R>-l<K> the same on lane K >= 1 (further from the rows)
//   road-<I>          road nodes, I = 0 next to the headland
//   packhouse         the end of the road
// Tags: `row`, `headland`, `road`, `packhouse`. Every edge is two-way; lengths are the straight
// distances between the poses. No two edge segments cross.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "mrpp/map/map.hpp"

namespace mrpp::map {

/// How rows meet the headlands.
enum class RowEnds {
  kOpen,     ///< every row joins the front and the back headland (end-connected corridors)
  kDeadEnd,  ///< rows join only the front headland; there is no back headland
};

/// "open" or "dead-end".
std::string_view to_string(RowEnds ends);
/// Inverse of to_string; nullopt for anything else.
std::optional<RowEnds> parse_row_ends(std::string_view text);

/// Every knob of the generator. The defaults are the embedded default map (see default_map.hpp
/// and docs/polytunnel.md), modelled on the paper's farm: 414 nodes, 1056 directed edges,
/// 3600.2 m of undirected path, a short (50 m) road to the packhouse.
struct PolytunnelParams {
  std::string name = "polytunnel_farm";  ///< map name
  std::size_t tunnels = 4;               ///< >= 1
  std::size_t rows_per_tunnel = 6;       ///< >= 1
  std::size_t nodes_per_row = 13;  ///< >= 2; evenly spaced, the first and last at the row ends
  double row_length = 129.0;       ///< m, first to last node of a row, > 0
  /// m, between neighbouring rows of a tunnel, > 0; also the node spacing along the headlands.
  double row_spacing = 1.25;
  /// m, between the last row of one tunnel and the first row of the next, > 0.
  double tunnel_spacing = 3.6;
  RowEnds row_ends = RowEnds::kOpen;
  /// Parallel lanes per headland, >= 1. Lanes are joined by a rung at every node, so a headland of
  /// two lanes is a ladder: robots can pass each other there, never inside a row.
  std::size_t headland_lanes = 2;
  /// With >= 2 lanes, add one diagonal per ladder cell (lane k node i to lane k+1 node i+1): a
  /// lane change without stopping. All diagonals lean the same way, so none cross.
  bool headland_diagonals = true;
  double headland_offset = 2.0;  ///< m, from a row's end node to the nearest headland lane, > 0
  double lane_spacing = 2.0;     ///< m, between neighbouring headland lanes, > 0
  /// Road nodes between the front headland and the packhouse, >= 0. The road leaves the outermost
  /// front lane at the node of row index (total rows / 2) and runs straight away from the rows.
  std::size_t road_nodes = 5;
  double road_length = 50.0;    ///< m, from the outermost front lane to the packhouse, > 0
  double row_speed = 0.5;       ///< m/s, rows and the links from rows to the headlands, > 0
  double headland_speed = 1.0;  ///< m/s, headland lanes, rungs and diagonals, > 0
  double road_speed = 1.0;      ///< m/s, the road to the packhouse, > 0
};

/// Builds the farm described by `params`. Throws MapError("polytunnel generator", ...) naming the
/// first bad parameter (a zero count, nodes_per_row < 2, a non-positive or non-finite length or
/// speed, or more than a million nodes in total).
Map generate_polytunnel(const PolytunnelParams& params);

}  // namespace mrpp::map
