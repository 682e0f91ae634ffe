#pragma once
// Corridor Planner: single-track corridors as directed resources, granted like railway blocks,
// with deadlock avoidance by a Banker's-style safety check (beyond the paper; see
// docs/planners.md, "Corridor Planner").
//
// The map's corridors (map::Map::corridors(): dead-end rows, single-track stretches of headland
// and road between branching nodes) are the blocks. A robot may step into a corridor only while it
// holds a grant for it:
//  - a through corridor may be granted to any number of robots going the same way (a convoy),
//    never to two robots going opposite ways;
//  - a dead end is entered and left by its mouth: by default several robots may be in it and only
//    their positions order them (the safety check below lets the deepest leave last); with
//    share_dead_ends=false it is granted to one robot at a time, its way in and back out. A loop
//    hanging off one node is one robot at a time.
// Grants are kept between planning instances and released when the robot has left the corridor.
// Each robot also keeps the rest of the path it was given at the last instance, so it is never
// left standing on a node it only meant to pass; a robot that stands in a cycle of waiting steps
// aside to the nearest place from which it can finish (or, failing that, off the others' claims).
//
// Safety (Banker's algorithm as in zone-controlled AGV systems): every robot claims its way, the
// rest of its route to its goal, plus the way back out to the mouth when the goal lies in a dead
// end. Robot i waits for robot j when j stands on i's claim, or j holds a grant that i's claim
// cannot share. A state is safe when this wait-for relation has no cycle: then robots can finish
// their claims one after another, each leaving the map's way free when done (the Banker's
// "process returns its resources"). Before a robot is granted a corridor or moved to where it
// will stop, the planner checks that afterwards the robot itself can still finish, which (the
// state before being safe) keeps the whole state safe. A move that fails the check is not made:
// the robot stops earlier or waits where it is.
//
// Paths are assigned as in prioritised planning (paper Section III-C): robots holding grants
// first, then the longest on its task; each robot gets the longest free prefix of its route that
// the grants and the safety check allow, node-disjoint from the nodes others hold and the paths
// given before it. That keeps every instance collision-free whatever the safety check decides.
// The prefix ends where the robot's time window does (horizon_s, corridor_time_windows.hpp): the
// later parts of its way stay free for others.
// Spatial deferral (planning/deferral.hpp) stays on as the fallback for states the model above
// does not foresee (a new task can make a safe state unsafe: the check cannot know goals not yet
// given).
//
// Admission control (corridor_admission.hpp) meters the fleet: at most a cap of robots pursue
// their tasks, those that can go alone first and any task held too long before all
// (corridor_admission_order.hpp); the others hold off every admitted robot's way, their goals
// hidden (BasePlanner::screen) so that deferral and the assignment above see them as parked.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mrpp/planners/corridor_admission.hpp"
#include "mrpp/planning/base_planner.hpp"
#include "mrpp/routing/node_set.hpp"
#include "mrpp/routing/route_search.hpp"

namespace mrpp::planners {

/// The map's corridors indexed for the planner: which corridor a node is in, its place along the
/// chain, and whether the corridor must be granted exclusively.
class CorridorTable {
 public:
  CorridorTable() = default;
  /// `share_dead_ends`: robots may stand in a dead end together (the safety check's positions
  /// then order them, deepest last out); otherwise a dead end is granted to one robot at a time.
  explicit CorridorTable(const map::Map& m, bool share_dead_ends = false);

  /// -1 for nodes in no corridor (branching nodes: the wide places).
  int corridor_of(NodeId v) const { return v < corridor_.size() ? corridor_[v] : -1; }
  std::size_t size() const { return exclusive_.size(); }
  /// Dead ends and loops hanging off one node: one robot at a time.
  bool exclusive(int c) const { return exclusive_[static_cast<std::size_t>(c)] != 0; }
  /// A dead end robots may share (no grant conflicts there, only positions).
  bool shared(int c) const { return shared_[static_cast<std::size_t>(c)] != 0; }
  /// Direction of the step u -> v through corridor c: +1 towards the chain's end, -1 towards its
  /// start, 0 when the step is not along c or c is exclusive.
  int step_direction(int c, NodeId u, NodeId v) const;
  /// The direction a way takes through corridor c (its first step along c), 0 if none.
  int way_direction(int c, std::span<const NodeId> way) const;
  /// The mouth of an exclusive dead-end corridor: the node outside it next to it (kNoNode if none).
  NodeId mouth(int c) const { return mouth_[static_cast<std::size_t>(c)]; }
  /// A short label for traces: "<first chain node>..<last chain node>".
  const std::string& label(int c) const { return label_[static_cast<std::size_t>(c)]; }
  const map::Map* map() const { return map_; }

