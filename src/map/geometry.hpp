#pragma once
// Private geometry helpers for the map module.

#include <utility>
#include <vector>

#include "mrpp/map/map.hpp"

namespace mrpp::map::detail {

/// True when segments p1-p2 and q1-q2 intersect at a point that is not an end point shared by
/// both (collinear overlaps count as intersecting).
bool segments_cross(double p1x, double p1y, double p2x, double p2y, double q1x, double q1y,
                    double q2x, double q2y);

/// Pairs (a, b), a < b, among `edges` whose segments cross away from shared end points.
std::vector<std::pair<EdgeId, EdgeId>> find_crossing_segments(const Map& m,
                                                              const std::vector<EdgeId>& edges);

}  // namespace mrpp::map::detail
