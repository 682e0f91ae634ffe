#include "map/geometry.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "mrpp/map/limits.hpp"

namespace mrpp::map::detail {

namespace {

constexpr double kEps = 1e-9;

int orientation(double ax, double ay, double bx, double by, double cx, double cy) {
  const double v = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
  if (v > kEps) return 1;
  if (v < -kEps) return -1;
  return 0;
}

bool on_segment(double ax, double ay, double bx, double by, double px, double py) {
  return std::min(ax, bx) - kEps <= px && px <= std::max(ax, bx) + kEps &&
         std::min(ay, by) - kEps <= py && py <= std::max(ay, by) + kEps;
}

}  // namespace

bool segments_cross(double p1x, double p1y, double p2x, double p2y, double q1x, double q1y,
                    double q2x, double q2y) {
  const int o1 = orientation(p1x, p1y, p2x, p2y, q1x, q1y);
  const int o2 = orientation(p1x, p1y, p2x, p2y, q2x, q2y);
  const int o3 = orientation(q1x, q1y, q2x, q2y, p1x, p1y);
  const int o4 = orientation(q1x, q1y, q2x, q2y, p2x, p2y);
  if (o1 != o2 && o3 != o4 && o1 != 0 && o2 != 0 && o3 != 0 && o4 != 0) return true;
  if (o1 == 0 && on_segment(p1x, p1y, p2x, p2y, q1x, q1y)) return true;
  if (o2 == 0 && on_segment(p1x, p1y, p2x, p2y, q2x, q2y)) return true;
  if (o3 == 0 && on_segment(q1x, q1y, q2x, q2y, p1x, p1y)) return true;
  if (o4 == 0 && on_segment(q1x, q1y, q2x, q2y, p2x, p2y)) return true;
  return false;
}

std::vector<std::pair<EdgeId, EdgeId>> find_crossing_segments(const Map& m,
                                                              const std::vector<EdgeId>& edges) {
  std::vector<std::pair<EdgeId, EdgeId>> out;
  const std::size_t n = edges.size();
  if (n < 2) return out;
  // Everything below is sized by the segments as drawn (their end points), never by the lengths
  // a file claims for its edges, and is bounded by the number of segments.
  struct Box {
    double x0, y0, x1, y1;
    std::uint64_t ix0 = 0, iy0 = 0, ix1 = 0, iy1 = 0;  // cells covered
  };
  std::vector<Box> boxes(n);
  double min_x = std::numeric_limits<double>::infinity(), min_y = min_x;
  double max_x = -min_x, max_y = -min_x;
  std::vector<double> extents(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Edge& e = m.edge(edges[i]);
    const Node &a = m.node(e.from), &b = m.node(e.to);
    boxes[i] = {std::min(a.x, b.x), std::min(a.y, b.y), std::max(a.x, b.x), std::max(a.y, b.y)};
    min_x = std::min(min_x, boxes[i].x0);
    min_y = std::min(min_y, boxes[i].y0);
    max_x = std::max(max_x, boxes[i].x1);
    max_y = std::max(max_y, boxes[i].y1);
    extents[i] = std::max(boxes[i].x1 - boxes[i].x0, boxes[i].y1 - boxes[i].y0);
  }
  // Cell size: the median segment extent keeps a typical segment in a few cells; at least
  // span / 2^20, so cell indices stay small integers; doubled until all segments together cover
  // at most kCellsPerSegment cells each on average (reached at the latest when one cell spans
  // the map: then a segment covers at most 4).
  const double span = std::max(max_x - min_x, max_y - min_y);
  std::nth_element(extents.begin(), extents.begin() + static_cast<std::ptrdiff_t>(n / 2),
                   extents.end());
  double cell = std::max(extents[n / 2], span / double(1 << 20));
  if (!(cell > 0.0)) cell = 1.0;  // every segment is one point
  constexpr std::uint64_t kCellsPerSegment = 8;
  const std::uint64_t cell_budget = kCellsPerSegment * n;
  auto index = [&](double v, double origin) {
    return static_cast<std::uint64_t>(std::floor((v - origin) / cell));
  };
  for (;;) {
    std::uint64_t covered = 0;
    for (Box& b : boxes) {
      b.ix0 = index(b.x0, min_x);
      b.ix1 = index(b.x1, min_x);
      b.iy0 = index(b.y0, min_y);
      b.iy1 = index(b.y1, min_y);
      covered += (b.ix1 - b.ix0 + 1) * (b.iy1 - b.iy0 + 1);
      if (covered > cell_budget) break;
    }
    if (covered <= cell_budget) break;
    cell *= 2.0;
  }
  // (cell, segment) entries sorted by cell: each run of equal cells is one bucket.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> entries;
  entries.reserve(cell_budget);
  for (std::uint32_t i = 0; i < n; ++i) {
    const Box& b = boxes[i];
    for (std::uint64_t cx = b.ix0; cx <= b.ix1; ++cx) {
      for (std::uint64_t cy = b.iy0; cy <= b.iy1; ++cy) entries.emplace_back((cx << 21) | cy, i);
    }
  }
  std::sort(entries.begin(), entries.end());

  const std::size_t test_budget = kCrossingTestsBase + kCrossingTestsPerSegment * n;
  const std::size_t pair_budget = kCrossingPairsBase + kCrossingPairsPerSegment * n;
  std::size_t tests = 0;
  for (std::size_t begin = 0; begin < entries.size();) {
    std::size_t end = begin;
    while (end < entries.size() && entries[end].first == entries[begin].first) ++end;
    const std::uint64_t cx = entries[begin].first >> 21,
                        cy = entries[begin].first & ((1u << 21) - 1);
    for (std::size_t i = begin; i < end; ++i) {
      for (std::size_t j = i + 1; j < end; ++j) {
        if (++tests > test_budget) {
          throw CrossingLimitError(fmt::format(
              "too many edges lie across one another to check them for crossings (more than {} "
              "pairs of segments share a grid cell); is this several maps stacked on one another?",
              test_budget));
        }
        const Box &bi = boxes[entries[i].second], &bj = boxes[entries[j].second];
        // Test each pair once: in the first cell (lowest x, then y index) both boxes cover.
        if (cx != std::max(bi.ix0, bj.ix0) || cy != std::max(bi.iy0, bj.iy0)) continue;
        const EdgeId a = edges[entries[i].second], b = edges[entries[j].second];
        const Edge &p = m.edge(a), &q = m.edge(b);
        // Segments that share a node meet only at that node (or overlap along a straight chain,
        // which the graph already orders): not a crossing.
        if (p.from == q.from || p.from == q.to || p.to == q.from || p.to == q.to) continue;
        const Node &p1 = m.node(p.from), &p2 = m.node(p.to), &q1 = m.node(q.from),
                   &q2 = m.node(q.to);
        if (!segments_cross(p1.x, p1.y, p2.x, p2.y, q1.x, q1.y, q2.x, q2.y)) continue;
        out.emplace_back(std::min(a, b), std::max(a, b));
        if (out.size() > pair_budget) {
          throw CrossingLimitError(
              fmt::format("more than {} pairs of edges cross (at most {} per edge on average are "
                          "allowed); is this several maps stacked on one another?",
                          pair_budget, kCrossingPairsPerSegment));
        }
      }
    }
    begin = end;
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace mrpp::map::detail
