#pragma once
// The map's derived structure, computed once by Map::derive from the undirected adjacency
// (neighbours, degrees, edges): articulation points and corridors. Internal to the map module;
// each function reads the map only through its public accessors.

#include <vector>

#include "mrpp/map/map.hpp"

namespace mrpp::map::detail {

/// Per node, 1 when removing it disconnects its part of the undirected graph (iterative Tarjan,
/// so deep maps do not overflow the stack).
std::vector<char> find_articulation_points(const Map& m);

/// The maximal chains of nodes of undirected degree 1 or 2, in node-id order of their first
/// discovered node, each with its bounding nodes and length (see Corridor).
std::vector<Corridor> find_corridors(const Map& m);

}  // namespace mrpp::map::detail
