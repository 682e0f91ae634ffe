#include "map/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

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
  if (edges.empty()) return out;
  // Cell size: the mean segment length keeps each segment in a handful of cells.
  double mean = 0.0;
  for (EdgeId e : edges) mean += m.edge(e).length;
  const double cell = std::max(mean / static_cast<double>(edges.size()), 1e-6);
  auto key = [](long long cx, long long cy) {
    return static_cast<std::uint64_t>(cx) * 0x9E3779B97F4A7C15ULL ^ static_cast<std::uint64_t>(cy);
  };
  std::unordered_map<std::uint64_t, std::vector<EdgeId>> grid;
  for (EdgeId e : edges) {
    const Node &a = m.node(m.edge(e).from), &b = m.node(m.edge(e).to);
    const long long x0 = static_cast<long long>(std::floor(std::min(a.x, b.x) / cell));
    const long long x1 = static_cast<long long>(std::floor(std::max(a.x, b.x) / cell));
    const long long y0 = static_cast<long long>(std::floor(std::min(a.y, b.y) / cell));
    const long long y1 = static_cast<long long>(std::floor(std::max(a.y, b.y) / cell));
    for (long long cx = x0; cx <= x1; ++cx) {
      for (long long cy = y0; cy <= y1; ++cy) grid[key(cx, cy)].push_back(e);
    }
  }
  for (auto& [k, bucket] : grid) {
    for (std::size_t i = 0; i < bucket.size(); ++i) {
      for (std::size_t j = i + 1; j < bucket.size(); ++j) {
        const Edge &p = m.edge(bucket[i]), &q = m.edge(bucket[j]);
        // Segments that share a node meet only at that node (or overlap along a straight chain,
        // which the graph already orders): not a crossing.
        if (p.from == q.from || p.from == q.to || p.to == q.from || p.to == q.to) continue;
        const Node &p1 = m.node(p.from), &p2 = m.node(p.to), &q1 = m.node(q.from),
                   &q2 = m.node(q.to);
        if (segments_cross(p1.x, p1.y, p2.x, p2.y, q1.x, q1.y, q2.x, q2.y))
          out.emplace_back(std::min(bucket[i], bucket[j]), std::max(bucket[i], bucket[j]));
      }
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace mrpp::map::detail
