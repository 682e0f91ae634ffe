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
                   const routing::NodeSet* blocked,
                   const routing::EdgePermissions* allowed = nullptr) {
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
      if (on[v] || (blocked && blocked->contains(v)) || (allowed && !allowed->allows(e))) continue;
      dfs(v, cost + (by_time ? routing::traversal_time(m.edge(e), speed) : m.edge(e).length));
    }
    on[u] = 0;
  };
  dfs(s, 0.0);
  return best;
}

// Random farm-like graph: a few junctions joined by chains of 0-4 interior nodes (two-way, or
// one-way either direction), dead-end spurs and loops back to the same junction; some edges too
// narrow for a 1 m robot. This is what the search's corridor walk must get exactly right.
Map corridor_map(std::mt19937& rng) {
  std::uniform_real_distribution<double> pos(0.0, 40.0), jitter(-1.0, 1.0), unit(0.0, 1.0);
  std::uniform_int_distribution<int> interior(0, 4);
  const int junctions = 3 + static_cast<int>(rng() % 4);
  MapBuilder b("corridors");
  std::vector<std::pair<double, double>> at;
  auto name = [](int i) { return std::string("n").append(std::to_string(i)); };
  for (int j = 0; j < junctions; ++j) {
    at.emplace_back(pos(rng), pos(rng));
    b.add_node(name(j), at.back().first, at.back().second);
  }
  int next = junctions;
  std::set<std::pair<int, int>> joined;
  const int chains = junctions + 2 + static_cast<int>(rng() % 4);
  for (int c = 0; c < chains; ++c) {
    const int a = static_cast<int>(rng() % junctions);
    const double kind = unit(rng);
    const bool spur = kind < 0.2, loop = kind >= 0.2 && kind < 0.3;
    const int z = spur || loop ? a : static_cast<int>(rng() % junctions);
    const int k = interior(rng) + (loop ? 2 : 0) + (spur ? 1 : 0);
    // Spur: ends in the air; loop: back to a; else to junction z.
    const double tx = spur ? at[a].first + 8 * jitter(rng) : at[z].first;
    const double ty = spur ? at[a].second + 8 * jitter(rng) : at[z].second;
    std::vector<int> way{a};
    for (int i = 1; i <= k; ++i) {
      const double f = static_cast<double>(i) / (k + 1);
      const double bend = loop ? 6.0 * std::sin(f * 3.14159) : 0.0;
      b.add_node(name(next), at[a].first + f * (tx - at[a].first) + jitter(rng) + bend,
                 at[a].second + f * (ty - at[a].second) + jitter(rng) + bend);
      way.push_back(next++);
    }
    if (!spur) way.push_back(z);
    const double dir = unit(rng);
    for (std::size_t i = 1; i < way.size(); ++i) {
      const int u = way[i - 1], v = way[i];
      if (u == v || !joined.insert({std::min(u, v), std::max(u, v)}).second) continue;
      mrpp::map::EdgeSpec spec;
      if (unit(rng) < 0.1) spec.envelope_width = 0.5;  // too narrow for the 1 m robot
      if (dir < 0.7 || dir >= 0.85) b.add_edge(name(u), name(v), spec);
      if (dir < 0.85) b.add_edge(name(v), name(u), spec);
    }
  }
  return std::move(b).build();
}

}  // namespace

TEST(RouteSearch, MatchesBruteForceOnCorridorGraphs) {
  // Exact costs, valid routes (joined, permitted, unblocked) and "none" exactly when there is
  // none, with and without permissions and blocked nodes, by distance and by time.
  std::mt19937 rng(11);
  routing::RobotProfile wide;
  wide.width = 1.0;
  int checked = 0, found = 0, skipped_some = 0;
  for (int trial = 0; trial < 150; ++trial) {
    const Map m = corridor_map(rng);
    const routing::EdgePermissions all = routing::EdgePermissions::all(m), narrow(m, wide);
    routing::RouteSearch search(m);
    routing::NodeSet blocked(m.node_count());
    for (int q = 0; q < 10; ++q) {
      const NodeId s = static_cast<NodeId>(rng() % m.node_count());
      const NodeId g = static_cast<NodeId>(rng() % m.node_count());
      blocked.clear();
      for (int k = q % 3; k > 0; --k) blocked.insert(static_cast<NodeId>(rng() % m.node_count()));
      for (const routing::EdgePermissions* perms : {&all, &narrow}) {
        for (bool by_time : {false, true}) {
          routing::SearchOptions so;
          so.metric = by_time ? routing::CostMetric::kTime : routing::CostMetric::kDistance;
          so.speed = 0.8;
          so.blocked = &blocked;
          so.permissions = perms;
          const auto r = search.shortest(s, g, so);
          skipped_some += search.last_skipped() > 0;
          const bool goal_blocked = s != g && blocked.contains(g);
          const double truth =
              goal_blocked ? kInf : brute_force(m, s, g, by_time, 0.8, &blocked, perms);
          ++checked;
          if (truth == kInf) {
            EXPECT_FALSE(r.has_value()) << "trial " << trial << " query " << q;
            continue;
          }
          ASSERT_TRUE(r.has_value()) << "trial " << trial << " query " << q;
          ++found;
          EXPECT_NEAR(by_time ? r->time : r->length, truth, 1e-9);
          EXPECT_EQ(r->nodes.front(), s);
          EXPECT_EQ(r->nodes.back(), g);
          for (std::size_t i = 1; i < r->nodes.size(); ++i) {
            const auto e = m.find_edge(r->nodes[i - 1], r->nodes[i]);
            ASSERT_TRUE(e.has_value());
            EXPECT_TRUE(perms->allows(*e));
            EXPECT_FALSE(blocked.contains(r->nodes[i]));
          }
        }
      }
    }
  }
  EXPECT_EQ(checked, 150 * 10 * 4);
  EXPECT_GT(found, checked / 4);         // real routes, not only "none"
  EXPECT_GT(skipped_some, checked / 4);  // and the corridor walk really ran
}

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
