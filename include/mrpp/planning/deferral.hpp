#pragma once
// Spatial deferral: the paper's third conflict response for the Fragment Planner (Table I,
// "Waiting / Partial Route Execution / Spatial Deferral"), made general so that PP and PBS can use
// it too. Farm rows are single-track, so robots can block each other for good: head-on in a row,
// a robot standing on the only way out of another's dead-end row, or a cycle of robots each
// waiting for the next. The resolver
//  - builds a wait-for graph: a waits for b when b holds a node on a's desired route (its
//    shortest route on the empty map, over its permissible sub-graph);
//  - detects a deadlock when idle robots form a wait-for cycle (after `cycle_confirm_s` of
//    idleness, so a wait that the next arrival resolves is not one), or when a robot has stood
//    still for `stall_timeout_s` behind robots that stand still;
//  - resolves it by sending one robot aside: of the deadlock's robots that have a side node, the
//    one with the nearest (with `root_blocker`: the root blocker, the one whose move frees the
//    most waiting robots, those waiting for it, then those waiting for it through others; the
//    nearer side node breaks ties). A side node is the nearest free node reachable now that is
//      - on no waiting robot's desired route and nobody's goal (with `keep_off_all_ways` off, if
//        there is none, off the deadlocked robots' routes will do),
//      - not a node the robot was sent away from, nor back along a deferral it was given,
//        within the last `memory_s` (no ping-pong between two nodes),
//      - with `never_deeper`: not deeper in the dead-end row the robot stands in, unless its goal
//        lies in that row (with `deeper_penalty_m`, unless the deeper node is that much nearer
//        than any other);
//    it holds there until the robots it made way for have moved (or `hold_max_s` passes), then
//    resumes its task. When none of the deadlock's robots has a side node, the report says so.
// While deferred, a robot is planned first: its route to the side node is reserved (blocked) for
// every other robot, so whichever planner runs cannot hand its way to anybody else.
// Two options, off by default (measured over the farm family, docs/results.md, "Liveness of the
// Fragment Planner": each shortens the longest tasks on Clock House but costs throughput):
//  - `waited_first`: a robot nobody waits for frees nobody by moving; it is sent aside only when
//    no robot that is waited for can go, and never deeper into its own dead-end row;
//  - aging (`priority_age_s` > 0): the robot with the oldest task, once older than that, is
//    planned first with its way reserved, so newcomers stop filling the row it must leave.
// With `priority_lapse_s`, a prioritised robot that has not moved for that long loses priority
// (and may not have it again for as long), so that the next candidate gets its turn.
// A robot that has stood still for `stall_timeout_s` although nobody stands in its way is
// starved: the others' routes keep taking its way (prioritised planning with a fixed order does
// this). It is then planned first the same way, with its route to its goal reserved, until that
// task is done.

#include <functional>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "mrpp/planning/planner.hpp"
#include "mrpp/routing/node_set.hpp"
#include "mrpp/routing/route_search.hpp"

