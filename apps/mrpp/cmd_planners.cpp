// `mrpp planners`: the registered planners, each with its parameters and their defaults, as
// text or (--json) for scripts that need the registry's names and labels.
#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <string>

#include "commands.hpp"
#include "mrpp/planners/registry.hpp"
#include "mrpp/planning/planner.hpp"

namespace mrpp::cli {

namespace {

const char* type_name(planning::ParamType t) {
  switch (t) {
    case planning::ParamType::kInt:
      return "int";
    case planning::ParamType::kDouble:
      return "double";
    case planning::ParamType::kBool:
      return "bool";
    case planning::ParamType::kChoice:
      return "choice";
  }
  return "?";
}

nlohmann::json registry_json() {
  nlohmann::json out = nlohmann::json::array();
  for (const planning::PlannerInfo& p : planners::planner_registry()) {
    nlohmann::json params = nlohmann::json::array();
    for (const planning::ParamSpec& s : p.params) {
      nlohmann::json j = {{"name", s.name},
                          {"type", type_name(s.type)},
                          {"default", s.default_value},
                          {"description", s.description}};
      if (!s.choices.empty()) j["choices"] = s.choices;
      if (s.min) j["min"] = *s.min;
      if (s.max) j["max"] = *s.max;
      params.push_back(std::move(j));
    }
    out.push_back({{"name", p.name},
                   {"label", p.label},
                   {"description", p.description},
                   {"params", std::move(params)}});
  }
  return out;
}

}  // namespace

void add_planners_command(CLI::App& app) {
  CLI::App* cmd =
      app.add_subcommand("planners", "List the registered planners and their parameters");
  static bool json = false;
  cmd->add_flag("--json", json, "Print the registry as JSON (names, labels, parameters)");
  cmd->callback([] {
    if (json) {
      fmt::print("{}\n", registry_json().dump(2));
      return;
    }
    for (const planning::PlannerInfo& p : planners::planner_registry()) {
      fmt::print("{:<22} {}\n", p.name, p.description);
      for (const planning::ParamSpec& s : p.params) {
        std::string choices;
        for (const auto& c : s.choices) choices += (choices.empty() ? " {" : "|") + c;
        if (!choices.empty()) choices += "}";
        std::string range;
        if (s.min) range += fmt::format(" [>= {}]", *s.min);
        if (s.max) range += fmt::format(" [<= {}]", *s.max);
        fmt::print("    --param {}={}{}{}  {}\n", s.name, s.default_value, choices, range,
                   s.description);
      }
    }
  });
}

}  // namespace mrpp::cli
