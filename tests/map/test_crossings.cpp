// Crossing-edge pairs: the grid search finds exactly the pairs a brute-force check over every pair
// of edges finds, whatever the mix of segment lengths, and its cost follows the segments drawn,
// not the lengths a file claims.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "mrpp/core/error.hpp"
#include "mrpp/map/map.hpp"

namespace mrpp::map {
namespace {

// Exact integer geometry, independent of the library's (which works in doubles with a tolerance:
// on small integer coordinates both are exact).
using P = std::pair<long long, long long>;
int orient(P a, P b, P c) {
  const long long v =
      (b.first - a.first) * (c.second - a.second) - (b.second - a.second) * (c.first - a.first);
  return (v > 0) - (v < 0);
}
bool within(P a, P b, P p) {
  return std::min(a.first, b.first) <= p.first && p.first <= std::max(a.first, b.first) &&
         std::min(a.second, b.second) <= p.second && p.second <= std::max(a.second, b.second);
}
bool cross(P p1, P p2, P q1, P q2) {
  const int o1 = orient(p1, p2, q1), o2 = orient(p1, p2, q2), o3 = orient(q1, q2, p1),
            o4 = orient(q1, q2, p2);
  if (o1 != o2 && o3 != o4 && o1 && o2 && o3 && o4) return true;
  return (o1 == 0 && within(p1, p2, q1)) || (o2 == 0 && within(p1, p2, q2)) ||
         (o3 == 0 && within(q1, q2, p1)) || (o4 == 0 && within(q1, q2, p2));
}

std::vector<std::pair<EdgeId, EdgeId>> brute_force(const Map& m) {
  std::vector<std::pair<EdgeId, EdgeId>> out;
  auto pos = [&](NodeId n) {
    return P{static_cast<long long>(m.node(n).x), static_cast<long long>(m.node(n).y)};
  };
  for (EdgeId a = 0; a < m.edge_count(); ++a) {
    for (EdgeId b = a + 1; b < m.edge_count(); ++b) {
      const Edge &p = m.edge(a), &q = m.edge(b);
      if (p.from == q.from || p.from == q.to || p.to == q.from || p.to == q.to) continue;
      if (cross(pos(p.from), pos(p.to), pos(q.from), pos(q.to))) out.emplace_back(a, b);
    }
  }
  return out;
}

std::string name(const char* prefix, int i) {
  return fmt::format("{}{}", prefix, i);
}

/// Nodes on an integer grid of side `side` (several may share a point), edges mostly between
/// near neighbours and a few across the whole map, some one-way.
Map random_map(std::uint32_t seed, int nodes, int edges, int side) {
  std::mt19937 rng(seed);
  MapBuilder b("random");
  std::vector<P> at;
  for (int i = 0; i < nodes; ++i) {
    at.emplace_back(rng() % side, rng() % side);
    b.add_node(name("n", i), static_cast<double>(at.back().first),
               static_cast<double>(at.back().second));
  }
  std::set<std::pair<int, int>> used;
  for (int k = 0; k < edges; ++k) {
    const int u = static_cast<int>(rng() % nodes);
    int v = u;
    if (rng() % 10 == 0) {
      v = static_cast<int>(rng() % nodes);  // anywhere
    } else {
      for (int tries = 0; tries < 50 && v == u; ++tries) {  // a near one
        const int w = static_cast<int>(rng() % nodes);
        if (std::llabs(at[w].first - at[u].first) + std::llabs(at[w].second - at[u].second) <= 4)
          v = w;
      }
    }
    if (v == u || !used.insert({u, v}).second) continue;
    EdgeSpec spec;
    if (rng() % 7 == 0) spec.length = 0.001;  // a claim the geometry ignores
    if (rng() % 3 == 0 && used.insert({v, u}).second) {
      b.add_two_way_edge(name("n", u), name("n", v), spec);
    } else {
      b.add_edge(name("n", u), name("n", v), spec);
    }
  }
  return std::move(b).build();
}

TEST(Crossings, GridSearchMatchesBruteForce) {
  int with_pairs = 0;
  for (std::uint32_t seed = 1; seed <= 40; ++seed) {
    SCOPED_TRACE(seed);
    const int side = seed % 2 ? 30 : 1000;
    const Map m = random_map(seed, 150, 300, side);
    const auto want = brute_force(m);
    EXPECT_EQ(m.crossing_pairs(), want);
    with_pairs += !want.empty();
    // crossing_edges is the same relation seen from each edge.
    std::size_t listed = 0;
    for (EdgeId e = 0; e < m.edge_count(); ++e) listed += m.crossing_edges(e).size();
    EXPECT_EQ(listed, 2 * want.size());
  }
  EXPECT_GT(with_pairs, 30);  // the maps do have crossings to find
}

TEST(Crossings, PointSegmentsAndOneHugeSpan) {
  // Nodes at one point (zero-length segments), tiny segments and one segment 10^9 m long.
  MapBuilder b("mixed");
  b.add_node("a", 0, 0);
  b.add_node("a2", 0, 0);
  b.add_node("b", 1, 1);
  b.add_node("c", 0, 1);
  b.add_node("d", 1, 0);
  b.add_node("far", 1e9, 1e9);
  b.add_node("far2", -1e9, 1e9);
  b.add_edge("a", "a2");
  b.add_edge("a2", "b");
  b.add_edge("c", "d");
  b.add_edge("far", "far2");
  const Map m = std::move(b).build();
  EXPECT_EQ(m.crossing_pairs(), brute_force(m));
  EXPECT_EQ(m.crossing_pairs().size(), 1u);  // c-d crosses a2-b; the point a-a2 is off it
}

TEST(Crossings, TooManyPairsIsAMapError) {
  // Every segment of a fan crosses every segment of another fan: n^2 pairs from 2n segments.
  MapBuilder b("fans");
  const int n = 700;
  b.add_node("top", 0, 1000);
  b.add_node("left", -1000, 0);
  for (int i = 0; i < n; ++i) {
    b.add_node(name("t", i), i, -1000);
    b.add_node(name("l", i), 1000, i - n / 2);
    b.add_edge("top", name("t", i));
    b.add_edge("left", name("l", i));
  }
  try {
    (void)std::move(b).build();
    FAIL() << "built a map with " << n * n << " crossing pairs";
  } catch (const MapError& e) {
    EXPECT_NE(std::string(e.what()).find("fans: more than"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mrpp::map