 private:
  // Position of a node along corridor c: 1..len for chain nodes, 0 for end_a, len + 1 for end_b,
  // -1 otherwise.
  int position(int c, NodeId v) const;
  const map::Map* map_ = nullptr;
  std::vector<int> corridor_;
  std::vector<int> index_;  // per node: its index in its corridor's chain
  std::vector<char> exclusive_, shared_;
  std::vector<NodeId> mouth_;
  std::vector<std::string> label_;
};

/// The Banker's-style safety model over robots' claims and corridor grants (see the file
/// comment). Positions and claims are set per robot; the check is a search of the wait-for
/// relation from one robot.
class CorridorSafety {
 public:
  /// Forget everything; size for `robots` robots on the table's map.
  void reset(const CorridorTable& table, std::size_t robots);
  /// Robot r stands at `claim[0]` and needs the rest of `claim` (empty: it needs nothing and
  /// stands nowhere, e.g. a robot the check should ignore).
  void set_claim(RobotId r, std::span<const NodeId> claim);
  /// Grants of robot r: corridors and their directions (0 for exclusive corridors).
  void grant(RobotId r, int corridor, int direction);
  void release(RobotId r, int corridor);
  bool holds(RobotId r, int corridor) const;
  int direction(RobotId r, int corridor) const;
  /// The corridors robot r holds.
  const std::vector<int>& grants_of(RobotId r) const { return grants_[r]; }
  /// Robots holding corridor c.
  const std::vector<RobotId>& holders(int c) const { return holders_[static_cast<std::size_t>(c)]; }
  /// Could robot `r` take corridor c in `direction` without sharing it wrongly?
  bool compatible(RobotId r, int corridor, int direction) const;

  /// The robots r waits for: those standing on its claim, and those holding a grant its claim
  /// cannot share.
  void waits_for(RobotId r, std::vector<RobotId>& out) const;
  /// True when no cycle of the wait-for relation is reachable from r: r can finish its claim
  /// after the robots it (transitively) waits for have finished theirs.
  bool completable(RobotId r);
  /// Is v on the claim (beyond where it stands) of a robot other than `self`?
  bool on_claim_of_other(RobotId self, NodeId v) const;
  /// Every robot completable: the state is safe.
  bool safe();

