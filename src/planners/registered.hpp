#pragma once
// The list of planners the registry offers. Add a planner here to make it available to the CLI,
// the experiments and the conformance suite.

#include <vector>

#include "mrpp/planners/corridor.hpp"
#include "mrpp/planners/fragment.hpp"
#include "mrpp/planners/naive.hpp"
#include "mrpp/planners/pbs.hpp"
#include "mrpp/planners/prioritised.hpp"

namespace mrpp::planners {

inline std::vector<planning::PlannerInfo> registered_planners() {
  return {naive_planner_info(),
          pp_name_planner_info(),
          pp_shortest_route_planner_info(),
          pp_task_start_planner_info(),
          pbs_planner_info(),
          fragment_space_only_planner_info(),
          fragment_space_time_planner_info(),
          corridor_planner_info()};
}

}  // namespace mrpp::planners