namespace mrpp::planning {

struct DeferralParams {
  bool enabled = true;
  double cycle_confirm_s = 5.0;   ///< idle time before a wait-for cycle counts as a deadlock
  double stall_timeout_s = 60.0;  ///< idle time before a robot behind an idle robot counts
  double hold_max_s = 60.0;       ///< longest a deferred robot holds its side node
  double give_up_s = 120.0;       ///< a deferral whose robot cannot reach its side node ends
  bool reserve_way = true;        ///< a prioritised robot whose way is held reserves the rest
  double memory_s = 300.0;        ///< how long a deferral's nodes are remembered (0: not at all)
  /// Side nodes are off every waiting robot's way; false: when there is no such node, off the
  /// deadlocked robots' ways will do.
  bool keep_off_all_ways = true;
  /// Move the root blocker (false: the robot with the nearest side node). Off by default, and
  /// never_deeper too: measured over the farm family, both cost throughput (docs/planners.md).
  bool root_blocker = false;
  bool never_deeper = false;  ///< never deeper into the robot's own dead-end row (see above)
  /// With never_deeper: a deeper side node is still taken when it is nearer than the nearest
  /// other by more than this (m; 0: never).
  double deeper_penalty_m = 0.0;
  /// The robot with the oldest task, once older than this, is planned first, its way reserved
  /// (0: off).
  double priority_age_s = 0.0;
  /// A prioritised robot that has not moved for this long (s) since it was given priority loses
  /// it, and is not given it again for as long: one robot that cannot move must not hold the one
  /// priority there is (0: off).
  double priority_lapse_s = 0.0;
  /// A robot nobody waits for is sent aside only when no robot waited for can go, and never
  /// deeper into its own dead-end row: moving it frees nobody.
  bool waited_first = false;
  /// Hold newcomers at a dead-end row's mouth: a robot outside the row whose way enters the
  /// stretch a robot inside must still drive to come out waits before that robot's way (or is
  /// sent aside when it stands on it) until the robot inside has left (docs/planners.md).
  bool hold_row_mouth = false;
  /// The same for every single-track stretch (the map's corridors: through rows, headland
  /// stretches between junctions), not only dead-end rows.
  bool hold_single_track = false;
};

/// The deferral parameters as registry parameters, declared once and included by every planner
/// that defers.
const ParamDeclarations<DeferralParams>& deferral_declarations();
/// The deferral settings every registered planner starts from: DeferralParams{} with
/// `reserve_way` off (measured on Clock House, it doubles PP's runs that end with a robot stuck;
/// docs/planners.md).
DeferralParams registry_deferral_defaults();

/// The settings of a planner that resolves deadlocks by deferral: its own options, then the
/// deferral parameters.
template <class Options>
struct DeferringSettings {
  Options options;
  DeferralParams deferral;
};

/// A registry entry for a planner whose parameters are its options' declarations (defaults
/// from them) followed by the deferral parameters (defaults `deferral`), and whose factory
/// `make(options, deferral)` builds it from both.
template <class Options, class Make>
PlannerInfo declare_deferring_planner(std::string name, std::string label, std::string description,
                                      const ParamDeclarations<Options>& options,
                                      DeferralParams deferral, Make make) {
  using S = DeferringSettings<Options>;
  ParamDeclarations<S> params(S{options.defaults(), deferral});
  params.include(options, &S::options).include(deferral_declarations(), &S::deferral);
  return declare_planner<S>(
      std::move(name), std::move(label), std::move(description), params,
      [make](const S& s) -> std::unique_ptr<Planner> { return make(s.options, s.deferral); });
}

/// What deferral decides at one instance, for the planner to build on.
struct DeferralResult {
  /// A copy of ctx.robots where deferred and prioritised robots have no goal, so the planner
  /// leaves them alone.
  std::vector<RobotView> effective;
  /// Nodes reserved against every robot the planner plans: the routes of the robots routed
  /// first (and a waiting prioritised robot's way, with reserve_way).
  std::vector<NodeId> reserved;
  /// Routes of the robots routed first: (robot, route from its node).
  std::vector<std::pair<RobotId, std::vector<NodeId>>> paths;
  std::vector<DeadlockReport> deadlocks;
  std::vector<std::pair<RobotId, NodeId>> deferrals;  ///< robot -> the side node it is sent to
  std::vector<RobotId> prioritised;
};

class DeferralResolver {
 public:
  explicit DeferralResolver(DeferralParams p = {}) : params_(p) {}

  /// `desired` gives a robot's desired route: its empty-map shortest route from where it is (the
  /// BasePlanner's per-task cache; empty when it has no goal or is on it), valid for the instance.
  using DesiredRoute = std::function<std::span<const NodeId>(const RobotView&)>;

  /// Updates deferrals for this instance. `holder` gives the robot holding each node (kNoRobot:
  /// free).
  DeferralResult update(const PlanningContext& ctx, const std::vector<RobotId>& holder,
                        routing::RouteSearch& search, const DesiredRoute& desired);

  void reset() {
    deferred_.clear();
    priority_.clear();
    history_.clear();
    held_by_.clear();
  }
  bool is_deferred(RobotId r) const { return r < deferred_.size() && deferred_[r].active; }
  /// A planner that knows its map's waits are longer (a convoy clearing a long row) raises it.
  void set_stall_timeout(double s) { params_.stall_timeout_s = s; }
  double stall_timeout() const { return params_.stall_timeout_s; }
  void set_hold_max(double s) { params_.hold_max_s = s; }
  double hold_max() const { return params_.hold_max_s; }

 private:
  struct Priority {
    bool active = false;
    double task_start = 0.0;   // the task it was given priority for
    bool aged = false;         // given for its task's age: its way is reserved while held
    double given_at = 0.0;     // when it was given
    double lapsed_at = -1e18;  // when it last lapsed (deferral_priority_lapse.cpp)
  };
  struct Deferral {
    bool active = false;
    NodeId side = kNoNode;
    double since = 0.0;        // when the deferral began
    double arrived_at = -1.0;  // when the robot reached its side node (-1: not yet)
    std::vector<RobotId> beneficiaries;
  };
  /// A deferral given, remembered for `memory_s`.
  struct Sent {
    NodeId from = kNoNode, to = kNoNode;
    double at = 0.0;
  };
  struct SideNode {
    NodeId node = kNoNode;
    double distance = 0.0;  // m, from the robot
  };

