#pragma once
// The planner registry: every planner mrpp offers, by name. It sits above the planners (it
// lists them), so the planning layer below stays free of any concrete planner.

#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "mrpp/planning/planner.hpp"

namespace mrpp::planners {

/// Every registered planner, in the paper's order.
const std::vector<planning::PlannerInfo>& planner_registry();
/// Adds a planner after the built-in ones (for programs and tests that bring their own; the
/// built-in planners are listed in src/planners/registered.hpp). Call it at start-up, before any
/// other thread uses the registry: it invalidates references into planner_registry(). Throws
/// ConfigError for a name already registered.
void register_planner(planning::PlannerInfo info);
/// The registry entry with that name; throws UnknownNameError listing the known names.
const planning::PlannerInfo& planner_info(std::string_view name);
/// The paper label of a registered planner; any other name is its own label.
std::string planner_label(std::string_view name);
/// Position in the registry (the paper's order); every unregistered name shares the last rank.
std::size_t planner_rank(std::string_view name);
/// A new planner with its parameters checked; throws UnknownNameError / ConfigError.
std::unique_ptr<planning::Planner> make_planner(
    std::string_view name, const std::map<std::string, std::string>& params = {});

}  // namespace mrpp::planners
