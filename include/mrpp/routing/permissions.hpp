#pragma once
// A robot's permissible sub-graph (paper Section II-A): the edges whose envelope fits the robot's
// footprint and whose planning restriction holds for the robot. Kept as a mask beside the map, so
// the map itself is never copied or changed.

#include <string>
#include <string_view>
#include <vector>

#include "mrpp/map/map.hpp"

namespace mrpp::routing {

/// What a robot is, as far as routing cares.
struct RobotProfile {
  double speed = 0.8;                   ///< nominal speed, m/s
  double width = 0.0;                   ///< footprint width, metres
  std::string type = "default";         ///< robot type, matched by restriction expressions
  std::vector<std::string> attributes;  ///< further names that restriction expressions may test
};

/// Evaluates an LCAS-style restriction expression for a robot: `True`, `False`, identifiers (true
/// when equal to the robot's type or one of its attributes), `and`/`or`/`not` (also `&`, `|`, `!`)
/// and parentheses, nested at most map::kMaxRestrictionDepth deep. Throws ConfigError naming the
/// expression when it does not parse.
bool evaluate_restriction(std::string_view expression, const RobotProfile& robot);

/// Checks that `expression` parses (the map readers call it for every expression at load), with
/// at most map::kMaxRestrictionDepth levels of nesting. Throws ConfigError naming it otherwise.
void check_restriction(std::string_view expression);

/// Which edges a robot may use.
class EdgePermissions {
 public:
  /// Every edge allowed.
  static EdgePermissions all(const map::Map& m);
  /// Edges whose envelope_width >= robot.width and whose restriction holds for the robot.
  EdgePermissions(const map::Map& m, const RobotProfile& robot);

  bool allows(EdgeId e) const { return allowed_[e] != 0; }
  std::size_t allowed_count() const;

 private:
  EdgePermissions() = default;
  std::vector<char> allowed_;
};

}  // namespace mrpp::routing
