#pragma once
// Private geometry helpers for the map module.

#include <stdexcept>
#include <utility>
#include <vector>

#include "mrpp/map/map.hpp"

namespace mrpp::map::detail {

/// True when segments p1-p2 and q1-q2 intersect at a point that is not an end point shared by
/// both (collinear overlaps count as intersecting).
bool segments_cross(double p1x, double p1y, double p2x, double p2y, double q1x, double q1y,
                    double q2x, double q2y);

/// A map whose edges cross too much to check (see map/limits.hpp).
class CrossingLimitError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Segment pairs that may be tested, in all: kCrossingTestsBase plus kCrossingTestsPerSegment per
/// segment.
inline constexpr std::size_t kCrossingTestsBase = 4'000'000;
inline constexpr std::size_t kCrossingTestsPerSegment = 256;

/// Pairs (a, b), a < b, among `edges` whose segments cross away from shared end points, sorted.
/// Time and memory grow with the number of segments alone; throws CrossingLimitError past the
/// limits of map/limits.hpp.
std::vector<std::pair<EdgeId, EdgeId>> find_crossing_segments(const Map& m,
                                                              const std::vector<EdgeId>& edges);

}  // namespace mrpp::map::detail
