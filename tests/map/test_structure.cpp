// Articulation points and corridors against brute force on random graphs: the map's Tarjan
// search and its chain walk must agree with the definitions, checked the slow, obvious way.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "mrpp/map/map.hpp"

using mrpp::NodeId;
using mrpp::map::Map;
using mrpp::map::MapBuilder;

namespace {

// "n<i>", built by appending (GCC 12 warns wrongly, -Wrestrict, on "n" + std::string at -O3).
std::string node_name(int i) {
  std::string s = "n";
  s += std::to_string(i);
  return s;
}

// A random map on `nodes` nodes: a random spanning forest (so there are trees, chains and cut
// nodes) plus `extra` random links; some links one way, some nodes left isolated.
Map random_map(std::mt19937& rng, int nodes, int extra) {
  MapBuilder b("random");
  std::uniform_real_distribution<double> coord(-50.0, 50.0);
  for (int i = 0; i < nodes; ++i) b.add_node(node_name(i), coord(rng), coord(rng));
  std::set<std::pair<int, int>> linked;
  auto link = [&](int x, int y) {
    if (x == y || !linked.insert({std::min(x, y), std::max(x, y)}).second) return;
    const std::string a = node_name(x), c = node_name(y);
    switch (rng() % 4) {
      case 0:
        b.add_edge(a, c);  // one way
        break;
      case 1:
        b.add_edge(c, a);
        break;
      default:
        b.add_two_way_edge(a, c);
    }
  };
  for (int i = 1; i < nodes; ++i) {
    if (rng() % 8 == 0) continue;  // a new tree starts here
    link(i, static_cast<int>(rng() % i));
  }
  for (int k = 0; k < extra; ++k)
    link(static_cast<int>(rng() % nodes), static_cast<int>(rng() % nodes));
  return std::move(b).build();
}

// Undirected adjacency read straight from the edges, not from the map's derived index.
std::vector<std::set<NodeId>> undirected(const Map& m) {
  std::vector<std::set<NodeId>> adj(m.node_count());
  for (const auto& e : m.edges()) {
    adj[e.from].insert(e.to);
    adj[e.to].insert(e.from);
  }
  return adj;
}

// The connected components among the nodes `keep` allows, by their smallest node.
std::vector<std::set<NodeId>> component_sets(const std::vector<std::set<NodeId>>& adj,
                                             const std::vector<char>& keep) {
  std::vector<std::set<NodeId>> out;
  std::vector<char> seen(adj.size(), 0);
  for (NodeId s = 0; s < adj.size(); ++s) {
    if (!keep[s] || seen[s]) continue;
    std::set<NodeId> part{s};
    std::vector<NodeId> todo{s};
    seen[s] = 1;
    while (!todo.empty()) {
      const NodeId u = todo.back();
      todo.pop_back();
      for (NodeId v : adj[u]) {
        if (keep[v] && !seen[v]) {
          seen[v] = 1;
          part.insert(v);
          todo.push_back(v);
        }
      }
    }
    out.push_back(std::move(part));
  }
  return out;
}

int components(const std::vector<std::set<NodeId>>& adj, const std::vector<char>& keep) {
  return static_cast<int>(component_sets(adj, keep).size());
}

double hop(const Map& m, NodeId a, NodeId b) {
  if (auto e = m.find_edge(a, b)) return m.edge(*e).length;
  return m.edge(*m.find_edge(b, a)).length;
}

struct Shape {
  int nodes, extra;
};
const Shape kShapes[] = {{1, 0}, {2, 1}, {5, 0}, {8, 2}, {12, 4}, {20, 3}, {30, 10}, {60, 6}};

}  // namespace

TEST(MapStructure, ArticulationPointsMatchRemovingEachNode) {
  std::mt19937 rng(20261218);
  int maps = 0, cut_nodes = 0;
  for (const Shape& shape : kShapes) {
    for (int round = 0; round < 40; ++round, ++maps) {
      const Map m = random_map(rng, shape.nodes, shape.extra);
      const auto adj = undirected(m);
      std::vector<char> keep(m.node_count(), 1);
      const int whole = components(adj, keep);
      std::vector<NodeId> expected;
      for (NodeId v = 0; v < m.node_count(); ++v) {
        keep[v] = 0;
        // Removing v takes away its own component when v is isolated; a cut node splits it.
        const int without = components(adj, keep) + (adj[v].empty() ? 1 : 0);
        keep[v] = 1;
        if (without > whole) expected.push_back(v);
        ASSERT_EQ(m.is_articulation_point(v), without > whole)
            << "node " << m.node(v).name << " of a " << shape.nodes << "-node map, round " << round;
      }
      EXPECT_EQ(m.articulation_points(), expected);
      cut_nodes += static_cast<int>(expected.size());
    }
  }
  // The random maps must exercise the property, not pass vacuously.
  EXPECT_GT(cut_nodes, maps);
}

