// Who steps aside in a cycle of waiting at a corridor's mouth (mrpp/planners/corridor.hpp,
// CorridorOptions::outside_yields).
//
// Traced on the default farm: a robot finishes a task deep in a through row just as another,
// queued for that row, stands at its mouth on the headland; the first one's next goal lies back
// out past the mouth. Each waits for the other. Stepping aside, the robot in the row finds no
// place off the other's claim but deeper in the row (the other's claim is the row up to its goal)
// and drives there, then all the way back: minutes, while the one outside could have stepped
// back one node on the headland. So the robot in the corridor leaves stepping aside to those
// it waits for when they all stand on wide places (branching nodes, outside every corridor)
// with tasks of their own: they are in the same cycle and step aside where there is room. Only
// for a while (kYieldS): if they have not made room by then (hemmed in on the headland), the
// robot in the corridor steps aside as before.

#include "mrpp/planners/corridor.hpp"

namespace mrpp::planners {

namespace {
// Seconds a robot in a corridor leaves stepping aside to those outside: several planning
// instances (one a second while robots wait), enough for them to start moving.
constexpr double kYieldS = 10.0;
}  // namespace

bool CorridorPlanner::outside_yields(const planning::RobotView& r) {
  if (!opt_.outside_yields || table_.corridor_of(r.at) < 0) return false;
  if (ctx().time - r.idle_since >= kYieldS) return false;
  safety_.waits_for(r.id, waits_);
  if (waits_.empty()) return false;
  for (RobotId j : waits_) {
    const planning::RobotView& o = ctx().robots[j];
    if (o.moving() || table_.corridor_of(o.at) >= 0 || !allow_routing(o)) return false;
  }
  return true;
}

}  // namespace mrpp::planners
