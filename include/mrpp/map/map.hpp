#pragma once
// The topological map: an immutable directed graph with per-edge traversal constraints
// (paper Section II-A). Built once by MapBuilder, then shared read-only by any number of
// searches and threads: no search state lives here.

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "mrpp/core/ids.hpp"
#include "mrpp/map/landmarks.hpp"

namespace mrpp::map {

inline constexpr double kUnlimitedWidth = std::numeric_limits<double>::infinity();

struct Node {
  std::string name;
  double x = 0.0;  ///< metres
  double y = 0.0;  ///< metres
  std::vector<std::string> tags;
};

struct Edge {
  NodeId from = kNoNode;
  NodeId to = kNoNode;
  double length = 0.0;                      ///< metres
  double max_speed = 0.0;                   ///< m/s, > 0
  double envelope_width = kUnlimitedWidth;  ///< widest footprint that fits, metres
  std::string action = "move_base";         ///< LCAS action name (row_traversal, move_base, ...)
  std::string restriction = "True";         ///< planning restriction expression (LCAS style)
  EdgeId reverse = kNoEdge;                 ///< the edge to->from, if the map has one
};

/// A maximal chain of nodes whose undirected degree is <= 2 (a row or a stretch of headland),
/// together with the two nodes that bound it. `nodes` is in chain order; `end_a`/`end_b` are the
/// branching (or dead-end) nodes at either end, which may belong to the chain itself when it ends
/// in a dead end.
struct Corridor {
  std::vector<NodeId> nodes;
  NodeId end_a = kNoNode;
  NodeId end_b = kNoNode;
  double length = 0.0;  ///< metres, along the chain between end_a and end_b

  /// The chain ends in a dead end on its `end_a` (`end_b`) side: the bound is its own end node.
  bool dead_at_a() const { return end_a == nodes.front(); }
  bool dead_at_b() const { return end_b == nodes.back(); }
  /// A dead-end row: a dead end on exactly one side, entered and left through the other.
  bool dead_end_row() const { return dead_at_a() != dead_at_b(); }
  /// The bound a dead-end row is entered and left by (on its open side); kNoNode for a corridor
  /// that is no dead-end row.
  NodeId mouth() const {
    if (!dead_end_row()) return kNoNode;
    return dead_at_a() ? end_b : end_a;
  }
  /// A closed ring (a part of the map that is one cycle): bounded at both ends by its own first
  /// node, so dead_at_a() and dead_end_row() hold although no node of it is a dead end.
  bool ring() const { return end_a == end_b && end_a == nodes.front(); }
};

/// An out-edge as route search reads it: the fields of the hot loop, packed together in
/// out_edges order (the full Edge is over 100 bytes and mostly strings).
struct Arc {
  NodeId to = kNoNode;
  EdgeId edge = kNoEdge;
  double length = 0.0;
  double max_speed = 0.0;
};

struct Point {
  double x = 0.0, y = 0.0;
};

class MapBuilder;

class Map {
 public:
  const std::string& name() const { return name_; }
  std::size_t node_count() const { return nodes_.size(); }
  std::size_t edge_count() const { return edges_.size(); }
  const Node& node(NodeId id) const { return nodes_[id]; }
  const Edge& edge(EdgeId id) const { return edges_[id]; }
  const std::vector<Node>& nodes() const { return nodes_; }
  const std::vector<Edge>& edges() const { return edges_; }

  /// The id of the node with that name, if any.
  std::optional<NodeId> find_node(std::string_view name) const;
  /// The id of the node with that name; throws UnknownNameError naming it otherwise.
  NodeId node_id(std::string_view name) const;
  /// The edge from -> to, if the map has one.
  std::optional<EdgeId> find_edge(NodeId from, NodeId to) const;

  std::span<const EdgeId> out_edges(NodeId n) const;
  std::span<const EdgeId> in_edges(NodeId n) const;
  /// out_edges(n) as packed arcs, same order.
  std::span<const Arc> arcs(NodeId n) const {
    return {arcs_.data() + out_begin_[n], arcs_.data() + out_begin_[n + 1]};
  }
  /// Node poses packed (node(n).x, node(n).y).
  const Point& position(NodeId n) const { return positions_[n]; }
  /// Number of distinct neighbours, ignoring direction.
  int undirected_degree(NodeId n) const { return degree_[n]; }
  /// Distinct neighbours, ignoring direction, sorted by id.
  std::span<const NodeId> neighbours(NodeId n) const;

