#pragma once
// The paper's BasePlanner (Section III-A): behaviour shared by every planner, written once.
//  - GetGroups (Algorithm 1): new active, active, inactive;
//  - RouteForActive (Algorithm 2) over a per-robot filtered map: the robot's permissible
//    sub-graph minus a blocking set, without copying the map;
//  - AllowRouting (Algorithm 3);
//  - GetPriorities (Algorithm 4) with its five heuristics.
// Departures from the paper, all documented in docs/planners.md:
//  - Groups: a robot is "new active" until it has been given a non-empty path for its current
//    task (so a robot that found no route stays new and keeps trying, as the paper's passive
//    robots do), "active" afterwards, "inactive" when it has no goal or stands on it.
//  - closest_first scores the robot's current empty-map distance to its goal (the paper's
//    |optimal_route|, refreshed as the robot moves); ties everywhere are broken by name.
//  - distance_to_node / time_to_node add what is left of the edge a moving robot is on.

#include <optional>
#include <span>
#include <vector>

#include "mrpp/planning/deferral.hpp"
#include "mrpp/planning/planner.hpp"
#include "mrpp/routing/node_set.hpp"
#include "mrpp/routing/route_search.hpp"

namespace mrpp::planning {

enum class Heuristic { kName, kTaskStartTime, kClosestFirst, kDistanceToNode, kTimeToNode };

struct Groups {
  std::vector<RobotId> new_active;  ///< 𝒩: has a goal, has not been given a path for it yet
  std::vector<RobotId> active;      ///< 𝒞: executing a path towards its goal
  std::vector<RobotId> inactive;    ///< ℐ: no goal, or standing on it
};

class BasePlanner : public Planner {
 public:
  explicit BasePlanner(DeferralParams deferral = {}) : deferral_(deferral) {}

  /// Shared frame of every instance: records who holds what, runs spatial deferral (deferred
  /// robots are routed to their side nodes first and hidden from plan_core as goal-less), then
  /// lets the planner decide for everyone else.
  Plan plan(const PlanningContext& ctx) final;
  /// Filtered routes reused from an earlier instance instead of searched (for tests and
  /// benchmarks).
  std::size_t reused_filtered_routes() const { return reused_filtered_; }

  void reset() override {
    deferral_.reset();
    optimal_.clear();
    filtered_.clear();
    freed_log_.clear();
    sealed_list_.clear();
  }

 protected:
  /// The planner's own algorithm. `ctx` is the effective view (deferred robots have no goal);
  /// `plan.paths` is sized already and holds the deferred robots' paths: fill the others.
  virtual void plan_core(const PlanningContext& ctx, Plan& plan) = 0;

  /// Sizes the buffers for this map and fleet and records who holds what (called by plan()).
  void begin_instance(const PlanningContext& ctx);

  Groups get_groups(const PlanningContext& ctx) const;

  /// Algorithm 3: a goal, not already there, both nodes on the map.
  bool allow_routing(const RobotView& r) const;

  /// Algorithm 2: the robot's route from `at` to `goal` over its permissible sub-graph, avoiding
  /// `blocked` (null: the empty map). nullopt when routing is not allowed or there is no route.
  /// Searches are skipped where the answer is known, never changing its length:
  ///  - a robot's empty-map shortest route is cached per task: when none of its remaining nodes
  ///    is blocked it is also the shortest on the filtered map;
  ///  - on the plain filtered map (held_by_others without extra nodes) the robot's last filtered
  ///    route is reused while it stays on it, none of its nodes got blocked, and no node freed
  ///    since could shorten it (by the lower bound through that node);
  ///  - a goal in no free piece next to the robot has no route.
  std::optional<routing::Route> route_for_active(const RobotView& r,
                                                 const routing::NodeSet* blocked);

  /// The robot's empty-map shortest route from `at` to its goal (the per-task cache; empty when it
  /// has no goal, stands on it, or cannot reach it). Valid until the robot's next cache refresh.
  std::span<const NodeId> empty_map_route(const RobotView& r);

  /// The nodes held by robots other than `self` (at rest: its node; on an edge: both ends), the
  /// routes reserved for deferred robots, and the extra nodes given. Valid until the next call.
  const routing::NodeSet& held_by_others(RobotId self, std::span<const NodeId> extra = {});

