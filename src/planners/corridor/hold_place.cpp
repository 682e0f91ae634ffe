// Wide places for held robots (mrpp/planners/corridor_hold_place.hpp).

#include "mrpp/planners/corridor_hold_place.hpp"

namespace mrpp::planners {

HoldPlaces::HoldPlaces(const map::Map& m)
    : map_(&m), wide_(m.node_count(), 0), dead_(m.node_count(), 0), mark_(m.node_count(), 0) {
  std::vector<char> in_corridor(m.node_count(), 0), mouth(m.node_count(), 0);
  for (const map::Corridor& k : m.corridors()) {
    for (NodeId v : k.nodes) in_corridor[v] = 1;
    if (!k.dead_end_row()) continue;
    const bool dead_b = k.dead_at_b();
    for (NodeId v : k.nodes) dead_[v] = 1;
    // The mouth: the branching node the row hangs off.
    const NodeId at = dead_b ? k.end_a : k.end_b;
    if (at != kNoNode) mouth[at] = 1;
  }
  for (NodeId v = 0; v < m.node_count(); ++v) wide_[v] = !in_corridor[v] && !mouth[v];
}

}  // namespace mrpp::planners
