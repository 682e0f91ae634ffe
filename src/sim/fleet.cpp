#include "mrpp/sim/fleet.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>
#include <cmath>
#include <set>

#include "mrpp/core/error.hpp"
#include "mrpp/core/text.hpp"
#include "mrpp/io/files.hpp"

namespace mrpp::sim {

std::vector<RobotSpec> uniform_fleet(int n, double speed, double width, const std::string& type) {
  std::vector<RobotSpec> fleet;
  fleet.reserve(static_cast<std::size_t>(std::max(n, 0)));
  for (int i = 0; i < n; ++i) {
    RobotSpec r;
    r.name = fmt::format("r{}", i);
    r.profile.speed = speed;
    r.profile.width = width;
    r.profile.type = type;
    fleet.push_back(std::move(r));
  }
  return fleet;
}

std::vector<RobotSpec> parse_fleet(const std::string& text, const std::string& source) {
  auto fail = [&](const std::string& what) { throw ConfigError(source + ": " + what); };
  // The names go into traces, which must be UTF-8, and into one-line messages.
  if (const auto fault = text::find_text_fault(text)) {
    fail(fmt::format("line {}, column {}: {} (a fleet file must be UTF-8 text)", fault->line,
                     fault->column, fault->what));
  }
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    fail(fmt::format("line {}: {}", e.mark.line + 1, e.msg));
  }
  if (root.IsMap() && root["robots"]) root = root["robots"];
  if (!root.IsSequence()) fail("expected a list of robots (or a map with a 'robots' list)");
  std::vector<RobotSpec> fleet;
  std::set<std::string> names;
  std::size_t index = 0;
  for (const YAML::Node& item : root) {
    ++index;
    if (!item.IsMap()) fail(fmt::format("robot #{} is not a map", index));
    RobotSpec r;
    try {
      if (!item["name"]) fail(fmt::format("robot #{} has no name", index));
      r.name = item["name"].as<std::string>();
      if (item["speed"]) r.profile.speed = item["speed"].as<double>();
      if (item["width"]) r.profile.width = item["width"].as<double>();
      if (item["type"]) r.profile.type = item["type"].as<std::string>();
      if (item["attributes"])
        r.profile.attributes = item["attributes"].as<std::vector<std::string>>();
      if (item["start"]) r.start = item["start"].as<std::string>();
    } catch (const YAML::Exception& e) {
      fail(fmt::format("robot #{} ({}): line {}: {}", index, text::quoted(r.name), e.mark.line + 1,
                       e.msg));
    }
    if (r.name.empty()) fail(fmt::format("robot #{} has an empty name", index));
    const std::string who = text::quoted(r.name);
    if (!names.insert(r.name).second) fail(fmt::format("duplicate robot name {}", who));
    if (!std::isfinite(r.profile.speed) || r.profile.speed <= 0.0)
      fail(fmt::format("robot {}: speed must be positive, got {}", who, r.profile.speed));
    if (!std::isfinite(r.profile.width) || r.profile.width < 0.0)
      fail(fmt::format("robot {}: width must be non-negative, got {}", who, r.profile.width));
    fleet.push_back(std::move(r));
  }
  if (fleet.empty()) fail("the fleet has no robots");
  return fleet;
}

std::vector<RobotSpec> read_fleet_file(const std::filesystem::path& file) {
  return parse_fleet(files::read_file(file, "fleet file"), file.string());
}

}  // namespace mrpp::sim
