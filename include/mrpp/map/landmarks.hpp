#pragma once
// Landmark distances for route search (the ALT lower bound: A*, landmarks, triangle inequality).
// For a few landmark nodes L, the exact shortest distances L -> v and v -> L over every edge of the
// map. For any robot's sub-graph (fewer edges, blocked nodes) distances can only grow, so
//   d(v, goal) >= max_L max(d(v, L) - d(goal, L), d(L, goal) - d(L, v))
// stays a consistent lower bound. On farm maps it knows that a row must be left at one of its
// ends, which the straight-line bound does not, and route search labels several-fold fewer nodes.

#include <cstddef>
#include <limits>
#include <span>
#include <vector>

#include "mrpp/core/ids.hpp"

namespace mrpp::map {

class Map;

class Landmarks {
 public:
  /// Up to `count` landmarks chosen far apart (farthest-point order from node 0); two Dijkstra
  /// searches each. Deterministic.
  Landmarks(const Map& m, std::size_t count);

  std::size_t count() const { return count_; }
  const std::vector<NodeId>& nodes() const { return landmarks_; }

  /// Per node: for each landmark, d(L -> v) then d(v -> L); infinity where unreachable.
  std::span<const double> row(NodeId v) const {
    return {table_.data() + std::size_t{v} * 2 * count_, 2 * count_};
  }

  /// The lower bound on the distance v -> goal (metres), given goal's row.
  double lower_bound(NodeId v, std::span<const double> goal_row) const {
    const double* a = table_.data() + std::size_t{v} * 2 * count_;
    double best = 0.0;
    for (std::size_t l = 0; l < 2 * count_; l += 2) {
      // d(L,goal) - d(L,v) and d(v,L) - d(goal,L); an infinite side gives no bound (NaN or
      // +-inf are filtered by the comparisons being false).
      const double from = goal_row[l] - a[l], to = a[l + 1] - goal_row[l + 1];
      if (from > best && from != kInfinity) best = from;
      if (to > best && to != kInfinity) best = to;
    }
    return best;
  }

 private:
  static constexpr double kInfinity = std::numeric_limits<double>::infinity();
  std::size_t count_ = 0;
  std::vector<NodeId> landmarks_;
  std::vector<double> table_;
};

}  // namespace mrpp::map
