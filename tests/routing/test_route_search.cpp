// Route search against brute force on small random graphs, permissions, blocking and prefixes.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <set>

#include "mrpp/core/error.hpp"
#include "mrpp/map/map.hpp"
#include "mrpp/routing/connectivity.hpp"
#include "mrpp/routing/permissions.hpp"
#include "mrpp/routing/route_search.hpp"

using mrpp::NodeId;
using mrpp::map::Map;
using mrpp::map::MapBuilder;
namespace routing = mrpp::routing;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Random directed graph: n nodes in a 10 x 10 m square, each with up to 3 random out-edges with
// random speed limits.
Map random_map(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> pos(0.0, 10.0), speed(0.2, 1.5);
  std::uniform_int_distribution<int> pick(0, n - 1), deg(0, 3);
  MapBuilder b("random");
  for (int i = 0; i < n; ++i)
    b.add_node(std::string("n").append(std::to_string(i)), pos(rng), pos(rng));
  std::set<std::pair<int, int>> seen;
  for (int i = 0; i < n; ++i) {
    for (int k = deg(rng); k > 0; --k) {
      const int j = pick(rng);
      if (j == i || !seen.insert({i, j}).second) continue;
      mrpp::map::EdgeSpec s;
      s.max_speed = speed(rng);
      b.add_edge(std::string("n").append(std::to_string(i)),
                 std::string("n").append(std::to_string(j)), s);
    }
  }
  return std::move(b).build();
}

// Exhaustive search over simple paths: the true optimum, independent of A*.
double brute_force(const Map& m, NodeId s, NodeId g, bool by_time, double speed,
                   const routing::NodeSet* blocked) {
  double best = kInf;
  std::vector<char> on(m.node_count(), 0);
  std::function<void(NodeId, double)> dfs = [&](NodeId u, double cost) {
    if (cost >= best) return;
    if (u == g) {
      best = cost;
      return;
    }
    on[u] = 1;
    for (auto e : m.out_edges(u)) {
      const NodeId v = m.edge(e).to;
      if (on[v] || (blocked && blocked->contains(v))) continue;
      dfs(v, cost + (by_time ? routing::traversal_time(m.edge(e), speed) : m.edge(e).length));
    }
    on[u] = 0;
  };
  dfs(s, 0.0);
  return best;
}

}  // namespace

TEST(RouteSearch, MatchesBruteForceOnRandomGraphs) {
  std::mt19937 rng(7);
  int checked = 0, found = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Map m = random_map(rng, 9);
    routing::RouteSearch search(m);
    routing::NodeSet blocked(m.node_count());
    for (int q = 0; q < 12; ++q) {
      const NodeId s = static_cast<NodeId>(rng() % m.node_count());
      const NodeId g = static_cast<NodeId>(rng() % m.node_count());
      blocked.clear();
      if (q % 3 == 0) blocked.insert(static_cast<NodeId>(rng() % m.node_count()));
      for (bool by_time : {false, true}) {
        routing::SearchOptions so;
        so.metric = by_time ? routing::CostMetric::kTime : routing::CostMetric::kDistance;
        so.speed = 0.8;
        so.blocked = &blocked;
        const auto r = search.shortest(s, g, so);
        const bool goal_blocked = s != g && blocked.contains(g);
        const double truth = goal_blocked ? kInf : brute_force(m, s, g, by_time, 0.8, &blocked);
        ++checked;
        if (truth == kInf) {
          EXPECT_FALSE(r.has_value());
          continue;
        }
        ASSERT_TRUE(r.has_value());
        ++found;
        EXPECT_NEAR(by_time ? r->time : r->length, truth, 1e-9);
        EXPECT_EQ(r->nodes.front(), s);
        EXPECT_EQ(r->nodes.back(), g);
        for (std::size_t i = 1; i < r->nodes.size(); ++i) {
          EXPECT_TRUE(m.find_edge(r->nodes[i - 1], r->nodes[i]).has_value());
          if (i + 1 < r->nodes.size() || s != g) {
            EXPECT_FALSE(blocked.contains(r->nodes[i]));
          }
        }
      }
    }
  }
  EXPECT_EQ(checked, 60 * 12 * 2);
  EXPECT_GT(found, checked / 4);  // the sample must exercise real routes, not only "none"
}

