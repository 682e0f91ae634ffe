#include "mrpp/routing/route_search.hpp"

#include <algorithm>
#include <cmath>

namespace mrpp::routing {

RouteSearch::RouteSearch(const map::Map& m)
    : map_(&m), labels_(m.node_count()), closed_(m.node_count(), 0) {
  lay_out_runs();
}

void RouteSearch::lay_out_runs() {
  const map::Map& m = *map_;
  const std::size_t n = m.node_count();
  if (n == 0 || m.edge_count() > kEdgeBits) return;  // no room for the flags: arc by arc
  arc_base_ = m.arcs(0).data();
  const auto index = [&](const map::Arc& a) { return static_cast<std::uint32_t>(&a - arc_base_); };
  const std::size_t arc_count =
      static_cast<std::size_t>(m.arcs(n - 1).data() + m.arcs(n - 1).size() - arc_base_);
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  // next[a]: for a = u -> v, the only arc out of v not back to u, where there is exactly one.
  // Each arc follows at most one other (the graph has no duplicate edges), so the arcs fall into
  // simple runs and closed loops.
  std::vector<std::uint32_t> next(arc_count, kNone);
  std::vector<char> follows(arc_count, 0), dead_end(arc_count, 0);
  for (NodeId u = 0; u < n; ++u) {
    for (const map::Arc& a : m.arcs(u)) {
      const map::Arc* only = nullptr;
      int count = 0;
      for (const map::Arc& b : m.arcs(a.to)) {
        if (b.to == u) continue;
        only = &b;
        ++count;
      }
      dead_end[index(a)] = count == 0;
      if (count != 1) continue;
      next[index(a)] = index(*only);
      follows[index(*only)] = 1;
    }
  }
  step_of_arc_.assign(arc_count, kNone);
  steps_.clear();
  steps_.reserve(arc_count);
  std::vector<std::uint32_t> arc_at;  // the inverse of step_of_arc_
  arc_at.reserve(arc_count);
  const auto lay = [&](std::uint32_t a) {
    while (a != kNone && step_of_arc_[a] == kNone) {
      step_of_arc_[a] = static_cast<std::uint32_t>(steps_.size());
      arc_at.push_back(a);
      const map::Arc& arc = arc_base_[a];
      steps_.push_back({arc.length, arc.to, arc.edge});
      a = next[a];
      if (a != kNone && step_of_arc_[a] == kNone) steps_.back().edge_and_run |= kRunContinues;
    }
  };
  for (std::uint32_t a = 0; a < arc_count; ++a) {
    if (!follows[a]) lay(a);
  }
  for (std::uint32_t a = 0; a < arc_count; ++a) lay(a);  // the loops
  // Each run's last step, and whether the run ends in a dead end, for every step of it.
  run_end_.assign(steps_.size(), 0);
  run_rest_.assign(steps_.size(), 0.0);
  for (std::size_t p = steps_.size(); p-- > 0;) {
    const bool last = !(steps_[p].edge_and_run & kRunContinues);
    run_end_[p] = last ? static_cast<std::uint32_t>(p) : run_end_[p + 1];
    run_rest_[p] = last ? 0.0 : steps_[p + 1].length + run_rest_[p + 1];
    const bool dead =
        last ? dead_end[arc_at[p]] != 0 : (steps_[p + 1].edge_and_run & kRunDeadEnds) != 0;
    if (dead) steps_[p].edge_and_run |= kRunDeadEnds;
  }
}

// Inlined: the corridor walk calls it at every step, and the call itself cost a measurable
// share of the search.
[[gnu::always_inline]] inline RouteSearch::Continuation RouteSearch::continuation(
    NodeId prev, NodeId cur, const SearchOptions& options) const {
  Continuation c;
  for (const map::Arc& arc : map_->arcs(cur)) {
    if (arc.to == prev) continue;
    if (options.permissions && !options.permissions->allows(arc.edge)) continue;
    if (blocked(arc.to, options)) continue;
    if (++c.count > 1) break;
    c.arc = &arc;
  }
  return c;
}

std::optional<Route> RouteSearch::shortest(NodeId start, NodeId goal,
                                           const SearchOptions& options) {
  const map::Map& m = *map_;
  expanded_ = skipped_ = 0;
  if (start >= m.node_count() || goal >= m.node_count()) return std::nullopt;
  if (options.touched) options.touched->assign((m.node_count() + 63) / 64, 0);
  if (goal != start && blocked(goal, options)) return std::nullopt;
  if (++generation_ == 0) {
    for (Label& l : labels_) l.seen = 0;
    std::fill(closed_.begin(), closed_.end(), 0);
    generation_ = 1;
  }
  const bool by_time = options.metric == CostMetric::kTime;
  // Runs hold lengths, so walk by them on distance only.
  const bool by_steps = options.by_runs && !by_time && !steps_.empty();
  goal_steps_.clear();
  if (by_steps) {
    for (NodeId w : m.neighbours(goal)) {
      for (const map::Arc& a : m.arcs(w)) {
        if (a.to == goal) goal_steps_.push_back(step_of_arc_[&a - arc_base_]);
      }
    }
  }
  // Whether the goal is a node the run reaches after step p (the head of a later step of it).
  const auto goal_on_run = [&](std::uint32_t p) {
    for (std::uint32_t q : goal_steps_) {
      if (q > p && q <= run_end_[p]) return true;
    }
    return false;
  };
  const bool bounded = by_steps && options.upper_bound < std::numeric_limits<double>::infinity();
  const double prune_above = options.upper_bound + 1e-7 * (1.0 + options.upper_bound);
  if (bounded && options.touched) {
    for (NodeId n : options.bound_route) (*options.touched)[n >> 6] |= std::uint64_t{1} << (n & 63);
  }
  auto cost_of = [&](const map::Arc& arc) {
    return by_time ? arc.length / std::min(options.speed, arc.max_speed) : arc.length;
  };
  // Admissible and consistent: the larger of the straight line and the landmark bound, at the
  // fastest speed any edge allows this robot.
  const double h_speed = by_time ? std::min(options.speed, m.max_edge_speed()) : 1.0;
  const map::Point gp = m.position(goal);
  const map::Landmarks& landmarks = m.landmarks();
  const std::span<const double> goal_row = landmarks.row(goal);
  auto h = [&](NodeId n) {
    const map::Point& a = m.position(n);
    const double dx = a.x - gp.x, dy = a.y - gp.y;  // sqrt, not hypot: this is the hot loop
    return std::max(std::sqrt(dx * dx + dy * dy), landmarks.lower_bound(n, goal_row)) / h_speed;
  };
  // Min-heap on f, ties broken by larger g (deeper first), then node id: a strict total order,
  // so the order of pops (and so the route) does not depend on how the heap is laid out.
  auto worse = [](const QueueItem& a, const QueueItem& b) {
    if (a.f != b.f) return a.f > b.f;
    if (a.g != b.g) return a.g < b.g;
    return a.node > b.node;
  };
  // A 4-ary heap: half the depth of a binary one, and a node's children share a cache line or
  // two, which measured faster than std::push_heap / std::pop_heap here.
  auto push = [&](const QueueItem& item) {
    std::size_t i = heap_.size();
    heap_.push_back(item);
    while (i > 0) {
      const std::size_t parent = (i - 1) / 4;
      if (!worse(heap_[parent], item)) break;
      heap_[i] = heap_[parent];
      i = parent;
    }
    heap_[i] = item;
  };
  auto pop = [&] {
    const QueueItem top = heap_.front();
    const QueueItem last = heap_.back();
    heap_.pop_back();
    const std::size_t n = heap_.size();
    if (n > 0) {
      std::size_t i = 0;
      for (;;) {
        const std::size_t first = 4 * i + 1;
        if (first >= n) break;
        std::size_t best = first;
        const std::size_t end = std::min(first + 4, n);
        for (std::size_t c = first + 1; c < end; ++c) {
          if (worse(heap_[best], heap_[c])) best = c;
        }
        if (!worse(last, heap_[best])) break;
        heap_[i] = heap_[best];
        i = best;
      }
      heap_[i] = last;
    }
    return top;
  };
  heap_.clear();
  labels_[start] = {0.0, kNoNode, kNoNode, kNoNode, generation_};
  push({h(start), 0.0, start});
  bool found = false;
  while (!heap_.empty()) {
    const QueueItem item = pop();
    const NodeId u = item.node;
    Label& lu = labels_[u];
    if (closed_[u] == generation_ || item.g > lu.g) continue;
    closed_[u] = generation_;
    ++expanded_;
    if (u == goal) {
      found = true;
      break;
    }
    const NodeId came_from = lu.pred;
    for (const map::Arc& arc : m.arcs(u)) {
      // Straight back along the way u was reached by is never shorter.
      if (arc.to == came_from) continue;
      if (options.permissions && !options.permissions->allows(arc.edge)) continue;
      if (blocked(arc.to, options)) continue;
      // Walk on while the way has a single continuation (a row, a stretch of headland): a
      // shortest route must take it, so only the node where the way branches, ends or meets
      // the goal gets a label. Dead ends without the goal are dropped; so are walks that meet
      // a closed node (its label was final) or go round a one-way loop. (Suspending walks whose
      // f rises above the queue's best was measured: it queues most row nodes again, 3x slower.)
      NodeId prev = u, cur = arc.to;
      double ng = item.g + cost_of(arc);
      bool keep = true;
      std::uint32_t step = by_steps ? step_of_arc_[&arc - arc_base_] : 0;
      bool fresh_step = true;  // `step` was just found, not walked to along its run
      for (std::size_t steps = 0;; ++steps) {
        if (closed_[cur] == generation_ || steps > m.node_count()) {
          keep = false;
          break;
        }
        if (cur == goal) break;
        if (by_steps && fresh_step) {
          fresh_step = false;
          // A run into a dead end without the goal on it can only be dropped, whatever the
          // state of its nodes: skip it without reading them (the answer does not depend on
          // them, so they are not marked touched either).
          if ((steps_[step].edge_and_run & kRunDeadEnds) && !goal_on_run(step)) {
            keep = false;
            break;
          }
          // Any label this walk makes is at the run's end or beyond, and f never falls along a
          // way (h is consistent): above the bound, it would never be popped before the goal.
          // (The margin covers the rounding of run_rest_, summed in another order than ng.)
          if (bounded && !goal_on_run(step) &&
              ng + run_rest_[step] + h(steps_[run_end_[step]].to) > prune_above) {
            keep = false;
            break;
          }
        }
        if (by_steps && (steps_[step].edge_and_run & kRunContinues)) {
          // The map's only way on: what continuation() would find, read in run order, with the
          // same checks in the same order (so the same nodes are marked touched).
          const Step& s = steps_[++step];
          if ((options.permissions && !options.permissions->allows(s.edge_and_run & kEdgeBits)) ||
              blocked(s.to, options)) {
            keep = false;
            break;
          }
          ++skipped_;
          ng += s.length;
          prev = cur;
          cur = s.to;
          continue;
        }
        const Continuation next = continuation(prev, cur, options);
        if (next.count != 1) {
          keep = next.count > 1;
          break;
        }
        ++skipped_;
        ng += cost_of(*next.arc);
        prev = cur;
        cur = next.arc->to;
        if (by_steps) {
          step = step_of_arc_[next.arc - arc_base_];
          fresh_step = true;
        }
      }
      if (!keep) continue;
      Label& lv = labels_[cur];
      if (lv.seen != generation_ || ng < lv.g) {
        const double f = ng + h(cur);
        // Above the bound a label is never popped before the goal (whose f is at most the
        // bound), and any later label of the node costs more still: neither set nor queued.
        if (bounded && f > prune_above) continue;
        lv = {ng, u, arc.to, prev, generation_};
        push({f, ng, cur});
      }
    }
  }
  if (!found) return std::nullopt;
  // Back from the goal label by label; each label's way from its parent is walked again
  // forwards from its first step (the walk is determined by the same rules).
  Route r;
  for (NodeId n = goal; labels_[n].parent != kNoNode; n = labels_[n].parent) {
    const Label& l = labels_[n];
    segment_.clear();
    NodeId prev = l.parent, cur = l.first_step;
    while (cur != n) {
      segment_.push_back(cur);
      const map::Arc* next = continuation(prev, cur, options).arc;
      prev = cur;
      cur = next->to;
    }
    r.nodes.push_back(n);
    r.nodes.insert(r.nodes.end(), segment_.rbegin(), segment_.rend());
  }
  r.nodes.push_back(start);
  std::reverse(r.nodes.begin(), r.nodes.end());
  r.edges.reserve(r.nodes.size() - 1);
  for (std::size_t i = 1; i < r.nodes.size(); ++i) {
    const map::Arc& arc = *arc_between(m, r.nodes[i - 1], r.nodes[i]);
    r.edges.push_back(arc.edge);
    r.length += arc.length;
    r.time += arc.length / std::min(options.speed, arc.max_speed);
  }
  return r;
}

double route_prefix_distance(const map::Map& m, std::span<const NodeId> route, NodeId v) {
  double d = 0.0;
  for (std::size_t i = 0; i < route.size(); ++i) {
    if (route[i] == v) return d;
    if (i + 1 < route.size()) d += arc_between(m, route[i], route[i + 1])->length;
  }
  return std::numeric_limits<double>::infinity();
}

double route_prefix_time(const map::Map& m, std::span<const NodeId> route, NodeId v, double speed) {
  double t = 0.0;
  for (std::size_t i = 0; i < route.size(); ++i) {
    if (route[i] == v) return t;
    if (i + 1 < route.size()) {
      const map::Arc& arc = *arc_between(m, route[i], route[i + 1]);
      t += arc.length / std::min(speed, arc.max_speed);
    }
  }
  return std::numeric_limits<double>::infinity();
}

double distance_lower_bound(const map::Map& m, NodeId a, NodeId b) {
  const map::Landmarks& landmarks = m.landmarks();
  const map::Point &pa = m.position(a), &pb = m.position(b);
  return std::max(std::hypot(pa.x - pb.x, pa.y - pb.y), landmarks.lower_bound(a, landmarks.row(b)));
}

double route_length(const map::Map& m, std::span<const NodeId> route) {
  double d = 0.0;
  for (std::size_t i = 1; i < route.size(); ++i)
    d += arc_between(m, route[i - 1], route[i])->length;
  return d;
}

}  // namespace mrpp::routing