  bool is_articulation_point(NodeId n) const { return articulation_[n] != 0; }
  const std::vector<NodeId>& articulation_points() const { return articulation_list_; }
  const std::vector<Corridor>& corridors() const { return corridors_; }
  /// Pairs (a, b), a < b, of edges whose straight segments intersect away from shared end points.
  /// An edge and its reverse are the same segment and are not listed.
  const std::vector<std::pair<EdgeId, EdgeId>>& crossing_pairs() const { return crossing_pairs_; }
  /// Edges that cross `e` (see crossing_pairs).
  std::span<const EdgeId> crossing_edges(EdgeId e) const;

  /// Sum of all directed edge lengths (metres).
  double total_directed_length() const { return total_directed_length_; }
  /// Length of the map counting each two-way pair of edges once (metres).
  double total_undirected_length() const { return total_undirected_length_; }
  /// Fastest max_speed of any edge (m/s); used for admissible time heuristics.
  double max_edge_speed() const { return max_edge_speed_; }

  /// Straight-line distance between two nodes (metres).
  double distance(NodeId a, NodeId b) const;

  /// Landmark distances for route search's lower bound. Computed on first use (a few Dijkstra
  /// searches), thread-safe, shared by copies of the map.
  const Landmarks& landmarks() const;

 private:
  friend class MapBuilder;
  Map() = default;
  void derive();
  void derive_adjacency();  ///< names, CSR adjacency, reverse edges, totals, degrees
  void derive_crossings();  ///< crossing_pairs_ and the per-edge crossing index

  std::string name_;
  std::vector<Node> nodes_;
  std::vector<Edge> edges_;
  std::unordered_map<std::string, NodeId> by_name_;
  // Compressed adjacency: out_edges of n are out_ids_[out_begin_[n] .. out_begin_[n+1]).
  std::vector<std::uint32_t> out_begin_, in_begin_, nb_begin_, cross_begin_;
  std::vector<EdgeId> out_ids_, in_ids_, cross_ids_;
  std::vector<NodeId> nb_ids_;
  std::vector<Arc> arcs_;
  std::vector<Point> positions_;
  struct LazyLandmarks;
  std::shared_ptr<LazyLandmarks> landmarks_;
  std::vector<int> degree_;
  std::vector<char> articulation_;
  std::vector<NodeId> articulation_list_;
  std::vector<Corridor> corridors_;
  std::vector<std::pair<EdgeId, EdgeId>> crossing_pairs_;
  double total_directed_length_ = 0.0;
  double total_undirected_length_ = 0.0;
  double max_edge_speed_ = 0.0;
};

/// Edge attributes as read from a file; unset values take the documented defaults.
struct EdgeSpec {
  std::optional<double> length;     ///< metres; default: distance between the two poses
  std::optional<double> max_speed;  ///< m/s; default: the builder's default speed
  double envelope_width = kUnlimitedWidth;
  std::string action = "move_base";
  std::string restriction = "True";
};

/// Collects nodes and edges (edges may name nodes added later), then validates and builds.
class MapBuilder {
 public:
  /// `source` names the file or generator in every error message.
  explicit MapBuilder(std::string source);

  void set_name(std::string name) { name_ = std::move(name); }
  /// Speed limit (m/s) for edges that do not give one. Default 1.0.
  void set_default_max_speed(double v) { default_speed_ = v; }

  void add_node(std::string name, double x, double y, std::vector<std::string> tags = {});
  void add_edge(std::string from, std::string to, EdgeSpec spec = {});
  /// Both directions with the same attributes.
  void add_two_way_edge(const std::string& a, const std::string& b, const EdgeSpec& spec = {});

  std::size_t node_count() const { return nodes_.size(); }

  /// Validates everything and builds the map. Throws MapError naming the source and the node or
  /// edge at fault: empty map, missing or duplicate node name, non-finite coordinates, an edge to
  /// an unknown node, a self-loop, a duplicate edge, a non-positive or non-finite length or speed.
  Map build() &&;

 private:
  struct PendingEdge {
    std::string from, to;
    EdgeSpec spec;
  };
  std::string source_;
  std::string name_;
  double default_speed_ = 1.0;
  std::vector<Node> nodes_;
  std::vector<PendingEdge> edges_;
};

}  // namespace mrpp::map