 private:
  const CorridorTable* table_ = nullptr;
  std::vector<std::vector<NodeId>> claim_;
  std::vector<std::vector<int>> grants_;     // per robot: corridors held
  std::vector<std::vector<int>> grant_dir_;  // parallel to grants_
  std::vector<std::vector<RobotId>> holders_;
  std::vector<RobotId> standing_;  // per node: robot whose claim starts there
  std::vector<int> cover_;  // per node: claims that pass it (beyond where their robot stands)
  // Search state.
  std::vector<std::uint8_t> colour_;
  std::vector<RobotId> visited_;
  std::vector<std::pair<RobotId, std::size_t>> stack_;
  std::vector<std::vector<RobotId>> edges_;
  std::vector<int> scratch_corridors_;
};

struct CorridorOptions {
  /// At most this many stopping places are tried back from the furthest free node (the others
  /// are: the robot stays where it is).
  int stop_candidates = 12;
  /// Nodes searched (breadth-first) for a place to step aside to.
  int aside_nodes = 64;
  /// Stops only where no other robot's claim passes (but at the goal, or in a convoy).
  bool wait_off_claims = false;
  /// Dead ends shared by several robots (ordered by the safety check) instead of one at a time.
  bool share_dead_ends = true;
  /// Admission control (corridor_admission.hpp): at most this many robots pursue their tasks at
  /// once, the others hold; 0: derived from the map; < 0: everyone (no metering).
  int admit_cap = 0;
  /// Admission order (corridor_admission_order.hpp): below this task age (s) the held robots
  /// that can go alone are admitted first; from it on, strictly the oldest. 0: always oldest.
  double admit_age_s = 600.0;
  /// The admission cap counts the robots admitted for standing in an admitted robot's way too:
  /// it bounds the robots active in the corridor system, not only those let go by the order.
  bool admit_count_in_way = true;
  /// Held robots standing in a dead-end row wait at a wide place outside the rows
  /// (corridor_hold_place.hpp) instead of deeper in the row.
  bool hold_out = true;
  /// A held robot in a dead-end row on an admitted robot's way into that row steps deeper ahead of
  /// it, staying held, instead of being admitted to come out head on (corridor_step_deeper.hpp).
  bool step_deeper = false;
  /// On maps the admission meters, a robot deferral sends aside holds its side node at most this
  /// long (s), whatever deferral's hold_max_s (corridor_metered_holds.hpp); <= 0: deferral's.
  double metered_hold_max_s = 20.0;
  /// Time window (s): a robot reserves its way, and asks for the corridors on it, only as far as
  /// it drives within this many seconds (corridor_time_windows.hpp); <= 0: its whole free way.
  double horizon_s = 30.0;
  /// A robot standing on a branching node a few nodes ahead is driven round when the way round
  /// costs at most this many metres more (0: never).
  double pass_slack_m = 20.0;
  /// A corridor just ahead (within the time window) that is held against the robot (the other
  /// way, or exclusively) is driven round when the way round costs at most this many metres more
  /// (0: never; corridor_round_held.cpp).
  double round_slack_m = 20.0;
  /// Deferral's stall timeout is at least the longest drive through a through corridor at its
  /// speed limits (corridor/stall_time.cpp): waiting for a convoy to clear a row is no stall.
  bool stall_from_corridors = true;
  /// In a cycle of waiting between a robot inside a corridor and robots on wide places outside
  /// it, the ones outside step aside, not the one inside (corridor/outside_yields.cpp).
  bool outside_yields = true;
  /// A robot that stepped aside from a node stops again only beyond that node on its claim (it
  /// goes back when it can go on, not to stand where its cycle of waiting was), until it passes
  /// the node, its task changes, or deferral's stall timeout runs out
  /// (corridor/aside_memory.cpp).
  bool aside_memory = false;
  /// The robots that must step aside (not completable, cannot move) do so after every robot has
  /// been assigned, lowest priority first, each only if still not completable and not waiting
  /// for a robot that is stepping aside: the lowest priority in a cycle makes way, one robot at a
  /// time (corridor/lowest_yields.cpp). false: each steps aside as it is assigned, highest
  /// priority first.
  bool lowest_yields = true;
};

/// Seconds to drive the longest through corridor (both ends branching) end to end at its edges'
/// speed limits; 0 when the map has none.
double longest_through_corridor_drive_s(const map::Map& m);

class CorridorPlanner final : public planning::BasePlanner {
 public:
  CorridorPlanner(CorridorOptions o, planning::DeferralParams d) : BasePlanner(d), opt_(o) {}
  std::string_view name() const override { return "corridor"; }
  void reset() override {
    BasePlanner::reset();
    table_for_ = nullptr;
    sized_robots_ = 0;
    last_path_.clear();
    aside_from_.clear();
    admission_.reset();
    cap_for_ = nullptr;
  }

  /// For tests: deferral's hold_max_s as the last instance set it (corridor_metered_holds.hpp).
  double deferral_hold_max() const { return hold_max(); }
  /// For tests: the safety model as the last instance left it.
  const CorridorSafety& safety() const { return safety_; }
  const CorridorTable& table() const { return table_; }
  const CorridorAdmission& admission() const { return admission_; }
  /// Deferral's stall timeout as this planner set it for the last map (for tests).
  using BasePlanner::stall_timeout;

