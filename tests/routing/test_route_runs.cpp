// The route search's corridor runs (arcs laid out run by run, runs into dead ends skipped) against
// the same search walking arc by arc: the same answers, node for node and bit for bit, over random
// maps, blocked sets and permissions; and the touched nodes really are all the answer depends on.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "mrpp/map/map.hpp"
#include "mrpp/map/polytunnel.hpp"
#include "mrpp/routing/node_set.hpp"
#include "mrpp/routing/permissions.hpp"
#include "mrpp/routing/route_search.hpp"

using mrpp::NodeId;
using mrpp::map::Map;
using mrpp::map::MapBuilder;
namespace routing = mrpp::routing;

namespace {

// Junctions joined by chains of interior nodes: through chains, dead-end spurs (some of them
// branching again), loops back to their junction, a few one-way chains and narrow edges.
Map chain_map(std::mt19937& rng) {
  std::uniform_real_distribution<double> pos(0.0, 40.0), jitter(-1.0, 1.0), unit(0.0, 1.0);
  MapBuilder b("chains");
  const auto name = [](int i) { return std::string("n").append(std::to_string(i)); };
  std::vector<std::pair<double, double>> at;
  const int junctions = 2 + static_cast<int>(rng() % 5);
  for (int j = 0; j < junctions; ++j) {
    at.emplace_back(pos(rng), pos(rng));
    b.add_node(name(j), at.back().first, at.back().second);
  }
  int next = junctions;
  std::set<std::pair<int, int>> joined;
  const auto join = [&](int u, int v, double dir) {
    if (u == v || !joined.insert({std::min(u, v), std::max(u, v)}).second) return;
    mrpp::map::EdgeSpec spec;
    if (unit(rng) < 0.1) spec.envelope_width = 0.5;  // too narrow for the 1 m robot
    if (dir < 0.8 || dir >= 0.9) b.add_edge(name(u), name(v), spec);
    if (dir < 0.9) b.add_edge(name(v), name(u), spec);
  };
  const int chains = junctions + 1 + static_cast<int>(rng() % 5);
  for (int c = 0; c < chains; ++c) {
    const int a = static_cast<int>(rng() % at.size());
    const double kind = unit(rng), dir = unit(rng);
    const bool spur = kind < 0.45, loop = kind >= 0.45 && kind < 0.55;
    const int z = spur || loop ? a : static_cast<int>(rng() % junctions);
    const int k = static_cast<int>(rng() % 6) + (loop ? 2 : 0) + (spur ? 1 : 0);
    const double tx = spur ? at[a].first + 10 * jitter(rng) : at[z].first;
    const double ty = spur ? at[a].second + 10 * jitter(rng) : at[z].second;
    int prev = a;
    for (int i = 1; i <= k; ++i) {
      const double f = static_cast<double>(i) / (k + 1);
      const double bend = loop ? 6.0 * std::sin(f * 3.14159) : 0.0;
      at.emplace_back(at[a].first + f * (tx - at[a].first) + jitter(rng) + bend,
                      at[a].second + f * (ty - at[a].second) + jitter(rng) + bend);
      b.add_node(name(next), at.back().first, at.back().second);
      join(prev, next, dir);
      prev = next++;
    }
    if (!spur) join(prev, z, dir);
  }
  return std::move(b).build();
}

Map small_farm(std::mt19937& rng) {
  mrpp::map::PolytunnelParams p;
  p.tunnels = 1 + rng() % 2;
  p.rows_per_tunnel = 2 + rng() % 3;
  p.nodes_per_row = 3 + rng() % 5;
  p.row_length = 20.0;
  p.road_nodes = rng() % 3;
  p.headland_lanes = 1 + rng() % 2;
  p.row_ends = rng() % 2 ? mrpp::map::RowEnds::kDeadEnd : mrpp::map::RowEnds::kOpen;
  return mrpp::map::generate_polytunnel(p);
}

bool bit(const std::vector<std::uint64_t>& bits, NodeId n) {
  return (bits[n >> 6] >> (n & 63)) & 1;
}

void expect_same(const std::optional<routing::Route>& a, const std::optional<routing::Route>& b,
                 const std::string& where) {
  ASSERT_EQ(a.has_value(), b.has_value()) << where;
  if (!a) return;
  EXPECT_EQ(a->nodes, b->nodes) << where;
  EXPECT_EQ(a->edges, b->edges) << where;
  EXPECT_EQ(a->length, b->length) << where;  // bit for bit: the same sums in the same order
  EXPECT_EQ(a->time, b->time) << where;
}

struct Tally {
  int found = 0, fewer_touched = 0, repeated = 0, bounded = 0, bound_pruned = 0;
};

// A route found before stays open on a changed map (nodes off it freed or blocked at random): a
// search given its length as the upper bound answers as one without, and its answer depends on
// nothing but the nodes it marked touched.
void check_bound(const Map& m, std::mt19937& rng, const routing::Route& open,
                 const routing::NodeSet& before, routing::SearchOptions so, Tally& tally,
                 const std::string& where) {
  const NodeId s = open.nodes.front(), g = open.nodes.back();
  std::vector<char> on(m.node_count(), 0);
  for (NodeId n : open.nodes) on[n] = 1;
  routing::NodeSet now(m.node_count());
  for (NodeId n = 0; n < m.node_count(); ++n) {
    const bool b = on[n] ? false : before.contains(n) != (rng() % 4 == 0);
    if (b) now.insert(n);
  }
  routing::RouteSearch plain(m), bounded(m);
  std::vector<std::uint64_t> touched_plain, touched_bound;
  so.blocked = &now;
  so.by_runs = false;
  so.touched = &touched_plain;
  const auto reference = plain.shortest(s, g, so);
  ASSERT_TRUE(reference.has_value()) << where;  // the open route is there
  so.by_runs = true;
  so.touched = &touched_bound;
  so.upper_bound = open.length;
  so.bound_route = open.nodes;
  const auto answer = bounded.shortest(s, g, so);
  expect_same(answer, reference, where + " (bounded)");
  ++tally.bounded;
  std::size_t read_plain = 0, read_bound = 0;
  for (NodeId n = 0; n < m.node_count(); ++n) {
    if (on[n]) {
      EXPECT_TRUE(bit(touched_bound, n)) << where << " bound node " << n;
    }
    read_plain += bit(touched_plain, n);
    read_bound += bit(touched_bound, n);
  }
  tally.bound_pruned += read_bound < read_plain;
  routing::NodeSet flipped(m.node_count());
  for (NodeId n = 0; n < m.node_count(); ++n) {
    const bool flip = !bit(touched_bound, n) && n != s && rng() % 2 == 0;
    if (now.contains(n) != flip) flipped.insert(n);
  }
  so.blocked = &flipped;
  std::vector<std::uint64_t> touched_again;
  so.touched = &touched_again;
  expect_same(bounded.shortest(s, g, so), reference, where + " (bounded, untouched flipped)");
}

void check_map(const Map& m, std::mt19937& rng, Tally& tally, const std::string& label) {
  routing::RobotProfile wide;
  wide.width = 1.0;
  const routing::EdgePermissions all = routing::EdgePermissions::all(m), narrow(m, wide);
  routing::RouteSearch runs(m), arcs(m);
  routing::NodeSet blocked(m.node_count());
  std::vector<std::uint64_t> touched_runs, touched_arcs, touched_again;
  const auto pick = [&] { return static_cast<NodeId>(rng() % m.node_count()); };
  for (int q = 0; q < 12; ++q) {
    const NodeId s = pick(), g = pick();
    blocked.clear();
    for (int k = static_cast<int>(rng() % (m.node_count() / 3 + 1)); k > 0; --k)
      blocked.insert(pick());
    const std::vector<const routing::EdgePermissions*> permissions{&all, &narrow, nullptr};
    for (const routing::EdgePermissions* perms : permissions) {
      const std::string where = label + " query " + std::to_string(q);
      routing::SearchOptions so;
      so.speed = 0.8;
      so.permissions = perms;
      so.blocked = &blocked;
      so.touched = &touched_runs;
      const auto by_runs = runs.shortest(s, g, so);
      so.by_runs = false;
      so.touched = &touched_arcs;
      const auto by_arcs = arcs.shortest(s, g, so);
      expect_same(by_runs, by_arcs, where);
      tally.found += by_runs.has_value();
      if (by_runs && by_runs->nodes.size() > 1)
        check_bound(m, rng, *by_runs, blocked, so, tally, where);
      // Runs read no node the arc-by-arc walk does not; fewer where a dead end was skipped.
      bool fewer = false;
      for (NodeId n = 0; n < m.node_count(); ++n) {
        if (bit(touched_runs, n)) {
          EXPECT_TRUE(bit(touched_arcs, n)) << where << " node " << n;
        }
        fewer |= bit(touched_arcs, n) && !bit(touched_runs, n);
      }
      tally.fewer_touched += fewer;
      // The answer depends on nothing but the touched nodes: flip any others (the start never
      // counts as blocked) and search again.
      routing::NodeSet flipped(m.node_count());
      int changed = 0;
      for (NodeId n = 0; n < m.node_count(); ++n) {
        const bool now = blocked.contains(n);
        const bool flip = !bit(touched_runs, n) && n != s && rng() % 2 == 0;
        changed += flip;
        if (now != flip) flipped.insert(n);
      }
      so.by_runs = true;
      so.blocked = &flipped;
      so.touched = &touched_again;
      if (changed == 0) continue;
      ++tally.repeated;
      expect_same(runs.shortest(s, g, so), by_runs, where + " (untouched nodes flipped)");
    }
  }
}

TEST(RouteRuns, SameAnswersAsArcByArcAndTouchedIsAllTheyDependOn) {
  std::mt19937 rng(20261218);
  Tally tally;
  for (int trial = 0; trial < 150; ++trial)
    check_map(chain_map(rng), rng, tally, "chain map " + std::to_string(trial));
  for (int trial = 0; trial < 40; ++trial)
    check_map(small_farm(rng), rng, tally, "farm " + std::to_string(trial));
  // The checks above must have had something to compare.
  EXPECT_GT(tally.found, 1000);
  EXPECT_GT(tally.fewer_touched, 100);  // dead ends were skipped
  EXPECT_GT(tally.repeated, 1000);
  EXPECT_GT(tally.bounded, 1000);
  EXPECT_GT(tally.bound_pruned, 100);  // the bound dropped walks
}

TEST(RouteRuns, DeadEndRowsWithoutTheGoalAreNotEntered) {
  mrpp::map::PolytunnelParams p;
  p.row_ends = mrpp::map::RowEnds::kDeadEnd;
  const Map m = mrpp::map::generate_polytunnel(p);
  routing::RouteSearch search(m);
  // Between two headland nodes (three or more neighbours; row nodes have two, row ends too): no
  // row can hold the route, so none is walked.
  std::vector<NodeId> headland;
  for (NodeId n = 0; n < m.node_count(); ++n) {
    if (m.undirected_degree(n) >= 3) headland.push_back(n);
  }
  ASSERT_GE(headland.size(), 2u);
  const NodeId start = headland.front(), goal = headland.back();
  routing::SearchOptions so;
  const auto by_runs = search.shortest(start, goal, so);
  const std::size_t walked_runs = search.last_skipped();
  so.by_runs = false;
  const auto by_arcs = search.shortest(start, goal, so);
  expect_same(by_runs, by_arcs, "packhouse to headland");
  EXPECT_LT(walked_runs, search.last_skipped());
}

}  // namespace
