// Time windows of the Corridor Planner (mrpp/planners/corridor_time_windows.hpp).

#include <algorithm>
#include <limits>

#include "mrpp/planners/corridor_time_windows.hpp"

namespace mrpp::planners {

double step_time(const map::Map& m, const planning::RobotView& r, NodeId u, NodeId v) {
  double best = std::numeric_limits<double>::infinity();
  for (const map::Arc& a : m.arcs(u)) {
    if (a.to != v) continue;
    const double speed = std::min(r.speed(), a.max_speed);
    if (speed > 0) best = std::min(best, a.length / speed);
  }
  return best;
}

std::size_t window_prefix(const map::Map& m, const planning::RobotView& r,
                          std::span<const NodeId> way, double horizon_s, std::size_t min_nodes) {
  if (horizon_s <= 0 || way.size() <= min_nodes) return way.size();
  double t = r.remaining_time;
  std::size_t k = 1;
  for (; k < way.size(); ++k) {
    t += step_time(m, r, way[k - 1], way[k]);
    if (t > horizon_s && k >= min_nodes) break;
  }
  return k;
}

}  // namespace mrpp::planners
