#pragma once
// Strongly connected components of a robot's permissible sub-graph: tasks are drawn only inside
// the component a robot starts in, so it can always reach its goal and leave it again.

#include <vector>

#include "mrpp/map/map.hpp"
#include "mrpp/routing/permissions.hpp"

namespace mrpp::routing {

/// Component id per node (0-based, dense). `permissions` null: every edge.
std::vector<int> strongly_connected_components(const map::Map& m,
                                               const EdgePermissions* permissions = nullptr);

}  // namespace mrpp::routing
