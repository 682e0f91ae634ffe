#pragma once
// Time windows of the Corridor Planner (beyond the paper; docs/planners.md, "Corridor Planner",
// time windows): a robot reserves the nodes of its way, and asks for the corridors on it, only
// as far as it drives within a window of `horizon_s` seconds from now, timed by its speed and
// the edges' speed limits. Whatever lies later on its way stays free for robots that pass
// before it gets there: another robot may cross a headland node it will only reach in a minute,
// or go through a corridor the other way and be out before it comes.

#include <span>

#include "mrpp/map/map.hpp"
#include "mrpp/planning/planner.hpp"

namespace mrpp::planners {

/// Seconds robot `r` needs to drive the edge u -> v: its length over the lower of the robot's
/// speed and the edge's limit (the shortest such edge when there are several; infinity when
/// there is none).
double step_time(const map::Map& m, const planning::RobotView& r, NodeId u, NodeId v);

/// How many leading nodes of `way` (way[0] = where the robot plans from) lie inside the robot's
/// time window: the node the robot is driving to (what is left of the current edge counts) and
/// every further node it reaches within `horizon_s` seconds, but never fewer than
/// `min_nodes` (when the way has them). `horizon_s` <= 0: the whole way.
std::size_t window_prefix(const map::Map& m, const planning::RobotView& r,
                          std::span<const NodeId> way, double horizon_s, std::size_t min_nodes);

}  // namespace mrpp::planners