  /// Robot holding node n (kNoRobot if free). With colliding planners, any one of them.
  RobotId holder(NodeId n) const { return holder_[n]; }

  /// Algorithm 4: `robots` ordered highest priority first. `routes` (indexed by RobotId, may hold
  /// empty routes) and `target` are needed for kDistanceToNode and kTimeToNode.
  std::vector<RobotId> get_priorities(std::span<const RobotId> robots, Heuristic h,
                                      const std::vector<std::vector<NodeId>>* routes = nullptr,
                                      NodeId target = kNoNode);

  /// Empty-map distance (m) from the robot's `at` to its goal, cached per instance.
  double distance_to_goal(const RobotView& r);

  const PlanningContext& ctx() const { return *ctx_; }
  const map::Map& map() const { return *ctx_->map; }
  routing::RouteSearch& search() { return *search_; }

 private:
  const PlanningContext* ctx_ = nullptr;
  const map::Map* sized_for_ = nullptr;
  std::optional<routing::RouteSearch> search_;
  std::vector<RobotId> holder_;
  std::vector<NodeId> held_list_;
  routing::NodeSet held_;
  struct OptimalRoute {
    NodeId goal = kNoNode;
    std::vector<NodeId> nodes;
  };
  /// The cached empty-map shortest route of robot r from `at`, as an index into its nodes
  /// (nullopt: no route). Recomputed when the goal changed or the robot left the route.
  std::optional<std::size_t> optimal_route_from(const RobotView& r);
  std::vector<OptimalRoute> optimal_;
  std::vector<double> goal_distance_;  // NaN until computed this instance

  /// The filtered route found for a robot and the instance whose filtered map it is shortest on.
  struct FilteredRoute {
    bool valid = false;
    NodeId goal = kNoNode;
    std::uint64_t instance = 0;
    NodeId own_at = kNoNode, own_leaving = kNoNode;  // the robot's nodes then (never blocked)
    std::vector<NodeId> nodes;
    std::vector<double> length_to;  // metres from nodes[0] to nodes[i]
  };
  /// The cached filtered route from r.at if it is still a shortest one on `blocked` (the plain
  /// filtered map of this instance); false otherwise.
  bool reuse_filtered(const RobotView& r, const routing::NodeSet& blocked, routing::Route& out);
  void remember_filtered(const RobotView& r, const routing::Route& route);
  /// Records which nodes left the held-or-reserved set since the last instance.
  void log_freed_nodes();
  std::vector<FilteredRoute> filtered_;
  std::size_t reused_filtered_ = 0;
  std::uint64_t instance_ = 0;
  bool instance_logged_ = false;     // log_freed_nodes ran for this instance (via plan())
  bool held_has_extra_ = false;      // held_ holds extra nodes beyond held and reserved
  std::vector<NodeId> sealed_list_;  // held-or-reserved nodes of the last logged instance
  struct Freed {
    std::uint64_t instance;
    NodeId node;
  };
  std::vector<Freed> freed_log_;  // oldest first, trimmed to kFreedWindow instances
  static constexpr std::uint64_t kFreedWindow = 32;

  /// False when r's goal lies in no piece of free space next to r, so that no filtered map built
  /// by held_by_others (each removes at least every node held by others or reserved) joins them
  /// and a search would only exhaust what r can reach. True means: search.
  bool may_reach(const RobotView& r);
  /// Labels the weakly connected pieces of the map without the held and reserved nodes (-1 on
  /// those), once per instance and only when a filtered search is first needed.
  void label_free_pieces();
  bool pieces_ready_ = false;
  std::vector<std::int32_t> piece_;
  std::vector<NodeId> piece_queue_;
  /// Every node held by a robot or reserved by deferral this instance (built once, on first use).
  const routing::NodeSet& sealed();
  bool sealed_ready_ = false;
  routing::NodeSet sealed_;
  std::vector<std::size_t> name_rank_;
  DeferralResolver deferral_;
  std::vector<RobotView> effective_;
  std::vector<NodeId> deferral_reserved_;
};

}  // namespace mrpp::planning
