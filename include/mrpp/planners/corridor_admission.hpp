#pragma once
// Admission control for the Corridor Planner: traffic metering at the entry to the single-track
// network, as ramp meters do on a motorway and as zone-controlled AGV systems cap the vehicles
// released into a zone. Beyond a point, every robot more in the rows and on the headland only
// adds waiting (throughput falls as the fleet grows), so at most `cap` robots are admitted: only
// they pursue their tasks. The others hold where they stand, their goals hidden from deferral and
// from the assignment (they look parked, so routes and claims go round them where the map
// allows), until a place is free.
//  - Grant order: the oldest task whose robot can go alone (no held robot on its way) first, and
//    any task older than an age limit before all (aging: no task starves);
//    corridor_admission_order.hpp.
//  - An admitted robot stays admitted until its task is done.
//  - A held robot standing on an admitted robot's way (its empty-map route, which for a goal in a
//    dead end is also its way back out) is admitted at once, over the cap: it must move anyway,
//    and holding it there would leave the admitted robot waiting for good. So a held robot never
//    stands on an admitted robot's way, and the admitted robots can always finish.
// The cap comes from the map (derived_cap) unless given.

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "mrpp/planners/corridor_hold_place.hpp"
#include "mrpp/planning/planner.hpp"

namespace mrpp::planners {

class CorridorAdmission {
 public:
  /// The robot's way: its empty-map route from where it stands to its goal.
  using Way = std::function<std::span<const NodeId>(const planning::RobotView&)>;

  /// Decides who is admitted at this instance (see the file comment); `cap` < 0: everyone.
  /// `age_limit_s`: below this task age the robots that can go alone go first
  /// (corridor_admission_order.hpp); 0: strictly oldest first.
  /// `count_in_way`: the cap counts robots admitted for standing in the way too (at least two
  /// are admitted by the order all the same); otherwise only those admitted by the order.
  /// `hold_out`: a held robot standing in a dead-end row waits at a wide place outside the rows
  /// (corridor_hold_place.hpp) where one is free, instead of deeper in its row.
  /// `step_deeper`: a held robot in a dead-end row on an admitted robot's way into that row steps
  /// deeper, ahead of it, instead of being admitted (corridor_step_deeper.hpp), where there is
  /// room.
  void update(const planning::PlanningContext& ctx, int cap, const Way& way,
              double age_limit_s = 0.0, bool count_in_way = false, bool hold_out = false,
              bool step_deeper = false);
  /// Robots with a goal that are not admitted: hold where they stand.
  bool held(RobotId r) const { return r < held_.size() && held_[r] != 0; }
  bool admitted(RobotId r) const { return r < admitted_.size() && admitted_[r] != 0; }
  /// Admitted robots with a goal at the last update (may exceed the cap: robots in the way).
  std::size_t admitted_count() const { return count_; }
  /// Where a held robot should wait: standing in a dead-end row, with hold_out the nearest free
  /// wide place off the admitted robots' ways (kept until it is there or the place is taken),
  /// else the deepest node it can reach in its row over free nodes on no admitted robot's way
  /// (kNoNode: stay where it stands). Held
  /// robots packed at the dead ends are behind no goal: goals are only given on free nodes.
  NodeId hold_at(RobotId r) const { return r < hold_at_.size() ? hold_at_[r] : kNoNode; }
  /// Is v on the way of an admitted robot (at the last update)?
  bool on_admitted_way(NodeId v) const { return v < way_mark_.size() && way_mark_[v] != 0; }

  /// The cap the map gives: one robot per dead-end row, at least 2, for a cap that counts the
  /// robots in the way too; -1 (no metering) on maps without dead ends, or where dead-end rows
  /// hold under half the nodes (docs/planners.md, "Corridor Planner", admission).
  static int derived_cap(const map::Map& m);

  void reset() { admitted_.clear(); }

 private:
  void learn_map(const map::Map& m);
  void place_held(const planning::PlanningContext& ctx, bool hold_out, bool step_deeper);
  std::vector<char> admitted_, held_;
  std::vector<double> task_;    // per robot: task_start_time of the task it was admitted for
  std::vector<char> on_way_;    // per node: on an admitted robot's way (during update)
  std::vector<char> way_mark_;  // the same, kept after update (for tests)
  std::vector<NodeId> hold_at_;
  std::vector<NodeId> park_;  // per robot: the wide place it was sent to (kNoNode: none)
  HoldPlaces places_;
  std::vector<RobotId> at_node_;  // per node: robot standing or arriving there
  const map::Map* dead_for_ = nullptr;
  std::vector<NodeId> marked_;     // nodes set in on_way_
  std::vector<RobotId> frontier_;  // admitted robots whose ways are still to mark
  std::size_t count_ = 0;
};

}  // namespace mrpp::planners
