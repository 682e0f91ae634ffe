// The map model's derived structures and the builder's validation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "mrpp/core/error.hpp"
#include "mrpp/io/map_file.hpp"
#include "mrpp/map/map.hpp"
#include "mrpp/map/map_stats.hpp"
#include "support/ascii_map.hpp"

using mrpp::NodeId;
using mrpp::map::Map;
using mrpp::map::MapBuilder;
using mrpp::test::ascii_map;

namespace {

// A headland (h1-h2-h3) with a two-node dead-end row off h2, and a loop h1-l1-h3:
//
//   l1-------l2
//   |         |
//   h1---h2---h3
//        |
//        r1
//        |
//        r2
const char* kFarm =
    "l1-------l2\n"
    "|         |\n"
    "h1---h2---h3\n"
    "     |\n"
    "     r1\n"
    "     |\n"
    "     r2\n";

std::vector<std::string> names(const Map& m, const std::vector<NodeId>& ids) {
  std::vector<std::string> out;
  for (NodeId n : ids) out.push_back(m.node(n).name);
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST(MapModel, AdjacencyDegreeAndReverseEdges) {
  const Map m = ascii_map("farm", kFarm);
  EXPECT_EQ(m.node_count(), 7u);
  EXPECT_EQ(m.edge_count(), 14u);  // 7 two-way links
  const NodeId h2 = m.node_id("h2");
  EXPECT_EQ(m.undirected_degree(h2), 3);
  EXPECT_EQ(m.out_edges(h2).size(), 3u);
  EXPECT_EQ(m.in_edges(h2).size(), 3u);
  for (mrpp::EdgeId e = 0; e < m.edge_count(); ++e) {
    const auto& ed = m.edge(e);
    ASSERT_NE(ed.reverse, mrpp::kNoEdge);
    EXPECT_EQ(m.edge(ed.reverse).from, ed.to);
  }
  EXPECT_NEAR(m.total_directed_length(), 2.0 * m.total_undirected_length(), 1e-9);
}

TEST(MapModel, ArticulationPointsAreTheCutNodes) {
  const Map m = ascii_map("farm", kFarm);
  // Removing h2 cuts the row off; removing r1 cuts r2 off. The loop keeps h1 and h3 safe.
  EXPECT_EQ(names(m, m.articulation_points()), (std::vector<std::string>{"h2", "r1"}));
}

TEST(MapModel, CorridorsAreChainsOfDegreeTwoOrLess) {
  const Map m = ascii_map("farm", kFarm);
  // h1 and h3 have two neighbours each, so the loop h1-l1-l2-h3 is one chain bounded by h2 at
  // both ends; the dead-end row r1-r2 is bounded by h2 and by its own last node r2.
  ASSERT_EQ(m.corridors().size(), 2u);
  int dead_ends = 0;
  for (const auto& c : m.corridors()) {
    std::vector<NodeId> nodes = c.nodes;
    if (names(m, nodes) == std::vector<std::string>{"r1", "r2"}) {
      ++dead_ends;
      const bool bounded = (m.node(c.end_a).name == "h2" && m.node(c.end_b).name == "r2") ||
                           (m.node(c.end_b).name == "h2" && m.node(c.end_a).name == "r2");
      EXPECT_TRUE(bounded);
    } else {
      EXPECT_EQ(names(m, nodes), (std::vector<std::string>{"h1", "h3", "l1", "l2"}));
      EXPECT_EQ(m.node(c.end_a).name, "h2");
      EXPECT_EQ(m.node(c.end_b).name, "h2");
      // Columns are 1 m, lines 2 m: h2-h1 5, h1-l1 4, l1-l2 9, l2-h3 sqrt(1 + 16), h3-h2 5.
      EXPECT_NEAR(c.length, 5.0 + 4.0 + 9.0 + std::sqrt(17.0) + 5.0, 1e-9);
    }
  }
  EXPECT_EQ(dead_ends, 1);
  const auto s = mrpp::map::compute_stats(m);
  EXPECT_EQ(s.dead_end_corridors, 1u);
  EXPECT_EQ(s.weak_components, 1u);
  EXPECT_DOUBLE_EQ(s.share_degree_le2, 6.0 / 7.0);  // all but h2
}

TEST(MapModel, ADeadEndRowsMouthIsItsBoundOnTheOpenSide) {
  // Branching nodes h2 and h3 joined by two through corridors (h1-t1-t2 and h4), a dead-end row
  // r1-r2 off h2, a one-node spur s1 off h3, and apart from them a ring (c1..c4).
  //
  //   h1---t1---t2---h3---s1   c1---c2
  //   |              |         |    |
  //   h2-------------h4        c4---c3
  //   |
  //   r1
  //   |
  //   r2
  const Map m = ascii_map("rows",
                          "h1---t1---t2---h3---s1   c1---c2\n"
                          "|              |         |    |\n"
                          "h2-------------h4        c4---c3\n"
                          "|\n"
                          "r1\n"
                          "|\n"
                          "r2\n");
  const auto by_first = [&](const std::string& name) -> const mrpp::map::Corridor& {
    const NodeId v = m.node_id(name);
    for (const auto& c : m.corridors())
      if (std::find(c.nodes.begin(), c.nodes.end(), v) != c.nodes.end()) return c;
    throw std::runtime_error("no corridor holds " + name);
  };
  const auto& row = by_first("r1");
  EXPECT_TRUE(row.dead_end_row());
  EXPECT_FALSE(row.ring());
  EXPECT_EQ(row.mouth(), m.node_id("h2"));
  const auto& spur = by_first("s1");
  EXPECT_TRUE(spur.dead_end_row());
  EXPECT_EQ(spur.mouth(), m.node_id("h3"));
  const auto& through = by_first("t1");
  EXPECT_FALSE(through.dead_end_row());
  EXPECT_EQ(through.mouth(), mrpp::kNoNode);
  // The ring's bounds are its own first node at both ends: dead_end_row() holds, and its mouth
  // is that node, but ring() tells it apart.
  const auto& ring = by_first("c1");
  EXPECT_TRUE(ring.ring());
  EXPECT_TRUE(ring.dead_end_row());
  EXPECT_EQ(ring.mouth(), ring.nodes.front());
  EXPECT_FALSE(row.ring() || spur.ring() || through.ring());
}

TEST(MapModel, CrossingEdgesAreFoundAwayFromSharedEndpoints) {
  //  a   b
  //   \ /      a-d and b-c cross at their middles; a-b and c-d do not.
  //   / \.
  //  c   d
  MapBuilder b("x");
  b.add_node("a", 0, 2);
  b.add_node("b", 2, 2);
  b.add_node("c", 0, 0);
  b.add_node("d", 2, 0);
  b.add_two_way_edge("a", "d");
  b.add_two_way_edge("b", "c");
  b.add_two_way_edge("a", "b");
  b.add_edge("c", "d");
  const Map m = std::move(b).build();
  // a-d (2 directed) x b-c (2 directed) = 4 pairs.
  EXPECT_EQ(m.crossing_pairs().size(), 4u);
  const auto ad = *m.find_edge(m.node_id("a"), m.node_id("d"));
  const auto ab = *m.find_edge(m.node_id("a"), m.node_id("b"));
  EXPECT_EQ(m.crossing_edges(ad).size(), 2u);
  EXPECT_TRUE(m.crossing_edges(ab).empty());
}

TEST(MapBuilder, RejectsBadInputNamingTheThingAtFault) {
  auto message = [](auto&& build) -> std::string {
    try {
      build();
    } catch (const mrpp::MapError& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_NE(message([] { (void)MapBuilder("empty.tmap2").build(); }).find("no nodes"),
            std::string::npos);
  EXPECT_NE(message([] {
              MapBuilder b("dup.tmap2");
              b.add_node("a", 0, 0);
              b.add_node("a", 1, 0);
              (void)std::move(b).build();
            }).find("duplicate node name 'a'"),
            std::string::npos);
  EXPECT_NE(message([] {
              MapBuilder b("edge.tmap2");
              b.add_node("a", 0, 0);
              b.add_edge("a", "zz");
              (void)std::move(b).build();
            }).find("unknown target node 'zz'"),
            std::string::npos);
  const std::string speed = message([] {
    MapBuilder b("speed.tmap2");
    b.add_node("a", 0, 0);
    b.add_node("b", 1, 0);
    mrpp::map::EdgeSpec s;
    s.max_speed = 0.0;
    b.add_edge("a", "b", s);
    (void)std::move(b).build();
  });
  EXPECT_NE(speed.find("speed.tmap2"), std::string::npos);
  EXPECT_NE(speed.find("edge a -> b"), std::string::npos);
  EXPECT_NE(message([] {
              MapBuilder b("nan.tmap2");
              b.add_node("a", std::nan(""), 0);
              (void)std::move(b).build();
            }).find("non-finite"),
            std::string::npos);
}

namespace {

// Exact directed distances from `s` over every edge (independent of Landmarks' own Dijkstra).
std::vector<double> bellman_ford(const mrpp::map::Map& m, mrpp::NodeId s) {
  std::vector<double> d(m.node_count(), std::numeric_limits<double>::infinity());
  d[s] = 0.0;
  for (bool changed = true; changed;) {
    changed = false;
    for (const auto& e : m.edges()) {
      if (d[e.from] + e.length < d[e.to]) {
        d[e.to] = d[e.from] + e.length;
        changed = true;
      }
    }
  }
  return d;
}

}  // namespace

TEST(Landmarks, LowerBoundNeverExceedsTheDistanceAndIsExactFromALandmark) {
  const auto m = mrpp::io::read_map(std::string(MRPP_DATA_DIR) + "/maps/riseholme.tmap2");
  const auto& lm = m.landmarks();
  ASSERT_EQ(lm.count(), 8u);
  std::vector<mrpp::NodeId> sorted = lm.nodes();
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(std::unique(sorted.begin(), sorted.end()), sorted.end());  // distinct landmarks
  double tight = 0.0, total = 0.0;
  for (mrpp::NodeId v = 0; v < m.node_count(); v += 7) {
    const auto truth = bellman_ford(m, v);
    for (mrpp::NodeId g = 0; g < m.node_count(); g += 5) {
      const double lb = lm.lower_bound(v, lm.row(g));
      if (truth[g] == std::numeric_limits<double>::infinity()) continue;
      EXPECT_LE(lb, truth[g] + 1e-9) << m.node(v).name << " -> " << m.node(g).name;
      tight += lb;
      total += truth[g];
    }
  }
  EXPECT_GT(tight, 0.5 * total);  // a useful bound, not zero everywhere
  for (mrpp::NodeId l : lm.nodes()) {
    const auto truth = bellman_ford(m, l);
    for (mrpp::NodeId g = 0; g < m.node_count(); g += 3) {
      if (truth[g] == std::numeric_limits<double>::infinity()) continue;
      EXPECT_NEAR(lm.lower_bound(l, lm.row(g)), truth[g], 1e-9);
    }
  }
}