TEST(MapStructure, CorridorsAreTheMaximalChainsOfLowDegreeNodes) {
  std::mt19937 rng(7);
  // The random maps, and rings (closed chains: a corridor without bounding nodes), alone and
  // with a tail or a spur.
  std::vector<Map> maps;
  for (const Shape& shape : kShapes) {
    for (int round = 0; round < 40; ++round)
      maps.push_back(random_map(rng, shape.nodes, shape.extra));
  }
  for (int size = 3; size <= 7; ++size) {
    for (int tail = 0; tail <= 2; ++tail) {
      MapBuilder b("ring");
      for (int i = 0; i < size + tail; ++i)
        b.add_node(node_name(i), std::cos(i * 0.9) * 10.0, std::sin(i * 0.9) * 10.0);
      for (int i = 0; i < size; ++i) b.add_two_way_edge(node_name(i), node_name((i + 1) % size));
      for (int i = size; i < size + tail; ++i) b.add_two_way_edge(node_name(i - 1), node_name(i));
      maps.push_back(std::move(b).build());
    }
  }
  int corridors = 0, cycles = 0, dead_ends = 0;
  for (std::size_t round = 0; round < maps.size(); ++round) {
    const Map& m = maps[round];
    const auto adj = undirected(m);
    std::vector<char> chain(m.node_count(), 0);
    for (NodeId v = 0; v < m.node_count(); ++v) chain[v] = adj[v].size() == 1 || adj[v].size() == 2;

    // Brute force: the chains are the components of the graph the chain nodes induce.
    std::vector<std::set<NodeId>> expected = component_sets(adj, chain);
    std::vector<std::set<NodeId>> got;
    for (const auto& c : m.corridors()) got.emplace_back(c.nodes.begin(), c.nodes.end());
    std::sort(expected.begin(), expected.end());
    std::sort(got.begin(), got.end());
    ASSERT_EQ(got, expected) << "map " << round;

    for (const auto& c : m.corridors()) {
      ++corridors;
      ASSERT_EQ(std::set<NodeId>(c.nodes.begin(), c.nodes.end()).size(), c.nodes.size());
      // In chain order: each node next to the one before.
      double length = 0.0;
      for (std::size_t i = 1; i < c.nodes.size(); ++i) {
        ASSERT_TRUE(adj[c.nodes[i - 1]].count(c.nodes[i]));
        length += hop(m, c.nodes[i - 1], c.nodes[i]);
      }
      const NodeId first = c.nodes.front(), last = c.nodes.back();
      // A closed loop of chain nodes: every node has two chain neighbours.
      const bool loop =
          c.nodes.size() > 2 && adj[first].count(last) &&
          std::all_of(c.nodes.begin(), c.nodes.end(), [&](NodeId v) { return adj[v].size() == 2; });
      if (loop) {
        ++cycles;
        EXPECT_EQ(c.end_a, first);
        EXPECT_EQ(c.end_b, first);
        length += hop(m, last, first);
      } else {
        // Each end is bounded by its neighbour outside the chain, or by itself (dead end).
        auto check_end = [&](NodeId end, NodeId bound) {
          std::vector<NodeId> outside;
          for (NodeId w : adj[end]) {
            if (!chain[w]) outside.push_back(w);
          }
          if (bound == end) {
            if (c.nodes.size() > 1) {
              EXPECT_TRUE(outside.empty());
            }
            ++dead_ends;
          } else {
            EXPECT_FALSE(chain[bound]);
            EXPECT_TRUE(adj[end].count(bound));
            length += hop(m, end, bound);
          }
        };
        check_end(first, c.end_a);
        check_end(last, c.end_b);
        if (c.nodes.size() == 1 && c.end_a == c.end_b) {
          EXPECT_EQ(c.end_a, first);  // a lone node can be bounded by one node only at itself
        }
      }
      EXPECT_NEAR(c.length, length, 1e-9 * std::max(1.0, length)) << "map " << round;
    }
    // Every chain node lies in exactly one corridor.
    std::size_t listed = 0;
    for (const auto& c : m.corridors()) listed += c.nodes.size();
    EXPECT_EQ(listed, static_cast<std::size_t>(std::count(chain.begin(), chain.end(), 1)));
  }
  EXPECT_GT(corridors, 500);
  EXPECT_GT(dead_ends, 100);
  EXPECT_GT(cycles, 0);
}
