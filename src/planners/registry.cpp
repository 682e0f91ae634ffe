#include "mrpp/planners/registry.hpp"

#include <fmt/format.h>

#include "mrpp/core/error.hpp"
#include "planners/registered.hpp"

namespace mrpp::planners {

namespace {

std::vector<planning::PlannerInfo>& registry_storage() {
  // Explicit list, in the paper's order: no static-initialisation tricks.
  static std::vector<planning::PlannerInfo> registry = registered_planners();
  return registry;
}

}  // namespace

const std::vector<planning::PlannerInfo>& planner_registry() {
  return registry_storage();
}

void register_planner(planning::PlannerInfo info) {
  for (const planning::PlannerInfo& p : registry_storage()) {
    if (p.name == info.name)
      throw ConfigError(fmt::format("planner '{}' is registered already", info.name));
  }
  if (info.name.empty() || !info.make)
    throw ConfigError("register_planner: a planner needs a name and a factory");
  registry_storage().push_back(std::move(info));
}

const planning::PlannerInfo& planner_info(std::string_view name) {
  for (const planning::PlannerInfo& p : planner_registry()) {
    if (p.name == name) return p;
  }
  std::string known;
  for (const planning::PlannerInfo& p : planner_registry())
    known += (known.empty() ? "" : ", ") + p.name;
  throw UnknownNameError(fmt::format("unknown planner '{}' (known: {})", name, known));
}

std::string planner_label(std::string_view name) {
  for (const planning::PlannerInfo& p : planner_registry()) {
    if (p.name == name) return p.label;
  }
  return std::string(name);
}

std::size_t planner_rank(std::string_view name) {
  const auto& r = planner_registry();
  for (std::size_t i = 0; i < r.size(); ++i) {
    if (r[i].name == name) return i;
  }
  return r.size();
}

std::unique_ptr<planning::Planner> make_planner(std::string_view name,
                                                const std::map<std::string, std::string>& params) {
  const planning::PlannerInfo& info = planner_info(name);
  return info.make(planning::ParamValues(info.params, params, name));
}

}  // namespace mrpp::planners
