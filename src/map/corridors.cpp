// Corridors: chains of nodes of undirected degree <= 2 (rows, stretches of headland), bounded
// by branching or dead-end nodes.
#include <utility>

#include "map/structure.hpp"

namespace mrpp::map::detail {

namespace {

// Metres between two neighbours: the edge either way, else the straight line.
double hop_length(const Map& m, NodeId a, NodeId b) {
  if (auto e = m.find_edge(a, b)) return m.edge(*e).length;
  if (auto e = m.find_edge(b, a)) return m.edge(*e).length;
  return m.distance(a, b);
}

}  // namespace

std::vector<Corridor> find_corridors(const Map& m) {
  const std::size_t n = m.node_count();
  auto in_chain = [&](NodeId v) {
    const int d = m.undirected_degree(v);
    return d <= 2 && d > 0;
  };
  std::vector<Corridor> corridors;
  std::vector<char> seen(n, 0);
  for (NodeId s = 0; s < n; ++s) {
    if (!in_chain(s) || seen[s]) continue;
    // Walk to one end of the chain containing s.
    NodeId prev = kNoNode, cur = s;
    while (true) {
      NodeId step = kNoNode;
      for (NodeId w : m.neighbours(cur)) {
        if (w != prev && in_chain(w)) step = w;
      }
      if (step == kNoNode || step == s) break;
      prev = cur;
      cur = step;
    }
    // Walk back from that end, collecting the chain in order.
    Corridor c;
    NodeId start = cur;
    prev = kNoNode;
    bool cycle = false;
    while (true) {
      seen[cur] = 1;
      c.nodes.push_back(cur);
      NodeId step = kNoNode;
      for (NodeId w : m.neighbours(cur)) {
        if (w != prev && in_chain(w) && !seen[w]) step = w;
        if (w != prev && w == start && c.nodes.size() > 2) cycle = true;
      }
      if (step == kNoNode) break;
      prev = cur;
      cur = step;
    }
    auto outer = [&](NodeId end, NodeId inner) {
      for (NodeId w : m.neighbours(end)) {
        if (w != inner && !in_chain(w)) return w;
      }
      return end;  // dead end: the chain's own last node bounds it
    };
    const NodeId first = c.nodes.front(), last = c.nodes.back();
    if (cycle) {
      c.end_a = c.end_b = first;
    } else {
      c.end_a = outer(first, c.nodes.size() > 1 ? c.nodes[1] : kNoNode);
      c.end_b = outer(last, c.nodes.size() > 1 ? c.nodes[c.nodes.size() - 2] : kNoNode);
      if (c.nodes.size() == 1) {
        // A single chain node: its (up to two) outer neighbours bound it.
        auto nbs = m.neighbours(first);
        c.end_a = nbs.size() > 0 && !in_chain(nbs[0]) ? nbs[0] : first;
        c.end_b = nbs.size() > 1 && !in_chain(nbs[1]) ? nbs[1] : first;
      }
    }
    for (std::size_t i = 1; i < c.nodes.size(); ++i)
      c.length += hop_length(m, c.nodes[i - 1], c.nodes[i]);
    if (cycle) {
      // A closed ring: the hop back to the start closes it (its ends are its first node).
      c.length += hop_length(m, last, first);
    } else {
      if (c.end_a != first) c.length += hop_length(m, c.end_a, first);
      if (c.end_b != last) c.length += hop_length(m, last, c.end_b);
    }
    corridors.push_back(std::move(c));
  }
  return corridors;
}

}  // namespace mrpp::map::detail
