#pragma once
// BasePlanner's internals: the per-instance buffers and the caches it carries between planning
// instances. Internal to src/planning/ (planners see only base_planner.hpp), so that changing a
// cache rebuilds one file, not every planner.

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "mrpp/planning/base_planner.hpp"
#include "mrpp/planning/deferral.hpp"
#include "mrpp/routing/node_set.hpp"
#include "mrpp/routing/route_search.hpp"

namespace mrpp::planning {

struct BasePlanner::State {
  explicit State(DeferralParams d) : deferral(d) {}

  const PlanningContext* ctx = nullptr;
  const map::Map* sized_for = nullptr;
  std::optional<routing::RouteSearch> search;
  std::vector<RobotId> holder;
  std::vector<NodeId> held_list;  // nodes some robot holds this instance
  std::vector<std::size_t> name_rank;
  DeferralResolver deferral;
  std::vector<RobotView> effective;
  std::vector<RobotView> screened;  // the view after screen()
  std::vector<NodeId> deferral_reserved;

  // ---- held_by_others: the held-and-reserved set, adjusted per call and undone on the next ----
  routing::NodeSet held;
  bool held_base_ready = false;      // held holds exactly held_list + deferral_reserved ...
  std::vector<NodeId> held_added;    // ... plus these (extra nodes of the last call) ...
  std::vector<NodeId> held_removed;  // ... minus these (the last caller's own nodes)
  bool held_has_extra = false;       // the last call gave extra nodes
  const routing::NodeSet& held_by_others(RobotId self, std::span<const NodeId> extra);

  // ---- the per-task empty-map shortest route ----------------------------------------------------
  struct OptimalRoute {
    NodeId goal = kNoNode;
    std::vector<NodeId> nodes;
    std::vector<EdgeId> edges;
    std::vector<double> steps;  // steps[i]: length of edges[i]
  };
  /// The cached empty-map shortest route of robot r from `at`, as an index into its nodes
  /// (nullopt: no route). Recomputed when the goal changed or the robot left the route.
  std::optional<std::size_t> optimal_route_from(const RobotView& r);
  /// Its length from index `from` to the goal, summed in route order.
  double optimal_length_from(RobotId r, std::size_t from) const;
  std::vector<OptimalRoute> optimal;
  std::vector<double> goal_distance;  // NaN until computed this instance

  // ---- filtered routes reused while still shortest
  // -----------------------------------------------
  /// The filtered route found for a robot and the instance whose filtered map it is shortest on.
  struct FilteredRoute {
    bool valid = false;
    NodeId goal = kNoNode;
    std::uint64_t instance = 0;
    NodeId own_at = kNoNode, own_leaving = kNoNode;  // the robot's nodes then (never blocked)
    std::vector<NodeId> nodes;
    std::vector<EdgeId> edges;
    std::vector<double> length_to;  // metres from nodes[0] to nodes[i]
  };
  /// The cached filtered route from r.at if it is still a shortest one on `blocked` (the plain
  /// filtered map of this instance); false otherwise.
  bool reuse_filtered(const RobotView& r, const routing::NodeSet& blocked, routing::Route& out);
  void remember_filtered(const RobotView& r, const routing::Route& route);
  /// False when no route other than one ending at f can pass through node f on `blocked`.
  bool passable(NodeId f, const routing::NodeSet& blocked) const;
  std::vector<FilteredRoute> filtered;
  std::size_t reused_filtered = 0;
  /// Set by reuse_filtered when the cached route is still open but a freed node might shorten
  /// it: its length from r.at and its nodes (into `filtered`), an upper bound for the search.
  double open_route_length = 0.0;
  std::span<const NodeId> open_route;

  // ---- searches repeated while nothing they read changed
  // -----------------------------------------
  /// One robot's last search on the plain filtered map: where from, to what, its answer, and the
  /// nodes whose blocked status it read. On the plain map a node's status changes only when it
  /// enters or leaves the held-and-reserved set (the robot's own nodes are never blocked for it).
  struct SearchMemo {
    bool valid = false;
    std::uint64_t instance = 0;  // its answer is the search's on this instance's map
    NodeId at = kNoNode, leaving = kNoNode, goal = kNoNode;
    const routing::EdgePermissions* permissions = nullptr;
    double speed = 0.0;
    std::optional<routing::Route> answer;
    std::vector<std::uint64_t> touched;  // bit per node read
  };
  /// The memo of r's search if it is r's search of this instance too; null otherwise.
  const SearchMemo* repeat_search(const RobotView& r);
  std::vector<SearchMemo> memo;
  std::size_t repeated = 0;
  bool incremental = true;

  // ---- what changed between instances
  // --------------------------------------------------------------
  std::uint64_t instance = 0;
  bool instance_logged = false;     // log_changes ran for this instance (via plan())
  std::vector<NodeId> sealed_list;  // held-or-reserved nodes of the last logged instance
  routing::NodeSet was_sealed;      // the same, as a set (scratch of log_changes)
  struct Change {
    std::uint64_t instance;
    NodeId node;
  };
  std::vector<Change> freed_log;    // nodes that left the set; oldest first, within kWindow
  std::vector<Change> changed_log;  // nodes that left or entered it; the same
  static constexpr std::uint64_t kWindow = 32;
  /// Records which nodes left or entered the held-or-reserved set since the last instance.
  void log_changes();

  // ---- free pieces
  // ----------------------------------------------------------------------------------
  /// False when r's goal lies in no piece of free space next to r, so that no filtered map built
  /// by held_by_others (each removes at least every node held by others or reserved) joins them
  /// and a search would only exhaust what r can reach. True means: search.
  bool may_reach(const RobotView& r);
  /// Labels the weakly connected pieces of the map without the held and reserved nodes (-1 on
  /// those), once per instance and only when a filtered search is first needed.
  void label_free_pieces();
  bool pieces_ready = false;
  std::vector<std::int32_t> piece;
  std::vector<NodeId> piece_queue;
  /// Every node held by a robot or reserved by deferral this instance (built once, on first use).
  const routing::NodeSet& sealed();
  bool sealed_ready = false;
  routing::NodeSet sealed_set;

  /// Forget everything carried between instances.
  void clear_caches();
  const map::Map& map() const { return *ctx->map; }
};

}  // namespace mrpp::planning