  // The steps of update(), in order.
  void begin(const PlanningContext& ctx, const DesiredRoute& desired);
  void end_finished_deferrals();
  void build_wait_for();
  void resolve_cycles(DeferralResult& out);
  void resolve_stalls_and_choose_priority(DeferralResult& out);
  void route_first(routing::RouteSearch& search, DeferralResult& out);
  /// Row-mouth hold (row_mouth_hold.cpp): robots outside a stretch that a robot inside must
  /// leave through wait short of that robot's way, or are sent aside off it.
  void hold_at_mouths(DeferralResult& out);
  /// Sends robot b to the nearest side node off every node in `avoid_` (filled by the caller)
  /// for the benefit of `beneficiaries`; false when there is none.
  bool send_aside(RobotId b, const std::vector<RobotId>& beneficiaries, DeferralResult& out);

  /// Sends the root blocker among `group` aside and reports the deadlock.
  void resolve(const std::vector<RobotId>& group, DeadlockKind kind, DeferralResult& out);
  /// The nearest acceptable side node for robot r avoiding `avoid_` (none: node kNoNode);
  /// `never_deeper`: none deeper in its own dead-end row, whatever `params_.never_deeper` says.
  SideNode find_side_node(const RobotView& r, bool never_deeper = false);
  /// True when sending r to n would take it deeper into the dead-end row it stands in while its
  /// goal is not in that row (and never_deeper applies: the parameter, or `never_deeper`).
  bool deeper_in_own_dead_end(const RobotView& r, NodeId n, bool never_deeper) const;
  /// find_side_node for resolve(): with `deeper_penalty_m`, a deeper node when it is that much
  /// nearer than any other (its distance then counts the penalty).
  SideNode side_node_for_deadlock(const RobotView& r, bool never_deeper);
  /// True when r was sent away from n, or from n to where it stands, within memory_s.
  bool recently_left(const RobotView& r, NodeId n) const;
  /// Ends the priority of robots that have not moved for `priority_lapse_s` while prioritised
  /// (deferral_priority_lapse.cpp); true when r may not be given priority now, having lapsed
  /// recently.
  void lapse_priorities();
  bool lapsed_recently(RobotId r) const;
  /// Waiting robots that wait for r: (directly, directly or through others).
  std::pair<int, int> frees(RobotId r) const;
  /// Seconds r has stood still with a goal it has not reached; -1 when it has not (or is
  /// deferred).
  double idle_for(const RobotView& r) const;
  std::span<const NodeId> desired_route(const RobotView& r);
  bool done(const Deferral& d, const RobotView& r) const;
  /// Dead-end rows of the map: for every node in one, the row's index and the node's depth.
  void index_dead_ends(const map::Map& m);

  DeferralParams params_;
  std::vector<Deferral> deferred_;
  std::vector<Priority> priority_;
  std::vector<std::vector<Sent>> history_;

  // Per instance.
  const PlanningContext* ctx_ = nullptr;
  const std::vector<RobotId>* holder_ = nullptr;
  const DesiredRoute* desired_fn_ = nullptr;
  std::vector<std::span<const NodeId>> desired_;
  std::vector<char> desired_ok_;
  std::vector<std::vector<RobotId>> waits_;  // robot -> the robots holding its way
  std::vector<char> handled_;
  bool deeper_allowed_ = false;  // side_node_for_deadlock() is looking past never_deeper
  routing::NodeSet avoid_, visited_;
  std::vector<RobotId> goal_owner_;

  // Per map: dead-end rows (chains of the map's corridors that end in a dead end).
  const map::Map* indexed_for_ = nullptr;
  std::vector<int> dead_end_of_;     // node -> dead-end row index, -1: in none
  std::vector<int> dead_end_depth_;  // node -> hops from the row's mouth (1: next to it)
  std::vector<int> corridor_of_;     // node -> index of the map corridor holding it, -1: none
  std::vector<char> corridor_dead_;  // corridor index -> it is a dead-end row

  // Per instance, the row-mouth hold's scratch.
  std::vector<RobotId> zone_owner_;  // node -> the robot that must still drive it to come out
  std::vector<NodeId> zone_nodes_;   // the nodes set in zone_owner_
  std::vector<char> on_active_way_;  // node -> an active zone owner's way enters it
  std::vector<RobotId> held_by_;     // robot -> the robot it was held for (kNoRobot: not held)
};

}  // namespace mrpp::planning
