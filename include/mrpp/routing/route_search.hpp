#pragma once
// Single-robot route search on the topological map: A* with an admissible straight-line
// heuristic, by distance or by travel time, over a robot's permissible sub-graph minus a set of
// blocked nodes. Search state lives in the RouteSearch object, never in the map, so each thread
// (or planner) owns one and many share a map.
// Corridors are walked, not searched: where a way has a single continuation (farm rows, most
// headland) the search follows it without labelling or queueing its nodes, and labels only the
// nodes where ways branch, end or reach the goal. Costs stay exact; on farm maps this cuts the
// queue work several-fold (docs/planners.md, "Route search").

#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "mrpp/map/map.hpp"
#include "mrpp/routing/node_set.hpp"
#include "mrpp/routing/permissions.hpp"

namespace mrpp::routing {

enum class CostMetric { kDistance, kTime };

/// Traversal time of an edge for a robot: length / min(robot speed, edge max speed), seconds.
inline double traversal_time(const map::Edge& e, double robot_speed) {
  return e.length / std::min(robot_speed, e.max_speed);
}

struct SearchOptions {
  CostMetric metric = CostMetric::kDistance;
  double speed = 1.0;                            ///< robot speed (m/s), used for kTime and `time`
  const EdgePermissions* permissions = nullptr;  ///< null: every edge allowed
  const NodeSet* blocked = nullptr;              ///< nodes the route may not enter (start exempt)
  /// If set (with `blocked`): one bit per node, set for every node whose blocked status the search
  /// read. The search reads nothing else that can change, so while none of these nodes changes
  /// status, the same search gives the same answer (sized and cleared by the search).
  std::vector<std::uint64_t>* touched = nullptr;
  /// Walk corridors by the runs laid out once per map (and skip runs into dead ends without the
  /// goal). False walks arc by arc: the same routes, kept as the reference the tests compare with.
  bool by_runs = true;
  /// The cost of a route known to be open on this map (start to goal, every node unblocked and
  /// every edge allowed), and its nodes; infinity when none is known. With runs, a walk whose
  /// every label would cost more (f above the bound) is dropped before its nodes are read: the
  /// answer is the same. The bound's nodes are marked touched, as the answer now rests on them.
  double upper_bound = std::numeric_limits<double>::infinity();
  std::span<const NodeId> bound_route;
};

struct Route {
  std::vector<NodeId> nodes;  ///< start first, goal last
  std::vector<EdgeId> edges;  ///< edges[i] joins nodes[i] to nodes[i + 1] (as arc_between)
  double length = 0.0;        ///< metres
  double time = 0.0;          ///< seconds at SearchOptions::speed
};

class RouteSearch {
 public:
  explicit RouteSearch(const map::Map& m);

  /// The cheapest route from start to goal, or nullopt when there is none. start == goal gives
  /// the one-node route.
  std::optional<Route> shortest(NodeId start, NodeId goal, const SearchOptions& options = {});

  /// Number of nodes the last search labelled and expanded (for benchmarks and tests).
  std::size_t last_expanded() const { return expanded_; }
  /// Number of nodes the last search walked through without a label (corridor interiors).
  std::size_t last_skipped() const { return skipped_; }

 private:
  const map::Map* map_;
  // One record per node, packed for the hot loop: g and parent are valid only where
  // seen == generation_. The node is closed where closed_[node] == generation_: kept apart, as
  // the corridor walk reads it at every step and a dense array of stamps stays in cache.
  struct Label {
    double g = 0.0;
    NodeId parent = kNoNode;      ///< the label this node's way was walked from
    NodeId first_step = kNoNode;  ///< the first node of that way after the parent
    NodeId pred = kNoNode;        ///< the node just before this one on that way
    std::uint32_t seen = 0;
  };
  /// The arcs a route entering `cur` from `prev` may take next: allowed, to unblocked nodes, not
  /// straight back. `arc` is the first of them; `count` stops at 2.
  struct Continuation {
    int count = 0;
    const map::Arc* arc = nullptr;
  };
  Continuation continuation(NodeId prev, NodeId cur, const SearchOptions& options) const;
  /// Every arc of the map, laid out run by run: where an arc u -> v is followed by the only arc
  /// out of v that does not go back to u (a row, a stretch of headland), that arc is the next
  /// step, so a corridor walk reads its steps in order instead of scanning each node's arcs.
  struct Step {
    double length;
    NodeId to;
    std::uint32_t edge_and_run;  ///< the arc's edge, and the flags below
  };
  static constexpr std::uint32_t kRunContinues = 0x80000000u;
  /// Flag: the run ends in a dead end (its last node has no way on but back).
  static constexpr std::uint32_t kRunDeadEnds = 0x40000000u;
  static constexpr std::uint32_t kEdgeBits = kRunDeadEnds - 1;
  std::vector<Step> steps_;
  std::vector<std::uint32_t> run_end_;      ///< by step: the last step of its run
  std::vector<double> run_rest_;            ///< by step: the length of its run's later steps
  std::vector<std::uint32_t> goal_steps_;   ///< steps into the goal (scratch of shortest)
  std::vector<std::uint32_t> step_of_arc_;  ///< by the arc's index in the map's packed arcs
  const map::Arc* arc_base_ = nullptr;
  void lay_out_runs();
  static bool blocked(NodeId n, const SearchOptions& options) {
    if (!options.blocked) return false;
    if (options.touched) (*options.touched)[n >> 6] |= std::uint64_t{1} << (n & 63);
    return options.blocked->contains(n);
  }
  std::vector<NodeId> segment_;
  std::size_t skipped_ = 0;
  std::vector<Label> labels_;
  std::vector<std::uint32_t> closed_;
  std::uint32_t generation_ = 0;
  struct QueueItem {
    double f, g;
    NodeId node;
  };
  std::vector<QueueItem> heap_;
  std::size_t expanded_ = 0;
};

/// The first arc from a to b (the edge Map::find_edge gives, read from the packed arcs rather than
/// the wide Edge records); null when there is none.
inline const map::Arc* arc_between(const map::Map& m, NodeId a, NodeId b) {
  for (const map::Arc& arc : m.arcs(a)) {
    if (arc.to == b) return &arc;
  }
  return nullptr;
}

/// Length (m) of `route` from its first node up to the first occurrence of `v`; infinity when
/// `v` is not on the route (the paper's RoutePrefixDistance).
double route_prefix_distance(const map::Map& m, std::span<const NodeId> route, NodeId v);
/// Travel time (s) of the same prefix for a robot of nominal speed `speed`, using each edge's
/// speed limit.
double route_prefix_time(const map::Map& m, std::span<const NodeId> route, NodeId v, double speed);
/// A lower bound (m) on the length of any route a -> b on any sub-graph of the map: the larger of
/// the straight line and the map's landmark bound.
double distance_lower_bound(const map::Map& m, NodeId a, NodeId b);
/// Length (m) of a whole node sequence (consecutive nodes must be joined by edges).
double route_length(const map::Map& m, std::span<const NodeId> route);

}  // namespace mrpp::routing
