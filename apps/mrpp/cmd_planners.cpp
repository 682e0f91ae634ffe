// `mrpp planners`: the registered planners, each with its parameters and their defaults.
#include <fmt/format.h>

#include <string>

#include "commands.hpp"
#include "mrpp/planners/registry.hpp"
#include "mrpp/planning/planner.hpp"

namespace mrpp::cli {

void add_planners_command(CLI::App& app) {
  CLI::App* cmd =
      app.add_subcommand("planners", "List the registered planners and their parameters");
  cmd->callback([] {
    for (const planning::PlannerInfo& p : planners::planner_registry()) {
      fmt::print("{:<22} {}\n", p.name, p.description);
      for (const planning::ParamSpec& s : p.params) {
        std::string choices;
        for (const auto& c : s.choices) choices += (choices.empty() ? " {" : "|") + c;
        if (!choices.empty()) choices += "}";
        fmt::print("    --param {}={}{}  {}\n", s.name, s.default_value, choices, s.description);
      }
    }
  });
}

}  // namespace mrpp::cli
