#pragma once
// The one table of planner names used by experiment outputs: registry name (what the runner and
// trials.csv use) -> display label (what the paper prints), in the paper's order (Table II and
// Figures of Section IV). scripts/plot_figures.py carries a copy of this table; keep them equal.

#include <array>
#include <cstddef>
#include <string>
#include <string_view>

namespace mrpp::experiment {

struct PlannerLabel {
  std::string_view name;     ///< registry name, e.g. "pp-name"
  std::string_view display;  ///< paper label, e.g. "PP (name)"
};

/// Every planner of the paper, in the paper's order. The baseline comes first.
inline constexpr std::array<PlannerLabel, 7> kPaperPlanners{{
    {"naive", "Naive"},
    {"pp-name", "PP (name)"},
    {"pp-shortest-route", "PP (shortest route)"},
    {"pp-task-start", "PP (task start time)"},
    {"pbs", "PBS"},
    {"fragment-space-only", "FP (space-only)"},
    {"fragment-space-time", "FP (space-time)"},
}};

/// Registry name of the baseline every relative throughput is measured against.
inline constexpr std::string_view kBaselinePlanner = "naive";

/// The paper label of a registry name; a name the table does not know is its own label.
inline std::string display_name(std::string_view name) {
  for (const auto& p : kPaperPlanners) {
    if (p.name == name) return std::string(p.display);
  }
  return std::string(name);
}

/// Position in the paper's order; names the table does not know all share the last rank
/// (callers break that tie by name).
inline std::size_t paper_rank(std::string_view name) {
  for (std::size_t i = 0; i < kPaperPlanners.size(); ++i) {
    if (kPaperPlanners[i].name == name) return i;
  }
  return kPaperPlanners.size();
}

/// Strict weak order on registry names: paper order first, then unknown names alphabetically.
inline bool paper_order_less(std::string_view a, std::string_view b) {
  const std::size_t ra = paper_rank(a);
  const std::size_t rb = paper_rank(b);
  if (ra != rb) return ra < rb;
  return a < b;
}

}  // namespace mrpp::experiment
