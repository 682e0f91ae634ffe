// The Corridor Planner's stall timeout from its map (mrpp/planners/corridor.hpp,
// CorridorOptions::stall_from_corridors).
//
// Spatial deferral counts a robot standing still behind others for stall_timeout_s as stalled
// and moves or prioritises someone. Under corridor grants a robot at the mouth of a through row
// waits, by design, for the convoy going the other way to drive out; that takes up to the time
// to drive the row, minutes on long rows at row speed. A stall shorter than that is a false
// alarm, and each one sends robots round and out of order (measured in docs/results.md, Corridor
// Planner, open farms). So the timeout is at least the longest drive through a through corridor.

#include <algorithm>
#include <optional>

#include "mrpp/planners/corridor.hpp"

namespace mrpp::planners {

namespace {
// Seconds to drive u -> v at the edge's speed limit (0 if none; a map has at most one such edge
// and every speed limit is positive, MapBuilder::build).
double edge_time(const map::Map& m, NodeId u, NodeId v) {
  const std::optional<EdgeId> e = m.find_edge(u, v);
  return e ? m.edge(*e).length / m.edge(*e).max_speed : 0.0;
}
}  // namespace

double longest_through_corridor_drive_s(const map::Map& m) {
  double longest = 0.0;
  for (const map::Corridor& k : m.corridors()) {
    // Dead ends (entered and left by one end) and loops hold no convoys going through.
    const bool dead = k.dead_at_a() || k.dead_at_b();
    if (dead || k.end_a == k.end_b || k.end_a == kNoNode || k.end_b == kNoNode) continue;
    double t = edge_time(m, k.end_a, k.nodes.front()) + edge_time(m, k.nodes.back(), k.end_b);
    for (std::size_t i = 0; i + 1 < k.nodes.size(); ++i)
      t += edge_time(m, k.nodes[i], k.nodes[i + 1]);
    longest = std::max(longest, t);
  }
  return longest;
}

}  // namespace mrpp::planners
