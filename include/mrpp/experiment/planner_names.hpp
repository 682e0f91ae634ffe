#pragma once
// Planner names in experiment outputs. The labels and the order are the registry's
// (mrpp/planners/registry.hpp is the one table); summary.json carries them for the scripts.

#include <cstddef>
#include <string>
#include <string_view>

#include "mrpp/planners/registry.hpp"

namespace mrpp::experiment {

/// Registry name of the baseline every relative throughput is measured against.
inline constexpr std::string_view kBaselinePlanner = "naive";

/// The paper label of a registry name; a name the registry does not know is its own label.
inline std::string display_name(std::string_view name) {
  return planners::planner_label(name);
}

/// Strict weak order on planner names: registry (paper) order first, then unknown names
/// alphabetically.
inline bool paper_order_less(std::string_view a, std::string_view b) {
  const std::size_t ra = planners::planner_rank(a);
  const std::size_t rb = planners::planner_rank(b);
  if (ra != rb) return ra < rb;
  return a < b;
}

}  // namespace mrpp::experiment
