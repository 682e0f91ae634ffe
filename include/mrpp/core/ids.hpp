#pragma once
// Dense integer ids used everywhere inside the library; names appear only at the edges
// (files, command line, traces).

#include <cstdint>
#include <limits>

namespace mrpp {

using NodeId = std::uint32_t;
using EdgeId = std::uint32_t;
using RobotId = std::uint32_t;

inline constexpr NodeId kNoNode = std::numeric_limits<NodeId>::max();
inline constexpr EdgeId kNoEdge = std::numeric_limits<EdgeId>::max();
inline constexpr RobotId kNoRobot = std::numeric_limits<RobotId>::max();

}  // namespace mrpp
