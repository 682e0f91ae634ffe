#pragma once
// Which held robot the Corridor Planner's admission control lets go next (beyond the paper;
// docs/planners.md, "Corridor Planner", admission order).
//
// A dead-end row is a stack: held robots packed in it stand one behind the other, the last to
// arrive nearest the mouth. Admitting strictly by task age lets the deepest (oldest) go first,
// and every held robot in front of it must then be admitted too, over the cap, because it stands
// on the way out; measured on Clock House at 60 robots, 11 admitted by age drew on average 23 more
// in with them, and throughput fell as the fleet grew. So the next robot admitted is the oldest
// whose way no held robot stands on (it can go alone), else the one whose way the fewest held
// robots stand on. Aging keeps it live: a robot whose task has waited `age_limit_s` or more goes
// first, whoever stands in its way (the oldest such first), as a railway dispatcher lets a train
// held too long through at last.

#include <functional>
#include <span>
#include <vector>

#include "mrpp/planning/planner.hpp"

namespace mrpp::planners {

/// The robot's way: its empty-map route from where it stands to its goal.
using AdmissionWay = std::function<std::span<const NodeId>(const planning::RobotView&)>;

/// Index into `waiting` (robots in task-age order, oldest first) of the robot to admit next,
/// among those with `admitted[id] == 0`; waiting.size() when there is none. `blocker[v]` is
/// the held robot standing (or arriving) on node v, kNoRobot if none. `age_limit_s` <= 0:
/// strictly the oldest.
std::size_t next_to_admit(const planning::PlanningContext& ctx, std::span<const RobotId> waiting,
                          const std::vector<char>& admitted, const std::vector<RobotId>& blocker,
                          const AdmissionWay& way, double age_limit_s);

}  // namespace mrpp::planners
