#include "mrpp/routing/connectivity.hpp"

#include <algorithm>

namespace mrpp::routing {

std::vector<int> strongly_connected_components(const map::Map& m,
                                               const EdgePermissions* permissions) {
  // Iterative Kosaraju: finish order on the graph, then sweep the reversed graph.
  const std::size_t n = m.node_count();
  auto ok = [&](EdgeId e) { return !permissions || permissions->allows(e); };
  std::vector<char> seen(n, 0);
  std::vector<NodeId> order;
  order.reserve(n);
  std::vector<std::pair<NodeId, std::size_t>> stack;
  for (NodeId s = 0; s < n; ++s) {
    if (seen[s]) continue;
    seen[s] = 1;
    stack.emplace_back(s, 0);
    while (!stack.empty()) {
      auto& [u, i] = stack.back();
      auto out = m.out_edges(u);
      if (i < out.size()) {
        EdgeId e = out[i++];
        NodeId v = m.edge(e).to;
        if (ok(e) && !seen[v]) {
          seen[v] = 1;
          stack.emplace_back(v, 0);
        }
      } else {
        order.push_back(u);
        stack.pop_back();
      }
    }
  }
  std::vector<int> comp(n, -1);
  int next = 0;
  std::vector<NodeId> todo;
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    if (comp[*it] != -1) continue;
    comp[*it] = next;
    todo.push_back(*it);
    while (!todo.empty()) {
      NodeId u = todo.back();
      todo.pop_back();
      for (EdgeId e : m.in_edges(u)) {
        NodeId v = m.edge(e).from;
        if (ok(e) && comp[v] == -1) {
          comp[v] = next;
          todo.push_back(v);
        }
      }
    }
    ++next;
  }
  return comp;
}

}  // namespace mrpp::routing
