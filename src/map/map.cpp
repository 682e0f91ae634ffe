#include "mrpp/map/map.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <mutex>
#include <unordered_set>

#include "map/geometry.hpp"
#include "map/structure.hpp"
#include "mrpp/core/error.hpp"
#include "mrpp/core/text.hpp"
#include "mrpp/map/limits.hpp"

namespace mrpp::map {

std::optional<NodeId> Map::find_node(std::string_view name) const {
  auto it = by_name_.find(std::string(name));
  if (it == by_name_.end()) return std::nullopt;
  return it->second;
}

NodeId Map::node_id(std::string_view name) const {
  if (auto id = find_node(name)) return *id;
  throw UnknownNameError(
      fmt::format("map {}: no node named {}", text::quoted(name_), text::quoted(name)));
}

std::optional<EdgeId> Map::find_edge(NodeId from, NodeId to) const {
  for (EdgeId e : out_edges(from)) {
    if (edges_[e].to == to) return e;
  }
  return std::nullopt;
}

std::span<const EdgeId> Map::out_edges(NodeId n) const {
  return {out_ids_.data() + out_begin_[n], out_ids_.data() + out_begin_[n + 1]};
}
std::span<const EdgeId> Map::in_edges(NodeId n) const {
  return {in_ids_.data() + in_begin_[n], in_ids_.data() + in_begin_[n + 1]};
}
std::span<const NodeId> Map::neighbours(NodeId n) const {
  return {nb_ids_.data() + nb_begin_[n], nb_ids_.data() + nb_begin_[n + 1]};
}
std::span<const EdgeId> Map::crossing_edges(EdgeId e) const {
  return {cross_ids_.data() + cross_begin_[e], cross_ids_.data() + cross_begin_[e + 1]};
}

struct Map::LazyLandmarks {
  std::once_flag once;
  std::optional<Landmarks> value;
};

const Landmarks& Map::landmarks() const {
  // Eight landmarks: measured on farm maps, more add lookup cost per node for little gain.
  std::call_once(landmarks_->once, [&] { landmarks_->value.emplace(*this, 8); });
  return *landmarks_->value;
}

double Map::distance(NodeId a, NodeId b) const {
  return std::hypot(nodes_[a].x - nodes_[b].x, nodes_[a].y - nodes_[b].y);
}

namespace {

// Fills a compressed-row index: ids grouped by key, in input order within a group.
template <typename KeyOf>
void build_csr(std::size_t keys, std::size_t items, KeyOf key_of, std::vector<std::uint32_t>& begin,
               std::vector<std::uint32_t>& ids) {
  begin.assign(keys + 1, 0);
  for (std::size_t i = 0; i < items; ++i) ++begin[key_of(i) + 1];
  for (std::size_t k = 0; k < keys; ++k) begin[k + 1] += begin[k];
  ids.assign(items, 0);
  std::vector<std::uint32_t> fill(begin.begin(), begin.end() - 1);
  for (std::size_t i = 0; i < items; ++i) ids[fill[key_of(i)]++] = static_cast<std::uint32_t>(i);
}

}  // namespace

// Everything a built map answers without search, in dependency order: the structure functions
// read the adjacency through the public accessors.
void Map::derive() {
  derive_adjacency();
  articulation_ = detail::find_articulation_points(*this);
  for (NodeId i = 0; i < nodes_.size(); ++i) {
    if (articulation_[i]) articulation_list_.push_back(i);
  }
  corridors_ = detail::find_corridors(*this);
  derive_crossings();
}

void Map::derive_adjacency() {
  const std::size_t n = nodes_.size();
  by_name_.reserve(n);
  for (NodeId i = 0; i < n; ++i) by_name_.emplace(nodes_[i].name, i);

  build_csr(
      n, edges_.size(), [&](std::size_t e) { return edges_[e].from; }, out_begin_, out_ids_);
  build_csr(
      n, edges_.size(), [&](std::size_t e) { return edges_[e].to; }, in_begin_, in_ids_);

  // Reverse edges, totals.
  for (EdgeId e = 0; e < edges_.size(); ++e) {
    Edge& ed = edges_[e];
    if (auto r = find_edge(ed.to, ed.from)) ed.reverse = *r;
    total_directed_length_ += ed.length;
    // Count a two-way pair once: take the edge whose reverse has a larger id or is missing.
    if (ed.reverse == kNoEdge || ed.reverse > e) total_undirected_length_ += ed.length;
    max_edge_speed_ = std::max(max_edge_speed_, ed.max_speed);
  }
  arcs_.reserve(out_ids_.size());
  for (EdgeId e : out_ids_) {
    const Edge& ed = edges_[e];
    arcs_.push_back({ed.to, e, ed.length, ed.max_speed});
  }
  positions_.reserve(n);
  for (const Node& nd : nodes_) positions_.push_back({nd.x, nd.y});
  landmarks_ = std::make_shared<LazyLandmarks>();

  // Undirected neighbours.
  std::vector<std::vector<NodeId>> nb(n);
  for (const Edge& ed : edges_) {
    nb[ed.from].push_back(ed.to);
    nb[ed.to].push_back(ed.from);
  }
  nb_begin_.assign(n + 1, 0);
  nb_ids_.clear();
  degree_.assign(n, 0);
  for (NodeId i = 0; i < n; ++i) {
    auto& v = nb[i];
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
    degree_[i] = static_cast<int>(v.size());
    nb_ids_.insert(nb_ids_.end(), v.begin(), v.end());
    nb_begin_[i + 1] = static_cast<std::uint32_t>(nb_ids_.size());
  }
}

void Map::derive_crossings() {
  // Crossing-edge pairs, via a uniform grid over segment bounding boxes.
  std::vector<EdgeId> reps;  // one edge per undirected segment
  for (EdgeId e = 0; e < edges_.size(); ++e) {
    if (edges_[e].reverse == kNoEdge || edges_[e].reverse > e) reps.push_back(e);
  }
  auto pairs = detail::find_crossing_segments(*this, reps);
  // Expand each segment pair to all directed edges of both segments.
  std::vector<std::pair<EdgeId, EdgeId>> all;
  for (auto [a, b] : pairs) {
    EdgeId as[2] = {a, edges_[a].reverse}, bs[2] = {b, edges_[b].reverse};
    for (EdgeId x : as) {
      for (EdgeId y : bs) {
        if (x != kNoEdge && y != kNoEdge) all.emplace_back(std::min(x, y), std::max(x, y));
      }
    }
  }
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  crossing_pairs_ = all;
  std::vector<std::pair<EdgeId, EdgeId>> sym;
  for (auto [a, b] : all) {
    sym.emplace_back(a, b);
    sym.emplace_back(b, a);
  }
  std::sort(sym.begin(), sym.end());
  build_csr(
      edges_.size(), sym.size(), [&](std::size_t i) { return sym[i].first; }, cross_begin_,
      cross_ids_);
  for (auto& id : cross_ids_) id = sym[id].second;
}

MapBuilder::MapBuilder(std::string source) : source_(std::move(source)) {}

void MapBuilder::add_node(std::string name, double x, double y, std::vector<std::string> tags) {
  nodes_.push_back(Node{std::move(name), x, y, std::move(tags)});
}

void MapBuilder::add_edge(std::string from, std::string to, EdgeSpec spec) {
  edges_.push_back(PendingEdge{std::move(from), std::move(to), std::move(spec)});
}

void MapBuilder::add_two_way_edge(const std::string& a, const std::string& b,
                                  const EdgeSpec& spec) {
  add_edge(a, b, spec);
  add_edge(b, a, spec);
}

Map MapBuilder::build() && {
  auto fail = [&](const std::string& what) { throw MapError(source_, what); };
  if (nodes_.empty()) fail("the map has no nodes");
  if (!(default_speed_ > 0.0) || !std::isfinite(default_speed_))
    fail(fmt::format("default max speed must be a positive number, got {}", default_speed_));

  Map m;
  m.name_ = name_.empty() ? source_ : name_;
  std::unordered_map<std::string, NodeId> ids;
  ids.reserve(nodes_.size());
  for (NodeId i = 0; i < nodes_.size(); ++i) {
    const Node& nd = nodes_[i];
    if (nd.name.empty()) fail(fmt::format("node #{} has no name", i + 1));
    if (!std::isfinite(nd.x) || !std::isfinite(nd.y))
      fail(
          fmt::format("node {} has a non-finite pose ({}, {})", text::quoted(nd.name), nd.x, nd.y));
    if (std::abs(nd.x) > kMaxCoordinate || std::abs(nd.y) > kMaxCoordinate)
      fail(fmt::format("node {}: pose ({}, {}) is out of range: coordinates must be within +-{} m",
                       text::quoted(nd.name), nd.x, nd.y, kMaxCoordinate));
    if (!ids.emplace(nd.name, i).second)
      fail(fmt::format("duplicate node name {}", text::quoted(nd.name)));
  }
  std::unordered_set<std::uint64_t> seen_edges;
  m.edges_.reserve(edges_.size());
  for (PendingEdge& pe : edges_) {
    const std::string label =
        fmt::format("edge {} -> {}", text::one_line(pe.from, 60), text::one_line(pe.to, 60));
    auto f = ids.find(pe.from);
    if (f == ids.end())
      fail(fmt::format("{}: unknown source node {}", label, text::quoted(pe.from)));
    auto t = ids.find(pe.to);
    if (t == ids.end()) fail(fmt::format("{}: unknown target node {}", label, text::quoted(pe.to)));
    if (f->second == t->second) fail(fmt::format("{}: an edge from a node to itself", label));
    const std::uint64_t key = (std::uint64_t{f->second} << 32) | t->second;
    if (!seen_edges.insert(key).second) fail(fmt::format("{}: duplicate edge", label));
    Edge e;
    e.from = f->second;
    e.to = t->second;
    const Node &a = nodes_[e.from], &b = nodes_[e.to];
    e.length = pe.spec.length.value_or(std::hypot(a.x - b.x, a.y - b.y));
    if (!std::isfinite(e.length) || e.length < 0.0)
      fail(fmt::format("{}: length must be a non-negative number, got {}", label, e.length));
    // Two nodes at the same pose would give a zero-length edge; keep traversal times positive.
    if (e.length == 0.0) e.length = 1e-3;
    e.max_speed = pe.spec.max_speed.value_or(default_speed_);
    if (!std::isfinite(e.max_speed) || e.max_speed <= 0.0)
      fail(fmt::format("{}: max speed must be a positive number, got {}", label, e.max_speed));
    e.envelope_width = pe.spec.envelope_width;
    if (std::isnan(e.envelope_width) || e.envelope_width <= 0.0)
      fail(fmt::format("{}: envelope width must be positive, got {}", label, e.envelope_width));
    e.action = std::move(pe.spec.action);
    e.restriction = pe.spec.restriction.empty() ? "True" : std::move(pe.spec.restriction);
    m.edges_.push_back(std::move(e));
  }
  // Freed before the map derives its indexes: for a large map they are a good part of the peak
  // memory of loading it.
  // (Assigning {} would keep the storage: that is clear(), not a fresh container.)
  ids = decltype(ids)();
  seen_edges = decltype(seen_edges)();
  edges_ = decltype(edges_)();
  m.nodes_ = std::move(nodes_);
  try {
    m.derive();
  } catch (const detail::CrossingLimitError& e) {
    fail(e.what());
  }
  return m;
}

}  // namespace mrpp::map
