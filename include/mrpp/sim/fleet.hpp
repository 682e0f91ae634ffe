#pragma once
// A fleet: who the robots are. Fleets may mix types, speeds and footprints; each robot plans and
// moves only on its permissible sub-graph.

#include <filesystem>
#include <string>
#include <vector>

#include "mrpp/map/map.hpp"
#include "mrpp/routing/permissions.hpp"

namespace mrpp::sim {

struct RobotSpec {
  std::string name;
  routing::RobotProfile profile;
  std::string start;  ///< start node name; empty: a random free node (decided by the seed)
};

/// n identical robots named r0 .. r{n-1}.
std::vector<RobotSpec> uniform_fleet(int n, double speed, double width = 0.0,
                                     const std::string& type = "default");

/// A fleet file: a YAML or JSON list of robots, each a map with `name` (required), `speed` (m/s,
/// default 0.8), `width` (m, default 0), `type` (default "default"), `attributes` (list of
/// names) and `start` (node name, optional); or a map {robots: [...]}.
/// Throws ConfigError naming the file and the robot at fault.
std::vector<RobotSpec> read_fleet_file(const std::filesystem::path& file);
std::vector<RobotSpec> parse_fleet(const std::string& text, const std::string& source);

}  // namespace mrpp::sim
