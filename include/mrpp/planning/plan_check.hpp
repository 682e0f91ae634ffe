#pragma once
// The safety invariant of a plan, checked independently of the planner that made it: for the
// tests of every planner, and in Debug builds for PBS's own result.

#include <string>
#include <vector>

#include "mrpp/planning/planner.hpp"

namespace mrpp::planning {

/// Every way `plan` breaks the invariant, one line each, naming robots and nodes; empty when
/// the plan is safe. The invariant: one path per robot; every path of two or more nodes starts at
/// the robot's `at`, follows edges the robot's permissions allow (any edge when it has none),
/// visits no node twice, enters no node another robot holds (its `at` or `leaving`) and shares
/// no node with another robot's path.
std::vector<std::string> plan_violations(const PlanningContext& ctx, const Plan& plan);

}  // namespace mrpp::planning
