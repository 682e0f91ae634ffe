// Who steps aside in a cycle of waiting (mrpp/planners/corridor.hpp,
// CorridorOptions::lowest_yields).
//
// Traced on open farms with one headland lane and on Riseholme (20 robots, seed 1): robots going
// opposite ways along a headland of branching nodes meet head on, most often when one gets a new
// task back the way it came. Robots are assigned in priority order (grant holders, then the
// oldest task), and the first robot of the cycle found not completable stepped aside at once: the
// robot the order puts first, the one most owed progress, was the one sent back, and the robots
// behind it then often found their own cycles and stepped aside too (2283 step-asides in the hour
// on Riseholme). As in prioritised planning, where lower priorities make way for higher ones, the
// robots that cannot move and are not completable now wait until every robot has been assigned;
// then, lowest priority first, each one still not completable steps aside. And only one robot of
// a cycle steps aside at an instance: a robot that waits (directly or through others) for one
// that has just stepped aside leaves it at that. Traced on Riseholme (5 robots, seed 5): two
// robots met head on in a row, the lower one stepped out of it, but its grant for the row (let go
// only at the next instance, once it is out) still barred the other's way, so the model saw the
// cycle unbroken and the other stepped aside too, ten nodes back down the row. A robot still
// driving to the place it stepped aside to at an earlier instance counts as stepping aside too:
// otherwise, traced on Riseholme (5 robots, seed 5), two robots head on across two corridors,
// each holding a grant the other needs, took turns stepping one node aside while the other drove,
// for the rest of the hour. The higher-priority robots of the cycle then go on once the way is
// clear instead of driving back; if the step-aside did not break the cycle, a later instance finds
// it and the next robot steps aside.

#include <algorithm>

#include "mrpp/planners/corridor.hpp"

namespace mrpp::planners {

bool CorridorPlanner::waits_on_stepped(RobotId r) {
  if (stepped_.empty()) return false;
  // Breadth-first over the wait-for relation from r.
  reach_.assign(1, r);
  for (std::size_t head = 0; head < reach_.size(); ++head) {
    safety_.waits_for(reach_[head], waits_);
    for (RobotId j : waits_) {
      if (std::find(stepped_.begin(), stepped_.end(), j) != stepped_.end()) return true;
      if (std::find(reach_.begin(), reach_.end(), j) == reach_.end()) reach_.push_back(j);
    }
  }
  return false;
}

void CorridorPlanner::step_aside_lowest_first(planning::Plan& plan) {
  for (auto it = stuck_.rbegin(); it != stuck_.rend(); ++it) {
    const planning::RobotView& r = ctx().robots[*it];
    if (!safety_.completable(r.id) && !waits_on_stepped(r.id) && !outside_yields(r)) {
      if (step_aside(r, plan)) stepped_.push_back(r.id);
    }
  }
  stuck_.clear();
}

}  // namespace mrpp::planners
