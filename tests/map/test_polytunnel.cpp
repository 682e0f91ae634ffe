// The polytunnel generator (mrpp/map/polytunnel.hpp) and the embedded default map.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "mrpp/core/error.hpp"
#include "mrpp/io/tmap2.hpp"
#include "mrpp/map/default_map.hpp"
#include "mrpp/map/map_stats.hpp"
#include "mrpp/map/polytunnel.hpp"

namespace {

using mrpp::map::Map;
using mrpp::map::PolytunnelParams;
using mrpp::map::RowEnds;

bool has_tag(const mrpp::map::Node& n, const std::string& tag) {
  return std::find(n.tags.begin(), n.tags.end(), tag) != n.tags.end();
}

/// Nodes reached from `start` following edge directions (forward) or against them (backward).
std::size_t reached(const Map& m, mrpp::NodeId start, bool forward) {
  std::vector<char> seen(m.node_count(), 0);
  std::deque<mrpp::NodeId> queue{start};
  seen[start] = 1;
  std::size_t count = 1;
  while (!queue.empty()) {
    const mrpp::NodeId u = queue.front();
    queue.pop_front();
    for (mrpp::EdgeId e : forward ? m.out_edges(u) : m.in_edges(u)) {
      const mrpp::NodeId v = forward ? m.edge(e).to : m.edge(e).from;
      if (!seen[v]) {
        seen[v] = 1;
        ++count;
        queue.push_back(v);
      }
    }
  }
  return count;
}

/// Strongly connected iff every node is reached from node 0 both forwards and backwards.
bool strongly_connected(const Map& m) {
  return reached(m, 0, true) == m.node_count() && reached(m, 0, false) == m.node_count();
}

/// Rows whose far end is a dead end: row nodes of degree 1.
std::size_t dead_end_rows(const Map& m) {
  std::size_t n = 0;
  for (mrpp::NodeId v = 0; v < m.node_count(); ++v) {
    if (has_tag(m.node(v), "row") && m.undirected_degree(v) == 1) ++n;
  }
  return n;
}

double share_degree_le2(const Map& m) {
  std::size_t n = 0;
  for (mrpp::NodeId v = 0; v < m.node_count(); ++v) {
    if (m.undirected_degree(v) <= 2) ++n;
  }
  return static_cast<double>(n) / static_cast<double>(m.node_count());
}

int degree(const Map& m, const std::string& name) {
  return m.undirected_degree(m.node_id(name));
}

/// Two maps are equal node by node and edge by edge (same order, same attributes).
void expect_same_map(const Map& a, const Map& b) {
  EXPECT_EQ(a.name(), b.name());
  ASSERT_EQ(a.node_count(), b.node_count());
  ASSERT_EQ(a.edge_count(), b.edge_count());
  for (mrpp::NodeId v = 0; v < a.node_count(); ++v) {
    EXPECT_EQ(a.node(v).name, b.node(v).name);
    EXPECT_EQ(a.node(v).x, b.node(v).x);
    EXPECT_EQ(a.node(v).y, b.node(v).y);
    EXPECT_EQ(a.node(v).tags, b.node(v).tags);
  }
  for (mrpp::EdgeId e = 0; e < a.edge_count(); ++e) {
    EXPECT_EQ(a.edge(e).from, b.edge(e).from);
    EXPECT_EQ(a.edge(e).to, b.edge(e).to);
    EXPECT_EQ(a.edge(e).length, b.edge(e).length);
    EXPECT_EQ(a.edge(e).max_speed, b.edge(e).max_speed);
    EXPECT_EQ(a.edge(e).action, b.edge(e).action);
  }
}

/// The same map up to the order of nodes and edges (as after a write and read back).
void expect_equivalent(const Map& a, const Map& b) {
  EXPECT_EQ(a.name(), b.name());
  ASSERT_EQ(a.node_count(), b.node_count());
  ASSERT_EQ(a.edge_count(), b.edge_count());
  for (const auto& n : a.nodes()) {
    const auto id = b.find_node(n.name);
    ASSERT_TRUE(id.has_value()) << n.name;
    EXPECT_EQ(n.x, b.node(*id).x) << n.name;
    EXPECT_EQ(n.y, b.node(*id).y) << n.name;
    EXPECT_EQ(n.tags, b.node(*id).tags) << n.name;
  }
  for (const auto& e : a.edges()) {
    const auto f = b.node_id(a.node(e.from).name), t = b.node_id(a.node(e.to).name);
    const auto id = b.find_edge(f, t);
    ASSERT_TRUE(id.has_value()) << a.node(e.from).name << " -> " << a.node(e.to).name;
    const auto& o = b.edge(*id);
    EXPECT_EQ(std::tie(e.length, e.max_speed, e.action, e.restriction),
              std::tie(o.length, o.max_speed, o.action, o.restriction));
  }
}

// ---------------------------------------------------------------------------------------------
// Case A: one tunnel of two dead-end rows, one headland lane, a one-node road.
//
//   y = 10   t0-r0-c2     t0-r1-c2        dead ends
//               |            |
//   y =  5   t0-r0-c1     t0-r1-c1        row_traversal, 0.5 m/s
//               |            |
//   y =  0   t0-r0-c0     t0-r1-c0
//               |            |            links: 2 m
//   y = -2   t0-h0-0 ---- t0-h0-1         headland: 3 m, move_base
//                            |
//   y = -4                 road-0         road: 2 x 2 m (the road leaves the node of row 2/2 = 1)
//                            |
//   y = -6                packhouse
//      x =      0            3
//
// Nodes 6 + 2 + 1 + 1 = 10. Undirected edges: rows 2 x 2, links 2, headland 1, road 2 = 9, so 18
// directed. Length: rows 2 x 10 + links 2 x 2 + headland 3 + road 4 = 31 m.
// Degrees: c2 x2 = 1, c1 x2 = 2, c0 x2 = 2, h0-0 = 2, h0-1 = 3, road-0 = 2, packhouse = 1:
// 9 of 10 nodes have degree <= 2.
PolytunnelParams case_a() {
  PolytunnelParams p;
  p.name = "case_a";
  p.tunnels = 1;
  p.rows_per_tunnel = 2;
  p.nodes_per_row = 3;
  p.row_length = 10.0;
  p.row_spacing = 3.0;
  p.row_ends = RowEnds::kDeadEnd;
  p.headland_lanes = 1;
  p.headland_offset = 2.0;
  p.road_nodes = 1;
  p.road_length = 4.0;
  return p;
}

TEST(Polytunnel, DeadEndRowsByHand) {
  const Map m = mrpp::map::generate_polytunnel(case_a());
  EXPECT_EQ(m.name(), "case_a");
  EXPECT_EQ(m.node_count(), 10u);
  EXPECT_EQ(m.edge_count(), 18u);
  EXPECT_NEAR(m.total_undirected_length(), 31.0, 1e-9);
  EXPECT_NEAR(m.total_directed_length(), 62.0, 1e-9);
  EXPECT_EQ(dead_end_rows(m), 2u);
  EXPECT_DOUBLE_EQ(share_degree_le2(m), 0.9);
  EXPECT_EQ(degree(m, "t0-h0-1"), 3);
  EXPECT_EQ(degree(m, "packhouse"), 1);
  // No back headland without open rows.
  EXPECT_FALSE(m.find_node("t0-h1-0").has_value());
  // Poses as drawn.
  const auto& c1 = m.node(m.node_id("t0-r1-c1"));
  EXPECT_DOUBLE_EQ(c1.x, 3.0);
  EXPECT_DOUBLE_EQ(c1.y, 5.0);
  const auto& ph = m.node(m.node_id("packhouse"));
  EXPECT_DOUBLE_EQ(ph.x, 3.0);
  EXPECT_DOUBLE_EQ(ph.y, -6.0);
  // Three corridors, each ending in a dead end: row 0 with the headland corner, row 1, the road.
  EXPECT_EQ(m.corridors().size(), 3u);
  EXPECT_TRUE(m.crossing_pairs().empty());
  EXPECT_TRUE(strongly_connected(m));
}

// ---------------------------------------------------------------------------------------------
// Case B: two tunnels of two open rows, one lane per headland, the packhouse straight off the
// headland (no road nodes).
//
//   y =  7   t0-h1-0 -- t0-h1-1 ------ t1-h1-0 -- t1-h1-1     back headland
//               |          |              |          |
//   y =  6   t0-r0-c1   t0-r1-c1       t1-r0-c1   t1-r1-c1
//               |          |              |          |
//   y =  0   t0-r0-c0   t0-r1-c0       t1-r0-c0   t1-r1-c0
//               |          |              |          |
//   y = -1   t0-h0-0 -- t0-h0-1 ------ t1-h0-0 -- t1-h0-1     front headland
//                                         |
//   y = -6                             packhouse                (row 4/2 = 2: t1-r0)
//      x =      0          3              7         10         (tunnel gap 4 m)
//
// Nodes 8 + 8 + 1 = 17. Undirected edges: rows 4, links 8, headlands 2 x 3, road 1 = 19, so 38
// directed; 19 - 17 + 1 = 3 independent cycles, one per row after the first. Length: rows 4 x 6
// + links 8 x 1 + headlands 2 x (3 + 4 + 3) + road 5 = 57 m. Degree <= 2: 8 row nodes, the 4
// headland corners and the packhouse = 13 of 17.
PolytunnelParams case_b() {
  PolytunnelParams p;
  p.tunnels = 2;
  p.rows_per_tunnel = 2;
  p.nodes_per_row = 2;
  p.row_length = 6.0;
  p.row_spacing = 3.0;
  p.tunnel_spacing = 4.0;
  p.row_ends = RowEnds::kOpen;
  p.headland_lanes = 1;
  p.headland_offset = 1.0;
  p.road_nodes = 0;
  p.road_length = 5.0;
  return p;
}

TEST(Polytunnel, OpenRowsAcrossTwoTunnelsByHand) {
  const Map m = mrpp::map::generate_polytunnel(case_b());
  EXPECT_EQ(m.node_count(), 17u);
  EXPECT_EQ(m.edge_count(), 38u);
  EXPECT_NEAR(m.total_undirected_length(), 57.0, 1e-9);
  EXPECT_EQ(dead_end_rows(m), 0u);
  EXPECT_DOUBLE_EQ(share_degree_le2(m), 13.0 / 17.0);
  EXPECT_EQ(degree(m, "t1-h0-0"), 4);  // both lane neighbours, its row and the packhouse
  EXPECT_EQ(degree(m, "t0-h1-1"), 3);
  EXPECT_DOUBLE_EQ(m.node(m.node_id("t1-r0-c1")).x, 7.0);
  EXPECT_DOUBLE_EQ(m.node(m.node_id("t1-h1-1")).y, 7.0);
  // The two middle rows are corridors of their own; the outer rows take a headland corner along.
  EXPECT_EQ(m.corridors().size(), 5u);
  double longest = 0.0;
  for (const auto& c : m.corridors()) longest = std::max(longest, c.length);
  EXPECT_NEAR(longest, 3.0 + 1.0 + 6.0 + 1.0 + 3.0, 1e-9);
  EXPECT_TRUE(m.crossing_pairs().empty());
  EXPECT_TRUE(strongly_connected(m));
}

// ---------------------------------------------------------------------------------------------
// Case C: one tunnel of three open rows, two-lane headlands with diagonals (a triangulated
// ladder), a one-node road. Row spacing 3 m and lane spacing 4 m make every diagonal 5 m.
//
//   y =  9   t0-h1-0-l1 -- t0-h1-1-l1 -- t0-h1-2-l1     back headland, lane 1
//                |       /      |       /      |
//   y =  5   t0-h1-0 ----- t0-h1-1 ----- t0-h1-2        back headland, lane 0
//                |              |              |
//   y =  4   t0-r0-c1      t0-r1-c1      t0-r2-c1
//                |              |              |
//   y =  0   t0-r0-c0      t0-r1-c0      t0-r2-c0
//                |              |              |
//   y = -1   t0-h0-0 ----- t0-h0-1 ----- t0-h0-2        front headland, lane 0
//                |       \      |       \      |
//   y = -5   t0-h0-0-l1 -- t0-h0-1-l1 -- t0-h0-2-l1     front headland, lane 1
//                               |
//   y = -9                    road-0
//                               |
//   y = -13                 packhouse
//      x =       0              3              6
//
// Nodes 6 + 2 x 2 x 3 + 1 + 1 = 20. Undirected edges: rows 3, links 6, per headland 4 lane edges
// + 3 rungs + 2 diagonals = 9, road 2 = 29, so 58 directed; 29 - 20 + 1 = 10 cycles. Length:
// rows 3 x 4 + links 6 x 1 + 2 x (4 x 3 + 3 x 4 + 2 x 5) + road 8 = 94 m. Degree <= 2: 6 row
// nodes, the two lane-1 corners at x = 0, road-0 and the packhouse = 10 of 20.
PolytunnelParams case_c() {
  PolytunnelParams p;
  p.tunnels = 1;
  p.rows_per_tunnel = 3;
  p.nodes_per_row = 2;
  p.row_length = 4.0;
  p.row_spacing = 3.0;
  p.row_ends = RowEnds::kOpen;
  p.headland_lanes = 2;
  p.headland_diagonals = true;
  p.lane_spacing = 4.0;
  p.headland_offset = 1.0;
  p.road_nodes = 1;
  p.road_length = 8.0;
  return p;
}

TEST(Polytunnel, TriangulatedLadderHeadlandsByHand) {
  const Map m = mrpp::map::generate_polytunnel(case_c());
  EXPECT_EQ(m.node_count(), 20u);
  EXPECT_EQ(m.edge_count(), 58u);
  EXPECT_NEAR(m.total_undirected_length(), 94.0, 1e-9);
  EXPECT_EQ(dead_end_rows(m), 0u);
  EXPECT_DOUBLE_EQ(share_degree_le2(m), 0.5);
  EXPECT_EQ(degree(m, "t0-h0-1"), 5);     // lane neighbours, row, rung, diagonal
  EXPECT_EQ(degree(m, "t0-h0-1-l1"), 5);  // lane neighbours, rung, diagonal, road
  EXPECT_EQ(degree(m, "t0-h0-0-l1"), 2);
  const auto diag = m.find_edge(m.node_id("t0-h0-0"), m.node_id("t0-h0-1-l1"));
  ASSERT_TRUE(diag.has_value());
  EXPECT_NEAR(m.edge(*diag).length, 5.0, 1e-12);
  EXPECT_FALSE(m.find_edge(m.node_id("t0-h0-1"), m.node_id("t0-h0-0-l1")).has_value());
  EXPECT_DOUBLE_EQ(m.node(m.node_id("t0-h1-2-l1")).y, 9.0);
  EXPECT_DOUBLE_EQ(m.node(m.node_id("packhouse")).y, -13.0);
  EXPECT_TRUE(m.crossing_pairs().empty());
  EXPECT_TRUE(strongly_connected(m));

  // Without diagonals: 4 undirected edges (8 directed) and 20 m fewer.
  PolytunnelParams p = case_c();
  p.headland_diagonals = false;
  const Map plain = mrpp::map::generate_polytunnel(p);
  EXPECT_EQ(plain.edge_count(), 50u);
  EXPECT_NEAR(plain.total_undirected_length(), 74.0, 1e-9);
}

TEST(Polytunnel, ActionsSpeedsAndTags) {
  const Map m = mrpp::map::generate_polytunnel(case_c());
  for (const auto& e : m.edges()) {
    const auto& a = m.node(e.from);
    const auto& b = m.node(e.to);
    ASSERT_NE(e.reverse, mrpp::kNoEdge) << "every edge is two-way";
    if (has_tag(a, "row") || has_tag(b, "row")) {
      EXPECT_EQ(e.action, "row_traversal");
      EXPECT_DOUBLE_EQ(e.max_speed, 0.5);
    } else {
      EXPECT_EQ(e.action, "move_base");
      EXPECT_DOUBLE_EQ(e.max_speed, 1.0);
    }
  }
  EXPECT_TRUE(has_tag(m.node(m.node_id("t0-h1-1-l1")), "headland"));
  EXPECT_TRUE(has_tag(m.node(m.node_id("road-0")), "road"));
  EXPECT_TRUE(has_tag(m.node(m.node_id("packhouse")), "packhouse"));

  PolytunnelParams p = case_c();
  p.row_speed = 0.3;
  p.headland_speed = 0.8;
  p.road_speed = 1.5;
  const Map fast = mrpp::map::generate_polytunnel(p);
  auto speed = [&](const char* a, const char* b) {
    return fast.edge(*fast.find_edge(fast.node_id(a), fast.node_id(b))).max_speed;
  };
  EXPECT_DOUBLE_EQ(speed("t0-r0-c0", "t0-r0-c1"), 0.3);
  EXPECT_DOUBLE_EQ(speed("t0-h0-0", "t0-r0-c0"), 0.3);
  EXPECT_DOUBLE_EQ(speed("t0-h0-0", "t0-h0-1"), 0.8);
  EXPECT_DOUBLE_EQ(speed("road-0", "packhouse"), 1.5);
  EXPECT_DOUBLE_EQ(fast.max_edge_speed(), 1.5);
}

TEST(Polytunnel, RowEndsNames) {
  EXPECT_EQ(mrpp::map::to_string(RowEnds::kOpen), "open");
  EXPECT_EQ(mrpp::map::to_string(RowEnds::kDeadEnd), "dead-end");
  EXPECT_EQ(mrpp::map::parse_row_ends("dead-end"), RowEnds::kDeadEnd);
  EXPECT_EQ(mrpp::map::parse_row_ends("open"), RowEnds::kOpen);
  EXPECT_FALSE(mrpp::map::parse_row_ends("closed").has_value());
}

// ---------------------------------------------------------------------------------------------
// The default map. Paper (Section IV): 414 nodes, 1050 directed edges, over 3.6 km of path.
// Ours: 24 open rows (4 tunnels x 6) of 13 nodes (129 m), two-lane triangulated headlands at both
// ends, a short 5-node, 50 m road to the packhouse (a long single-track dead-end road would be the
// bottleneck of every collision-free planner; see docs/polytunnel.md). Tolerances: nodes exact,
// directed edges within 1 %, undirected length within 1 % and not under 3.6 km.

TEST(DefaultMap, ExactStatistics) {
  const Map& m = *mrpp::map::default_map();
  EXPECT_EQ(&m, mrpp::map::default_map().get()) << "built once";
  EXPECT_EQ(m.name(), "polytunnel_farm");

  EXPECT_EQ(m.node_count(), 414u);  // 24 x 13 rows + 2 x 2 x 24 headland + 5 road + packhouse
  // Undirected: rows 24 x 12 + links 48 + lanes 4 x 23 + rungs 48 + diagonals 46 + road 6 = 528.
  EXPECT_EQ(m.edge_count(), 1056u);
  // Rows 24 x 129, links 48 x 2, lanes 4 x (20 x 1.25 + 3 x 3.6), rungs 48 x 2,
  // diagonals 2 x (20 x |(1.25, 2)| + 3 x |(3.6, 2)|), road 50.
  const double length = 24 * 129.0 + 48 * 2.0 + 4 * (20 * 1.25 + 3 * 3.6) + 48 * 2.0 +
                        2 * (20 * std::hypot(1.25, 2.0) + 3 * std::hypot(3.6, 2.0)) + 50.0;
  EXPECT_NEAR(m.total_undirected_length(), length, 1e-6);
  EXPECT_NEAR(m.total_undirected_length(), 3600.249, 1e-3);
  EXPECT_NEAR(m.total_directed_length(), 2 * length, 1e-6);

  // Against the paper, within the tolerances above.
  EXPECT_EQ(m.node_count(), 414u);
  EXPECT_LE(std::abs(static_cast<double>(m.edge_count()) - 1050.0), 0.01 * 1050.0);
  EXPECT_GE(m.total_undirected_length(), 3600.0);
  EXPECT_LE(std::abs(m.total_undirected_length() - 3600.0), 0.01 * 3600.0);

  const mrpp::map::MapStats s = mrpp::map::compute_stats(m);
  EXPECT_EQ(s.two_way_pairs, 528u);
  EXPECT_EQ(s.degree_histogram,
            (std::map<int, std::size_t>{{1, 1}, {2, 319}, {3, 4}, {4, 45}, {5, 45}}));
  EXPECT_DOUBLE_EQ(s.share_degree_le2, 320.0 / 414.0);  // 77.3 %
  EXPECT_EQ(s.articulation_points, 6u);                 // the 5 road nodes and the junction
  EXPECT_EQ(s.corridors, 27u);                          // 24 rows, the road, two lane-1 corners
  // The longest corridors are the rows (129 m plus a 2 m link at either end), not the 50 m road.
  EXPECT_NEAR(s.longest_corridor_m, 133.0, 1e-9);
  EXPECT_EQ(s.longest_corridor_nodes, 13u);
  EXPECT_EQ(s.dead_end_corridors, 1u);  // the road
  EXPECT_EQ(s.crossing_pairs, 0u);
  EXPECT_EQ(s.weak_components, 1u);
  EXPECT_EQ(dead_end_rows(m), 0u);

  // The road: 5 nodes and the packhouse, 6 edges of 50/6 m, the only dead-end corridor.
  const mrpp::NodeId packhouse = m.node_id("packhouse");
  const auto road = std::find_if(m.corridors().begin(), m.corridors().end(), [&](const auto& c) {
    return std::find(c.nodes.begin(), c.nodes.end(), packhouse) != c.nodes.end();
  });
  ASSERT_NE(road, m.corridors().end());
  EXPECT_EQ(road->nodes.size(), 6u);
  EXPECT_NEAR(road->length, 50.0, 1e-9);
  EXPECT_DOUBLE_EQ(m.node(packhouse).y, -4.0 - 50.0);
}

// The earlier long-road variant (docs/polytunnel.md, for a far packhouse): the same node and edge
// counts, 3604.2 m, and the 270 m road as the longest corridor.
TEST(DefaultMap, LongRoadVariant) {
  PolytunnelParams p;
  p.road_nodes = 29;
  p.road_length = 270.0;
  p.nodes_per_row = 12;
  p.row_length = 120.0;
  const Map m = mrpp::map::generate_polytunnel(p);
  EXPECT_EQ(m.node_count(), 414u);
  EXPECT_EQ(m.edge_count(), 1056u);
  EXPECT_NEAR(m.total_undirected_length(), 3604.249, 1e-3);
  const mrpp::map::MapStats s = mrpp::map::compute_stats(m);
  EXPECT_EQ(s.degree_histogram,
            (std::map<int, std::size_t>{{1, 1}, {2, 319}, {3, 4}, {4, 45}, {5, 45}}));
  EXPECT_EQ(s.articulation_points, 30u);
  EXPECT_EQ(s.corridors, 27u);
  EXPECT_NEAR(s.longest_corridor_m, 270.0, 1e-9);
  EXPECT_EQ(s.longest_corridor_nodes, 30u);
}

TEST(DefaultMap, RowsAreLongSingleTrackCorridors) {
  const Map& m = *mrpp::map::default_map();
  const PolytunnelParams p = mrpp::map::default_polytunnel_params();
  EXPECT_DOUBLE_EQ(p.row_speed, 0.5);
  EXPECT_DOUBLE_EQ(p.headland_speed, 1.0);
  std::size_t row_corridors = 0;
  for (const auto& c : m.corridors()) {
    const bool all_row = std::all_of(c.nodes.begin(), c.nodes.end(),
                                     [&](mrpp::NodeId v) { return has_tag(m.node(v), "row"); });
    if (!all_row) continue;
    ++row_corridors;
    EXPECT_EQ(c.nodes.size(), 13u);
    EXPECT_NEAR(c.length, 133.0, 1e-9);  // the row plus a 2 m link at either end
    EXPECT_TRUE(has_tag(m.node(c.end_a), "headland"));
    EXPECT_TRUE(has_tag(m.node(c.end_b), "headland"));
  }
  EXPECT_EQ(row_corridors, 24u);
  for (mrpp::NodeId v = 0; v < m.node_count(); ++v) {
    if (has_tag(m.node(v), "row")) {
      EXPECT_EQ(m.undirected_degree(v), 2) << m.node(v).name;
    }
  }
  // Readable names.
  for (const char* name : {"t0-r0-c0", "t3-r5-c12", "t2-h0-0", "t1-h1-4-l1", "road-4"})
    EXPECT_TRUE(m.find_node(name).has_value()) << name;
  EXPECT_FALSE(m.find_node("t0-r0-c13").has_value());
  EXPECT_FALSE(m.find_node("road-5").has_value());
  EXPECT_TRUE(strongly_connected(m));
}

TEST(DefaultMap, ParamsAreTheStructDefaults) {
  const PolytunnelParams d = mrpp::map::default_polytunnel_params();
  const PolytunnelParams s{};
  EXPECT_EQ(d.tunnels, s.tunnels);
  EXPECT_EQ(d.rows_per_tunnel, s.rows_per_tunnel);
  EXPECT_EQ(d.nodes_per_row, s.nodes_per_row);
  EXPECT_EQ(d.road_nodes, s.road_nodes);
  EXPECT_EQ(d.road_length, s.road_length);
  expect_same_map(mrpp::map::generate_polytunnel(s), *mrpp::map::default_map());
}

TEST(Polytunnel, Deterministic) {
  expect_same_map(mrpp::map::generate_polytunnel(case_c()),
                  mrpp::map::generate_polytunnel(case_c()));
  expect_same_map(mrpp::map::generate_polytunnel(PolytunnelParams{}),
                  mrpp::map::generate_polytunnel(PolytunnelParams{}));
}

TEST(Polytunnel, VariantsHaveNoCrossingsAndStayConnected) {
  for (std::size_t lanes : {1u, 2u, 3u}) {
    for (bool diagonals : {false, true}) {
      for (RowEnds ends : {RowEnds::kOpen, RowEnds::kDeadEnd}) {
        for (std::size_t road : {0u, 3u}) {
          PolytunnelParams p;
          p.tunnels = 3;
          p.rows_per_tunnel = 3;
          p.nodes_per_row = 4;
          p.row_length = 20.0;
          p.headland_lanes = lanes;
          p.headland_diagonals = diagonals;
          p.row_ends = ends;
          p.road_nodes = road;
          const Map m = mrpp::map::generate_polytunnel(p);
          SCOPED_TRACE(testing::Message()
                       << "lanes " << lanes << " diagonals " << diagonals << " ends "
                       << mrpp::map::to_string(ends) << " road " << road);
          EXPECT_TRUE(m.crossing_pairs().empty());
          EXPECT_TRUE(strongly_connected(m));
          EXPECT_EQ(dead_end_rows(m), ends == RowEnds::kDeadEnd ? 9u : 0u);
          const std::size_t sides = ends == RowEnds::kOpen ? 2 : 1;
          EXPECT_EQ(m.node_count(), 9 * 4 + sides * lanes * 9 + road + 1);
        }
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Bad parameters: MapError from "polytunnel generator", naming the parameter.

void expect_bad(const PolytunnelParams& p, const std::string& field) {
  try {
    (void)mrpp::map::generate_polytunnel(p);
    ADD_FAILURE() << "no error for " << field;
  } catch (const mrpp::MapError& e) {
    EXPECT_EQ(e.source(), "polytunnel generator");
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "one line";
  }
}

TEST(Polytunnel, BadParametersNameTheParameter) {
  auto with = [](auto change) {
    PolytunnelParams p;
    change(p);
    return p;
  };
  expect_bad(with([](auto& p) { p.tunnels = 0; }), "tunnels");
  expect_bad(with([](auto& p) { p.rows_per_tunnel = 0; }), "rows_per_tunnel");
  expect_bad(with([](auto& p) { p.nodes_per_row = 1; }), "nodes_per_row");
  expect_bad(with([](auto& p) { p.headland_lanes = 0; }), "headland_lanes");
  expect_bad(with([](auto& p) { p.row_length = 0.0; }), "row_length");
  expect_bad(with([](auto& p) { p.row_spacing = -1.0; }), "row_spacing");
  expect_bad(with([](auto& p) { p.tunnel_spacing = std::nan(""); }), "tunnel_spacing");
  expect_bad(with([](auto& p) { p.headland_offset = 0.0; }), "headland_offset");
  expect_bad(with([](auto& p) { p.lane_spacing = -0.5; }), "lane_spacing");
  expect_bad(with([](auto& p) { p.road_length = INFINITY; }), "road_length");
  expect_bad(with([](auto& p) { p.row_speed = 0.0; }), "row_speed");
  expect_bad(with([](auto& p) { p.headland_speed = -1.0; }), "headland_speed");
  expect_bad(with([](auto& p) { p.road_speed = 0.0; }), "road_speed");
  expect_bad(with([](auto& p) { p.road_nodes = 2'000'000; }), "road_nodes");
  expect_bad(with([](auto& p) {
               p.tunnels = 1000;
               p.rows_per_tunnel = 1000;
             }),
             "nodes_per_row");  // too many nodes in total: the message lists the counts
}

// ---------------------------------------------------------------------------------------------
// `mrpp map generate polytunnel` writes the default map by default, and the options reach the
// generator.

int run(const std::string& args) {
  const std::string cmd = std::string(MRPP_BINARY) + " " + args + " >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(GenerateCommand, WritesTheDefaultMapAndTakesOptions) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("mrpp_test_polytunnel_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto file = dir / "default.tmap2";
  ASSERT_EQ(run("map generate polytunnel -o " + file.string()), 0);
  const Map read = mrpp::io::read_tmap2(file);
  expect_equivalent(read, *mrpp::map::default_map());

  const auto small = dir / "small.tmap2";
  ASSERT_EQ(run("map generate polytunnel --tunnels 1 --rows-per-tunnel 3 --nodes-per-row 2 "
                "--row-length 4 --row-spacing 3 --headland-lanes 2 --lane-spacing 4 "
                "--headland-offset 1 --road-nodes 1 --road-length 8 --row-ends open "
                "--headland-diagonals true -o " +
                small.string()),
            0);
  expect_equivalent(mrpp::io::read_tmap2(small), [] {
    PolytunnelParams p = case_c();
    p.name = PolytunnelParams{}.name;
    return mrpp::map::generate_polytunnel(p);
  }());

  EXPECT_EQ(run("map generate polytunnel --tunnels 0 -o " + (dir / "bad.tmap2").string()), 2);
  EXPECT_EQ(run("map generate polytunnel --row-ends closed -o " + (dir / "bad.tmap2").string()), 2);
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.tmap2"));
  std::filesystem::remove_all(dir);
}

}  // namespace
