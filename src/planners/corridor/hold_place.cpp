// Wide places for held robots (mrpp/planners/corridor_hold_place.hpp).

#include "mrpp/planners/corridor_hold_place.hpp"

namespace mrpp::planners {

HoldPlaces::HoldPlaces(const map::Map& m)
    : map_(&m),
      wide_(m.node_count(), 0),
      dead_(m.node_count(), 0),
      mark_(m.node_count(), 0),
      deeper_(m.node_count(), kNoNode) {
  std::vector<char> in_corridor(m.node_count(), 0), mouth(m.node_count(), 0);
  for (const map::Corridor& k : m.corridors()) {
    for (NodeId v : k.nodes) in_corridor[v] = 1;
    if (!k.dead_end_row()) continue;
    for (NodeId v : k.nodes) dead_[v] = 1;
    const bool dead_b = k.dead_at_b();  // the row runs from its mouth at end_a
    for (std::size_t i = 0; i + 1 < k.nodes.size(); ++i) {
      if (dead_b)
        deeper_[k.nodes[i]] = k.nodes[i + 1];
      else
        deeper_[k.nodes[i + 1]] = k.nodes[i];
    }
    if (k.mouth() != kNoNode) mouth[k.mouth()] = 1;
  }
  for (NodeId v = 0; v < m.node_count(); ++v) wide_[v] = !in_corridor[v] && !mouth[v];
}

}  // namespace mrpp::planners
