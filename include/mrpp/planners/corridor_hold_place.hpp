#pragma once
// Where a held robot of the Corridor Planner waits when it stands in a dead-end row (beyond the
// paper; docs/planners.md, "Corridor Planner", admission). Packed in its row, a held robot
// shortens the row for the admitted robots going in and, once admitted itself, must come out
// past them; so it is sent out to a wide place, as zone-controlled AGV systems send idle
// vehicles to parking spots off the lanes: a branching node (in no corridor) that is no dead-end
// row's mouth, reached over free nodes on no admitted robot's way. Where the map has none within
// reach, the robot waits in its row as before.

#include <cstddef>
#include <vector>

#include "mrpp/map/map.hpp"

namespace mrpp::planners {

/// Wide places of a map for held robots: branching nodes that are no dead-end row's mouth; and
/// the dead-end rows themselves, each node's way deeper in (where a held robot packs in instead).
class HoldPlaces {
 public:
  HoldPlaces() = default;
  explicit HoldPlaces(const map::Map& m);
  bool wide(NodeId v) const { return v < wide_.size() && wide_[v] != 0; }
  /// Is v a node of a dead-end row?
  bool in_dead_end(NodeId v) const { return v < dead_.size() && dead_[v] != 0; }
  /// The next node of v's dead-end row towards its dead end (kNoNode: none, or v in no row).
  NodeId deeper(NodeId v) const { return v < deeper_.size() ? deeper_[v] : kNoNode; }
  /// deeper() for every node, indexed by node id.
  const std::vector<NodeId>& deeper_nodes() const { return deeper_; }
  /// The nearest wide place from `from` (breadth-first over nodes `free(v)` allows, at most
  /// `max_nodes` visited), kNoNode if none.
  template <class Free>
  NodeId nearest(NodeId from, Free free, std::size_t max_nodes) {
    for (NodeId v : seen_) mark_[v] = 0;
    seen_.clear();
    seen_.push_back(from);
    mark_[from] = 1;
    for (std::size_t i = 0; i < seen_.size() && seen_.size() <= max_nodes; ++i) {
      for (NodeId w : map_->neighbours(seen_[i])) {
        if (mark_[w] || !free(w)) continue;
        if (wide(w)) return w;
        mark_[w] = 1;
        seen_.push_back(w);
      }
    }
    return kNoNode;
  }

 private:
  const map::Map* map_ = nullptr;
  std::vector<char> wide_, dead_, mark_;
  std::vector<NodeId> deeper_;
  std::vector<NodeId> seen_;
};

}  // namespace mrpp::planners
