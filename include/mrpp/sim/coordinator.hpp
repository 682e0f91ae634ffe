#pragma once
// The step API: one coordinator that holds a fleet's planning state and runs planning instances on
// request. The simulator drives one (it is the simulator's only way to plan), and so can anyone
// with a loop of their own or a real fleet: report where each robot is, give goals, call plan().
//
// Robots are at a node or on an edge. On an edge a robot holds both end nodes and plans from the
// end it drives to; its progress is taken as linear from its last report to its expected arrival.

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mrpp/map/map.hpp"
#include "mrpp/planning/planner.hpp"
#include "mrpp/routing/permissions.hpp"
#include "mrpp/routing/route_search.hpp"
#include "mrpp/sim/fleet.hpp"

namespace mrpp::sim {

/// Robots with equal width, type and attributes share one permission mask and one labelling of
/// their permissible sub-graph's strongly connected components.
struct ProfileClass {
  routing::EdgePermissions permissions;
  std::vector<int> component;  ///< SCC id per node
};

/// A robot on an edge: `metres_left` to go at time `since`, at `arrival` it is at the edge's end.
struct EdgeProgress {
  EdgeId edge = kNoEdge;
  double since = 0.0, arrival = 0.0, metres_left = 0.0;
};

/// What the coordinator knows of one robot.
struct RobotState {
  NodeId at = kNoNode;  ///< at rest: its node; on an edge: the end it drives to. kNoNode: unknown
  NodeId leaving = kNoNode;  ///< on an edge: the node it left (still held), else kNoNode
  EdgeProgress progress;     ///< on an edge only
  NodeId goal = kNoNode;
  double task_start_time = 0.0;   ///< s, when the goal was set
  double optimal_length = 0.0;    ///< m, empty-map shortest route from `at` to the goal then
  bool planned_for_task = false;  ///< released a path since the goal was set
  /// Since when the robot has stood at its node with an unreached goal, if it has stood through
  /// a planning instance: it did not leave after the instance at `pending_idle` (or before).
  std::optional<double> idle_since, pending_idle;

  bool positioned() const { return at != kNoNode; }
  bool moving() const { return leaving != kNoNode; }
  bool has_unreached_goal() const { return goal != kNoNode && goal != at; }
};

class Coordinator {
 public:
  /// Checks the fleet (at least one robot, positive speeds, each robot fits some edge, at most
  /// one robot per node) and makes the planner from the registry. Robots with a `start` stand
  /// there at time 0; the others have no position until update_at_node / update_on_edge.
  /// Throws ConfigError / UnknownNameError with the simulator's messages.
  Coordinator(std::shared_ptr<const map::Map> map, std::vector<RobotSpec> fleet,
              std::string_view planner, const std::map<std::string, std::string>& params = {});

  const map::Map& map() const { return *map_; }
  const std::vector<RobotSpec>& fleet() const { return fleet_; }
  std::size_t robot_count() const { return fleet_.size(); }
  planning::Planner& planner() { return *planner_; }
  const planning::Planner& planner() const { return *planner_; }

  /// The robot with that name; throws UnknownNameError naming it.
  RobotId robot_id(std::string_view name) const;
  const RobotState& state(RobotId r) const;
  const routing::EdgePermissions& permissions(RobotId r) const;
  const ProfileClass& profile_class(RobotId r) const;
  /// Index of the robot's class in profile_classes().
  std::size_t class_index(RobotId r) const;
  const std::vector<ProfileClass>& profile_classes() const { return classes_; }

  /// The robot stands at `node` at `time`. Standing at the same node as before keeps its
  /// waiting clock; anywhere else starts it afresh.
  void update_at_node(RobotId r, NodeId node, double time);
  /// The robot is on an edge (which it must be allowed to use).
  void update_on_edge(RobotId r, const EdgeProgress& p);
  /// The robot is on edge `e` at `time` with `remaining_time` s and `remaining_length` m to go.
  /// Neither given: it has just left (the whole edge ahead, at its speed and the edge's limit).
  /// One given: the other follows at that pace.
  void update_on_edge(RobotId r, EdgeId e, double time, std::optional<double> remaining_time = {},
                      std::optional<double> remaining_length = {});

  /// A new task: go to `goal`, from `time`. The robot must have a position, and `goal` must be
  /// another node it can reach on its permissible sub-graph. Sets the optimal length.
  void set_goal(RobotId r, NodeId goal, double time);
  /// No task: the robot stays where it is (planners may still move it aside).
  void clear_goal(RobotId r);

  /// One planning instance at `time`: the planner sees every robot's state, and its plan is
  /// checked (one path per robot, each starting at the robot's node and following edges the
  /// robot may use; a path of fewer than two nodes becomes empty: wait). Every robot must have a
  /// position; unless the planner allows collisions, no two robots may hold one node.
  planning::Plan plan(double time);
  /// The planner's compute time of the last plan(), in microseconds.
  double last_plan_wall_us() const { return last_wall_us_; }

  /// A plan's fields as `mrpp simulate` writes them on its plan event (docs/trace-format.md),
  /// `,"key":value...` or empty: fragments list only the robots whose path changed since the
  /// previous call, so call it once for every plan, in order.
  std::string trace_fields(const planning::Plan& plan);

 private:
  void check_robot(RobotId r) const;
  void check_time(double time, const char* what) const;
  void check_positions();
  std::string node_name(NodeId n) const;

  std::shared_ptr<const map::Map> map_;
  std::vector<RobotSpec> fleet_;
  std::unique_ptr<planning::Planner> planner_;
  std::vector<ProfileClass> classes_;
  std::vector<std::size_t> class_of_;
  std::vector<RobotState> robots_;
  routing::RouteSearch search_;
  std::vector<planning::RobotView> views_;
  std::vector<std::vector<NodeId>> last_traced_;
  std::string last_grants_, last_queues_;  // as last traced
  void append_grants(std::string& s, const char* field,
                     const std::vector<planning::Plan::Grant>& list, std::string& last) const;
  std::vector<RobotId> holder_;  // scratch of check_positions: robot per node
  double last_plan_time_ = -1.0;
  double last_wall_us_ = 0.0;
};

}  // namespace mrpp::sim
