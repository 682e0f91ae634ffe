#pragma once
// A set of nodes with O(1) insert, lookup and clear (generation stamps), sized to a map once and
// reused across planning instances without reallocating.

#include <cstdint>
#include <vector>

#include "mrpp/core/ids.hpp"

namespace mrpp::routing {

class NodeSet {
 public:
  NodeSet() = default;
  explicit NodeSet(std::size_t node_count) : stamp_(node_count, 0) {}

  void resize(std::size_t node_count) { stamp_.assign(node_count, 0), generation_ = 1; }
  void insert(NodeId n) { stamp_[n] = generation_; }
  void erase(NodeId n) { stamp_[n] = 0; }
  bool contains(NodeId n) const { return stamp_[n] == generation_; }
  /// Empties the set in O(1).
  void clear() {
    if (++generation_ == 0) {  // wrapped: reset all stamps once every 2^32 clears
      std::fill(stamp_.begin(), stamp_.end(), 0);
      generation_ = 1;
    }
  }
  std::size_t capacity() const { return stamp_.size(); }

 private:
  std::vector<std::uint32_t> stamp_;
  std::uint32_t generation_ = 1;
};

}  // namespace mrpp::routing