TEST(RouteSearch, TimeCostUsesEdgeSpeedLimitsAndRobotSpeed) {
  // a --(10 m, 0.5 m/s)-- b --(10 m, 2 m/s)-- c ; a --(25 m, 2 m/s)-- c
  MapBuilder bld("speeds");
  bld.add_node("a", 0, 0);
  bld.add_node("b", 10, 0);
  bld.add_node("c", 20, 0);
  mrpp::map::EdgeSpec slow, fast, detour;
  slow.max_speed = 0.5;
  fast.max_speed = 2.0;
  detour.max_speed = 2.0;
  detour.length = 25.0;
  bld.add_edge("a", "b", slow);
  bld.add_edge("b", "c", fast);
  bld.add_edge("a", "c", detour);
  const Map m = std::move(bld).build();
  routing::RouteSearch search(m);
  routing::SearchOptions so;
  so.speed = 1.0;
  // By distance: a-b-c, 20 m. By time at 1 m/s: a-b-c takes 20 + 10 = 30 s, a-c takes 25 s.
  EXPECT_EQ(search.shortest(0, 2, so)->nodes.size(), 3u);
  so.metric = routing::CostMetric::kTime;
  const auto r = search.shortest(0, 2, so);
  EXPECT_EQ(r->nodes.size(), 2u);
  EXPECT_NEAR(r->time, 25.0, 1e-12);
  // Prefix distance and time along a-b-c, as GetPriorities uses them.
  const std::vector<NodeId> abc{0, 1, 2};
  EXPECT_DOUBLE_EQ(routing::route_prefix_distance(m, abc, 2), 20.0);
  EXPECT_DOUBLE_EQ(routing::route_prefix_time(m, abc, 2, 1.0), 30.0);
  EXPECT_DOUBLE_EQ(routing::route_prefix_time(m, abc, 1, 0.25), 40.0);  // robot slower than limit
  EXPECT_EQ(routing::route_prefix_distance(m, abc, 7), kInf);
}

TEST(Permissions, EnvelopeAndRestrictionsShapeTheSubGraph) {
  // a -- b -- c, with b-c narrow (0.6 m) and a-b only for type "big" or attribute "tall".
  MapBuilder bld("perm");
  bld.add_node("a", 0, 0);
  bld.add_node("b", 1, 0);
  bld.add_node("c", 2, 0);
  mrpp::map::EdgeSpec ab, bc;
  ab.restriction = "big or (tall and not small)";
  bc.envelope_width = 0.6;
  bld.add_two_way_edge("a", "b", ab);
  bld.add_two_way_edge("b", "c", bc);
  const Map m = std::move(bld).build();
  routing::RobotProfile wide{0.8, 0.8, "big", {}}, thin{0.8, 0.5, "other", {"tall"}},
      blocked{0.8, 0.5, "other", {"tall", "small"}};
  routing::EdgePermissions pw(m, wide), pt(m, thin), pb(m, blocked);
  routing::RouteSearch search(m);
  routing::SearchOptions so;
  so.permissions = &pw;
  EXPECT_FALSE(search.shortest(0, 2, so).has_value());  // too wide for b-c
  so.permissions = &pt;
  EXPECT_TRUE(search.shortest(0, 2, so).has_value());
  so.permissions = &pb;
  EXPECT_FALSE(search.shortest(0, 2, so).has_value());  // "small" fails the restriction
  EXPECT_EQ(pw.allowed_count(), 2u);
  // Components on the thin robot's sub-graph: one; on the wide robot's: {a, b} and {c}.
  const auto cw = routing::strongly_connected_components(m, &pw);
  EXPECT_EQ(cw[0], cw[1]);
  EXPECT_NE(cw[1], cw[2]);
  EXPECT_THROW(routing::evaluate_restriction("big and (", wide), mrpp::ConfigError);
  EXPECT_TRUE(routing::evaluate_restriction("True", wide));
  EXPECT_FALSE(routing::evaluate_restriction("False", wide));
}