 protected:
  void plan_core(const planning::PlanningContext& ctx, planning::Plan& plan) override;
  /// Admission control: robots not admitted hold, their goals hidden.
  bool screen(const planning::PlanningContext& ctx,
              std::vector<planning::RobotView>& view) override;

 private:
  void build_claim(const planning::RobotView& r, std::vector<NodeId>& claim);
  /// A way round the corridors on `route` that robot r could not be granted now (nullopt: none
  /// within round_slack_m, or no such corridor ahead).
  std::optional<routing::Route> route_round_held(const planning::RobotView& r,
                                                 std::span<const NodeId> route);
  void release_finished_grants(const planning::PlanningContext& ctx);
  void assign(const planning::RobotView& r, planning::Plan& plan);
  bool step_aside(const planning::RobotView& r, planning::Plan& plan);
  /// Robot r stands in a corridor and every robot it waits for stands still on a wide place
  /// outside corridors with a task of its own: those step back there, r does not step deeper in
  /// (corridor/outside_yields.cpp; CorridorOptions::outside_yields).
  bool outside_yields(const planning::RobotView& r);
  /// Step-aside memory (corridor/aside_memory.cpp; CorridorOptions::aside_memory): robot r steps
  /// aside from where it stands now.
  void remember_aside(const planning::RobotView& r);
  /// Forgets the step-asides whose node is no longer ahead on the robot's route, or that are
  /// older than the stall timeout or from an earlier task.
  void forget_stale_asides(const planning::PlanningContext& ctx);
  /// The first index along robot r's claim where it may stop this instance.
  std::size_t first_stop_allowed(RobotId r) const;
  /// The robots left in stuck_ step aside, lowest priority first, those still not completable
  /// (corridor/lowest_yields.cpp; CorridorOptions::lowest_yields).
  void step_aside_lowest_first(planning::Plan& plan);
  /// Does robot r wait, directly or through others, for a robot that stepped aside this instance?
  bool waits_on_stepped(RobotId r);
  /// Marks nodes as on robot r's path this instance.
  void take(RobotId r, std::span<const NodeId> nodes);
  /// Grants held and robots refused one, for the trace.
  void report(planning::Plan& plan) const;

  CorridorOptions opt_;
  CorridorAdmission admission_;
  const map::Map* cap_for_ = nullptr;
  double base_hold_s_ = -1.0;   // deferral's hold_max_s as configured
  double base_stall_s_ = -1.0;  // the stall timeout as configured (before the map raises it)
  int cap_ = -1;
  CorridorTable table_;
  const map::Map* table_for_ = nullptr;
  CorridorSafety safety_;
  std::vector<std::vector<NodeId>> claims_;
  std::vector<std::size_t> route_len_;  // per robot: how much of its claim is its route
  std::vector<NodeId> path_;
  routing::NodeSet round_;   // nodes of corridors held against a robot (route_round_held)
  routing::NodeSet parked_;  // nodes of robots standing with no goal (broken down, in service)
  std::vector<std::pair<int, int>> new_grants_;  // (corridor, direction) met along the path
  std::vector<std::size_t> grants_needed_;       // per path node: new grants needed up to it
  std::size_t sized_robots_ = 0;
  std::vector<NodeId> parent_, bfs_, side_claim_;
  std::vector<RobotId> waits_;  // scratch for outside_yields
  std::vector<RobotId> taken_;  // per node: the robot whose path (or kept path) has it
  std::vector<NodeId> taken_list_;
  std::vector<std::vector<NodeId>> last_path_, commit_;
  std::vector<std::pair<int, RobotId>> queued_;  // (corridor, robot) refused this instance
  std::vector<RobotId> stepped_, reach_;  // stepping aside (this instance or still driving); search
  std::vector<RobotId> stuck_;      // in priority order: robots to step aside after the assignment
  std::vector<NodeId> aside_from_;  // per robot: the node it last stepped aside from (or none)
  std::vector<double> aside_since_, aside_task_;  // when, and the task (its start time) then
};

planning::PlannerInfo corridor_planner_info();

}  // namespace mrpp::planners
