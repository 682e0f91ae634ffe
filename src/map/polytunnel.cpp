#include "mrpp/map/polytunnel.hpp"

#include <fmt/format.h>
#include <cmath>
#include <cstdint>
#include <vector>

#include "mrpp/core/enum_names.hpp"
#include "mrpp/core/error.hpp"

namespace mrpp::map {

namespace {

constexpr const char* kSource = "polytunnel generator";
// Far beyond any farm; keeps a typo (an extra zero or three) from exhausting memory.
constexpr std::uint64_t kMaxNodes = 1'000'000;

[[noreturn]] void bad(const std::string& what) {
  throw MapError(kSource, what);
}

void require_count(std::size_t value, std::size_t min, const char* field) {
  if (value < min) bad(fmt::format("{} must be at least {} (got {})", field, min, value));
  if (value > kMaxNodes)
    bad(fmt::format("{} must be at most {} (got {})", field, kMaxNodes, value));
}

void require_positive(double value, const char* field, const char* unit) {
  if (!std::isfinite(value) || !(value > 0.0))
    bad(fmt::format("{} must be a positive number of {} (got {})", field, unit, value));
}

void validate(const PolytunnelParams& p) {
  require_count(p.tunnels, 1, "tunnels");
  require_count(p.rows_per_tunnel, 1, "rows_per_tunnel");
  require_count(p.nodes_per_row, 2, "nodes_per_row");
  require_count(p.headland_lanes, 1, "headland_lanes");
  require_count(p.road_nodes, 0, "road_nodes");
  require_positive(p.row_length, "row_length", "metres");
  require_positive(p.row_spacing, "row_spacing", "metres");
  require_positive(p.tunnel_spacing, "tunnel_spacing", "metres");
  require_positive(p.headland_offset, "headland_offset", "metres");
  require_positive(p.lane_spacing, "lane_spacing", "metres");
  require_positive(p.road_length, "road_length", "metres");
  require_positive(p.row_speed, "row_speed", "m/s");
  require_positive(p.headland_speed, "headland_speed", "m/s");
  require_positive(p.road_speed, "road_speed", "m/s");
  // Each count is <= 1e6, so these products fit in 64 bits.
  const std::uint64_t rows = std::uint64_t{p.tunnels} * p.rows_per_tunnel;
  const std::uint64_t headlands = p.row_ends == RowEnds::kOpen ? 2 : 1;
  const std::uint64_t total =
      rows * p.nodes_per_row + headlands * p.headland_lanes * rows + p.road_nodes + 1;
  if (total > kMaxNodes)
    bad(
        fmt::format("the farm would have {} nodes, more than {}: reduce tunnels, rows_per_tunnel, "
                    "nodes_per_row, headland_lanes or road_nodes",
                    total, kMaxNodes));
}

std::string row_node(std::size_t t, std::size_t r, std::size_t c) {
  return fmt::format("t{}-r{}-c{}", t, r, c);
}

std::string headland_node(std::size_t t, std::size_t r, std::size_t side, std::size_t lane) {
  return lane == 0 ? fmt::format("t{}-h{}-{}", t, side, r)
                   : fmt::format("t{}-h{}-{}-l{}", t, side, r, lane);
}

constexpr EnumName<RowEnds> kRowEndsNames[] = {{RowEnds::kOpen, "open"},
                                               {RowEnds::kDeadEnd, "dead-end"}};

}  // namespace

std::string_view to_string(RowEnds ends) {
  return enum_name(kRowEndsNames, ends, "open");
}

std::optional<RowEnds> parse_row_ends(std::string_view text) {
  return enum_from_name(kRowEndsNames, text);
}

Map generate_polytunnel(const PolytunnelParams& p) {
  validate(p);
  MapBuilder b(kSource);
  b.set_name(p.name);

  const std::size_t total_rows = p.tunnels * p.rows_per_tunnel;
  // Rows in global order (tunnel-major), with their tunnel, index in the tunnel and x position.
  struct RowPos {
    std::size_t tunnel, row;
    double x;
  };
  std::vector<RowPos> rows;
  rows.reserve(total_rows);
  for (std::size_t t = 0; t < p.tunnels; ++t) {
    for (std::size_t r = 0; r < p.rows_per_tunnel; ++r) {
      // Multiply instead of accumulating so positions do not drift on large farms.
      const double x =
          static_cast<double>(t) *
              (static_cast<double>(p.rows_per_tunnel - 1) * p.row_spacing + p.tunnel_spacing) +
          static_cast<double>(r) * p.row_spacing;
      rows.push_back({t, r, x});
    }
  }

  EdgeSpec row_edge;
  row_edge.action = "row_traversal";
  row_edge.max_speed = p.row_speed;
  EdgeSpec headland_edge;
  headland_edge.action = "move_base";
  headland_edge.max_speed = p.headland_speed;
  EdgeSpec road_edge;
  road_edge.action = "move_base";
  road_edge.max_speed = p.road_speed;

  // Rows: evenly spaced cells from y = 0 to y = row_length, a single-track chain.
  const double cell_step = p.row_length / static_cast<double>(p.nodes_per_row - 1);
  for (const RowPos& rp : rows) {
    for (std::size_t c = 0; c < p.nodes_per_row; ++c) {
      const double y = c + 1 == p.nodes_per_row ? p.row_length : static_cast<double>(c) * cell_step;
      b.add_node(row_node(rp.tunnel, rp.row, c), rp.x, y, {"row"});
    }
    for (std::size_t c = 0; c + 1 < p.nodes_per_row; ++c)
      b.add_two_way_edge(row_node(rp.tunnel, rp.row, c), row_node(rp.tunnel, rp.row, c + 1),
                         row_edge);
  }

  // Headlands: lanes of one node per row end, spanning every tunnel. Side 0 (front) lies at
  // y < 0, side 1 (back) at y > row_length; lane 0 is next to the rows.
  const std::size_t sides = p.row_ends == RowEnds::kOpen ? 2 : 1;
  for (std::size_t side = 0; side < sides; ++side) {
    const double sign = side == 0 ? -1.0 : 1.0;
    const double base = side == 0 ? 0.0 : p.row_length;
    for (std::size_t lane = 0; lane < p.headland_lanes; ++lane) {
      const double y =
          base + sign * (p.headland_offset + static_cast<double>(lane) * p.lane_spacing);
      for (const RowPos& rp : rows)
        b.add_node(headland_node(rp.tunnel, rp.row, side, lane), rp.x, y, {"headland"});
    }
    for (std::size_t i = 0; i < total_rows; ++i) {
      const RowPos& rp = rows[i];
      // The row joins lane 0: the link is still inside the narrow row, so it keeps the row's
      // action and speed.
      const std::size_t end_cell = side == 0 ? 0 : p.nodes_per_row - 1;
      b.add_two_way_edge(row_node(rp.tunnel, rp.row, end_cell),
                         headland_node(rp.tunnel, rp.row, side, 0), row_edge);
      for (std::size_t lane = 0; lane < p.headland_lanes; ++lane) {
        const std::string here = headland_node(rp.tunnel, rp.row, side, lane);
        if (i + 1 < total_rows) {
          const RowPos& next = rows[i + 1];
          b.add_two_way_edge(here, headland_node(next.tunnel, next.row, side, lane), headland_edge);
          if (p.headland_diagonals && lane + 1 < p.headland_lanes)
            b.add_two_way_edge(here, headland_node(next.tunnel, next.row, side, lane + 1),
                               headland_edge);
        }
        if (lane + 1 < p.headland_lanes)
          b.add_two_way_edge(here, headland_node(rp.tunnel, rp.row, side, lane + 1), headland_edge);
      }
    }
  }

  // Road: straight away from the rows, from the middle of the outermost front lane.
  const RowPos& junction_row = rows[total_rows / 2];
  const std::string junction =
      headland_node(junction_row.tunnel, junction_row.row, 0, p.headland_lanes - 1);
  const double road_y0 =
      -(p.headland_offset + static_cast<double>(p.headland_lanes - 1) * p.lane_spacing);
  const double road_step = p.road_length / static_cast<double>(p.road_nodes + 1);
  std::string prev = junction;
  for (std::size_t i = 0; i < p.road_nodes; ++i) {
    std::string name = fmt::format("road-{}", i);
    b.add_node(name, junction_row.x, road_y0 - static_cast<double>(i + 1) * road_step, {"road"});
    b.add_two_way_edge(prev, name, road_edge);
    prev = std::move(name);
  }
  b.add_node("packhouse", junction_row.x, road_y0 - p.road_length, {"packhouse"});
  b.add_two_way_edge(prev, "packhouse", road_edge);

  return std::move(b).build();
}

}  // namespace mrpp::map
