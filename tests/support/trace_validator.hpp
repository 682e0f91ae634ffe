#pragma once
// An independent checker for simulation traces in the `mrpp-trace/1` format (the trace contract,
// docs/trace-format.md). Header-only, for the tests.
//
// It knows nothing of the simulator or the planners: it parses the JSON Lines text, rebuilds the
// map (node names and positions, edges with length and max_speed) and the fleet (name, speed,
// start) from the header, replays every event in file order and reports every rule the trace
// breaks, together with the metrics it recomputed. Nothing from the mrpp library is used: the
// shortest paths (Dijkstra) and the segment-crossing test are its own.
//
// Rules checked (each violation string starts with its rule's name):
//  format:    line 1 is a header with format mrpp-trace/1, the last line is the summary, every
//             line is a JSON object with a known `type`, times are finite, >= 0 and never
//             decrease, every robot and node name an event uses exists.
//  motion:    a depart follows a header edge from the robot's current node while the robot is at
//             rest; an arrive is at the `to` of the robot's last depart, at least
//             length / min(robot speed, edge max_speed) - 1e-9 s after it; a robot restricted by
//             TraceCheckOptions::allowed_edges departs only along its own edges.
//  holding:   a robot at rest holds its node, from depart to arrive both ends of its edge; no node
//             is held by two robots at once. Events take effect in file order.
//  crossing:  two robots are never on two edges whose straight segments meet at a point that is
//             not an end point (node) shared by both edges.
//  task:      a task's start is the robot's node (at rest), goal != start, the goal is neither
//             held by another robot nor another robot's current goal, `optimal` is the shortest
//             path length from start to goal within 1e-6 (over the header map, or over the
//             robot's own edges when TraceCheckOptions::allowed_edges lists it: the header does
//             not say which edges a robot of a mixed fleet may use); a complete is at the robot's
//             current goal, at rest, with `executed` the sum of the lengths of the edges it
//             arrived along since its task and `optimal` that of its task; a robot never leaves its
//             goal without completing it.
//  fragment:  where plan events list `fragments` (robot -> the nodes it may now drive; only robots
//             whose fragment changed are listed, the others keep theirs), a fragment starts at the
//             node the robot plans from (its node at rest, the end of its edge while moving) and
//             follows header edges, and once a robot has been listed it departs only along a step
//             of its current fragment. Robots never listed are not checked.
//  collision: for every planner but "naive", a collision event, a non-zero collision count in the
//             summary, and every holding or crossing violation above. For "naive", holding and
//             crossing are not rules; instead the validator counts conflicts itself (rule below)
//             and the counts must equal both the summary's and the collision events'.
//  noise:     `delay` names the robot's edge at the time of its depart, with actual > nominal
//             and a known cause; `dwell` is at the robot's node, at rest, with no open task and
//             `until` > t; `breakdown` is at the robot's node, at rest, its `task_lost` is its
//             open task (which it then no longer has) or null when it had none; `repair` follows
//             a non-permanent breakdown of that robot at its node. A dwelling robot gets no task
//             and does not depart before `until`; a broken one gets no task and does not depart
//             until repaired (never, when permanent).
//  metrics:   throughput (complete events with t <= duration), poe_task (mean executed/optimal over
//             them), poe_avg (sum executed / sum optimal), collisions and plan_calls (number of
//             plan events) equal the summary's (1e-9 relative for the two POE values).
//  liveness:  when the summary has them (the simulator always writes them), the task-age and
//             progress fields equal the validator's own (1e-9 relative):
//             a task lasts from its task event to its complete event; its optimal time is the
//             fastest path from start to goal at length / min(robot speed, edge max_speed);
//             longest_task_s (and longest_task_x_optimal, the first longest task's duration over
//             its optimal time), task_p95_s (nearest rank over completed tasks), and at the
//             header's duration oldest_open_task_s and tasks_open_over_600s (age > 600 s).
//             Progress: on each arrive, a robot with a task whose shortest path length from the
//             node to its goal is below the best since the task (minus 1e-9 m) progresses.
//             longest_stuck_s is the longest span without progress while having a task (from
//             the task event, closed at the duration); robots_stuck_at_end counts robots with
//             a task and no progress for over 300 s at the duration; deadlocks.detected counts
//             the plan events' deadlocks and deadlocks.resolved those after which every listed
//             robot progressed.
//
// Conflict counting (the simulator's rule, reproduced independently): conflicts are counted only
// when a robot departs onto an edge u->v, against the state just before that depart (all earlier
// lines applied), at most one per kind per depart:
//   node:     some other robot holds v (at rest at v, or on an edge that starts or ends at v);
//   edge:     some other robot is on u->v or on v->u;
//   crossing: some other robot is on an edge that shares no node with u->v and whose segment
//             meets u->v's segment (touching counts; edges sharing a node are never a crossing
//             here, since both robots would hold that node: that is a node conflict).
// One depart can thus count in several kinds (entering an edge behind another robot on it is an
// edge and a node conflict). Each collision event must name the departing robot first, at the
// time of its depart, and second a robot that conflicts with it in that kind.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <queue>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace mrpp::trace_check {

/// What the validator recomputed from the events.
struct TraceMetrics {
  int throughput = 0;  ///< complete events with t <= duration
  double poe_task = 0.0, poe_avg = 0.0;
  int collisions_node = 0, collisions_edge = 0, collisions_crossing = 0;  ///< own count
  int plan_calls = 0;
  int tasks = 0, departs = 0, arrives = 0, completes = 0;
  int collision_events_node = 0, collision_events_edge = 0, collision_events_crossing = 0;
  double last_t = 0.0;  ///< time of the last event
  // Liveness (the `liveness` rule).
  double longest_stuck_s = 0.0;
  int robots_stuck_at_end = 0;
  int deadlocks_detected = 0, deadlocks_resolved = 0;
  double longest_task_s = 0.0, longest_task_x_optimal = 0.0;
  double oldest_open_task_s = 0.0;
  int tasks_open_over_600s = 0;
  double task_p95_s = 0.0;

  int collisions() const { return collisions_node + collisions_edge + collisions_crossing; }
};

struct TraceReport {
  std::vector<std::string> violations;  ///< empty: the trace is valid
  TraceMetrics metrics;
  std::size_t dropped = 0;  ///< violations beyond TraceCheckOptions::max_violations

  bool valid() const { return violations.empty(); }
  /// Whether some violation contains `needle`.
  bool mentions(std::string_view needle) const {
    return std::any_of(violations.begin(), violations.end(),
                       [&](const std::string& v) { return v.find(needle) != std::string::npos; });
  }
  /// The first `max_lines` violations, one per line, for test failure messages.
  std::string describe(std::size_t max_lines = 20) const {
    std::ostringstream out;
    out << violations.size() + dropped << " violation(s)";
    for (std::size_t i = 0; i < violations.size() && i < max_lines; ++i)
      out << "\n  " << violations[i];
    if (violations.size() > max_lines) out << "\n  ...";
    return out.str();
  }
};

struct TraceCheckOptions {
  /// Per robot name: the edges (from, to) it may use. A robot listed here is checked to depart
  /// only along them, and its tasks' `optimal` is checked against the shortest path over them
  /// (the header map is the union of every robot's edges, so for a restricted robot it can be
  /// shorter). Robots not listed may use every header edge.
  std::map<std::string, std::set<std::pair<std::string, std::string>>> allowed_edges;
  std::size_t max_violations = 200;
};

namespace detail {

struct Point {
  double x = 0.0, y = 0.0;
};

inline double cross(double ax, double ay, double bx, double by) {
  return ax * by - ay * bx;
}

/// Whether the closed segments p1-p2 and q1-q2 have a common point that is none of `shared`
/// (the positions of the nodes both edges have). Collinear overlaps of positive length always
/// count; a single touching point counts unless it is a shared point.
inline bool segments_meet_elsewhere(Point p1, Point p2, Point q1, Point q2,
                                    const std::vector<Point>& shared) {
  constexpr double kTol = 1e-9;  // metres
  auto is_shared = [&](Point x) {
    return std::any_of(shared.begin(), shared.end(),
                       [&](Point s) { return std::hypot(x.x - s.x, x.y - s.y) <= 1e-6; });
  };
  const double rx = p2.x - p1.x, ry = p2.y - p1.y;
  const double sx = q2.x - q1.x, sy = q2.y - q1.y;
  const double rl = std::hypot(rx, ry), sl = std::hypot(sx, sy);
  // Degenerate (zero-length) segments: a point against a segment.
  auto point_on = [&](Point x, Point a, Point b) {
    const double dx = b.x - a.x, dy = b.y - a.y, l = std::hypot(dx, dy);
    if (l <= kTol) return std::hypot(x.x - a.x, x.y - a.y) <= kTol;
    const double dist = std::fabs(cross(dx, dy, x.x - a.x, x.y - a.y)) / l;
    const double along = ((x.x - a.x) * dx + (x.y - a.y) * dy) / l;
    return dist <= kTol && along >= -kTol && along <= l + kTol;
  };
  if (rl <= kTol) return point_on(p1, q1, q2) && !is_shared(p1);
  if (sl <= kTol) return point_on(q1, p1, p2) && !is_shared(q1);

  const double qpx = q1.x - p1.x, qpy = q1.y - p1.y;
  const double denom = cross(rx, ry, sx, sy);
  if (std::fabs(denom) > 1e-12 * rl * sl) {
    // Proper lines: one intersection point p1 + t r = q1 + u s.
    const double t = cross(qpx, qpy, sx, sy) / denom;
    const double u = cross(qpx, qpy, rx, ry) / denom;
    const double et = kTol / rl, eu = kTol / sl;
    if (t < -et || t > 1.0 + et || u < -eu || u > 1.0 + eu) return false;
    return !is_shared(Point{p1.x + t * rx, p1.y + t * ry});
  }
  // Parallel: they meet only if collinear.
  if (std::fabs(cross(rx, ry, qpx, qpy)) / rl > kTol) return false;
  const double t0 = (qpx * rx + qpy * ry) / (rl * rl);
  const double t1 = ((q2.x - p1.x) * rx + (q2.y - p1.y) * ry) / (rl * rl);
  const double lo = std::max(0.0, std::min(t0, t1)), hi = std::min(1.0, std::max(t0, t1));
  if ((hi - lo) * rl < -kTol) return false;  // disjoint along the line
  if ((hi - lo) * rl > kTol) return true;    // an overlap of positive length
  return !is_shared(Point{p1.x + lo * rx, p1.y + lo * ry});
}

class Checker {
 public:
  explicit Checker(const TraceCheckOptions& options) : opt_(options) {}

  TraceReport run(std::string_view text) {
    std::vector<std::string_view> lines;
    std::size_t b = 0;
    while (b < text.size()) {
      std::size_t e = text.find('\n', b);
      if (e == std::string_view::npos) e = text.size();
      lines.push_back(text.substr(b, e - b));
      b = e + 1;
    }
    if (lines.empty()) {
      fail("format", "the trace is empty");
      return std::move(rep_);
    }
    for (std::size_t i = 0; i < lines.size(); ++i) {
      line_ = i + 1;
      t_ = std::numeric_limits<double>::quiet_NaN();
      nlohmann::json j = nlohmann::json::parse(lines[i], nullptr, false);
      if (j.is_discarded() || !j.is_object()) {
        fail("format", lines[i].empty() ? "empty line" : "not a JSON object");
        if (i == 0) return std::move(rep_);
        continue;
      }
      const std::string type =
          j.contains("type") && j["type"].is_string() ? j["type"].get<std::string>() : "";
      if (i == 0) {
        if (type != "header") {
          fail("format", "the first line is not the header (type '" + type + "')");
          return std::move(rep_);
        }
        if (!header(j)) return std::move(rep_);
        continue;
      }
      if (type == "header") {
        fail("format", "a second header");
        continue;
      }
      if (type == "summary") {
        if (i + 1 != lines.size()) fail("format", "the summary is not the last line");
        if (summary_seen_) fail("format", "a second summary");
        summary_seen_ = true;
        summary(j);
        continue;
      }
      event(j, type);
    }
    line_ = 0;
    if (!summary_seen_) fail("format", "no summary line at the end");
    finish_metrics();
    return std::move(rep_);
  }

 private:
  struct Edge {
    int from = -1, to = -1;
    double length = 0.0, max_speed = 0.0;
    int reverse = -1;
  };
  struct Robot {
    std::string name;
    double speed = 0.0;
    int at = -1;    // at rest: its node; moving: the node it left (see `edge`)
    int edge = -1;  // on an edge: its index, else -1
    double depart_t = 0.0;
    int goal = -1;
    bool has_task = false;
    double optimal = 0.0, executed = 0.0;
    std::vector<char> allowed;                // per edge; empty: every edge
    bool has_fragment = false;                // listed in some plan event's `fragments` yet
    double task_t = 0.0, optimal_time = 0.0;  // liveness
    double best = 0.0, last_progress_t = 0.0;
    std::vector<double> to_goal;       // per node: shortest path length to the goal
    std::vector<std::size_t> pending;  // deadlocks waiting for this robot to progress
    std::vector<int> fragment;         // the last one listed
    double busy_until = -1.0;          // dwelling or broken until then (infinity: broken for good)
    bool broken = false;
    bool moving() const { return edge >= 0; }
  };
  struct LastDepart {
    double t = -1.0;
    int robot = -1;
    std::set<int> with[3];  // robots it conflicted with, per kind (node, edge, crossing)
    bool reported[3] = {false, false, false};
  };

  // ---- reporting -------------------------------------------------------------------------
  void fail(const std::string& rule, const std::string& what) {
    if (rep_.violations.size() >= opt_.max_violations) {
      ++rep_.dropped;
      return;
    }
    std::ostringstream s;
    s << rule << ": ";
    if (line_) s << "line " << line_;
    if (line_ && std::isfinite(t_)) s << " (t=" << t_ << ")";
    if (line_) s << ": ";
    s << what;
    rep_.violations.push_back(s.str());
  }
  static bool close(double a, double b, double rel) {
    return std::fabs(a - b) <= rel * std::max({1.0, std::fabs(a), std::fabs(b)});
  }

  // ---- field access ------------------------------------------------------------------------
  bool number(const nlohmann::json& j, const char* key, double& out, const char* what) {
    if (!j.contains(key) || !j[key].is_number()) {
      fail("format", std::string(what) + " has no number '" + key + "'");
      return false;
    }
    out = j[key].get<double>();
    if (!std::isfinite(out)) {
      fail("format", std::string(what) + ": '" + key + "' is not finite");
      return false;
    }
    return true;
  }
  bool string(const nlohmann::json& j, const char* key, std::string& out, const char* what) {
    if (!j.contains(key) || !j[key].is_string()) {
      fail("format", std::string(what) + " has no string '" + key + "'");
      return false;
    }
    out = j[key].get<std::string>();
    return true;
  }
  int node_of(const std::string& name, const char* what) {
    auto it = node_id_.find(name);
    if (it == node_id_.end()) {
      fail("format", std::string(what) + ": unknown node '" + name + "'");
      return -1;
    }
    return it->second;
  }
  int robot_of(const std::string& name, const char* what) {
    auto it = robot_id_.find(name);
    if (it == robot_id_.end()) {
      fail("format", std::string(what) + ": unknown robot '" + name + "'");
      return -1;
    }
    return it->second;
  }
  int node_field(const nlohmann::json& j, const char* key, const char* what) {
    std::string s;
    if (!string(j, key, s, what)) return -1;
    return node_of(s, what);
  }
  int robot_field(const nlohmann::json& j, const char* what) {
    std::string s;
    if (!string(j, "robot", s, what)) return -1;
    return robot_of(s, what);
  }
  std::string fragment_text(const std::vector<int>& f) const {
    std::string s = " [";
    for (std::size_t i = 0; i < f.size(); ++i) s += (i ? " " : "") + names_[f[i]];
    return s + "]";
  }
  std::string edge_name(int e) const {
    return names_[edges_[e].from] + "->" + names_[edges_[e].to];
  }

  // ---- header --------------------------------------------------------------------------------
  bool header(const nlohmann::json& h) {
    std::string format;
    if (!string(h, "format", format, "header")) return false;
    if (format != "mrpp-trace/1") {
      fail("format", "format is '" + format + "', not mrpp-trace/1");
      return false;
    }
    if (!string(h, "planner", planner_, "header")) return false;
    if (!number(h, "duration", duration_, "header")) return false;
    if (!(duration_ > 0.0)) fail("format", "header: duration is not positive");
    if (!h.contains("seed") || !h["seed"].is_number_integer())
      fail("format", "header has no integer 'seed'");
    if (!h.contains("map") || !h["map"].is_object() || !h["map"].contains("nodes") ||
        !h["map"]["nodes"].is_array() || !h["map"].contains("edges") ||
        !h["map"]["edges"].is_array()) {
      fail("format", "header has no map with node and edge lists");
      return false;
    }
    for (const auto& n : h["map"]["nodes"]) {
      std::string name;
      Point p;
      if (!n.is_object() || !string(n, "name", name, "map node") ||
          !number(n, "x", p.x, "map node") || !number(n, "y", p.y, "map node"))
        return false;
      if (!node_id_.emplace(name, static_cast<int>(names_.size())).second) {
        fail("format", "header: duplicate node '" + name + "'");
        return false;
      }
      names_.push_back(name);
      pos_.push_back(p);
    }
    if (names_.empty()) {
      fail("format", "header: the map has no nodes");
      return false;
    }
    out_.assign(names_.size(), {});
    for (const auto& e : h["map"]["edges"]) {
      Edge ed;
      if (!e.is_object() || !number(e, "length", ed.length, "map edge") ||
          !number(e, "max_speed", ed.max_speed, "map edge"))
        return false;
      ed.from = node_field(e, "from", "map edge");
      ed.to = node_field(e, "to", "map edge");
      if (ed.from < 0 || ed.to < 0) return false;
      if (ed.from == ed.to) fail("format", "header: self-loop at '" + names_[ed.from] + "'");
      if (!(ed.length > 0.0) || !(ed.max_speed > 0.0)) {
        fail("format", "header: edge " + names_[ed.from] + "->" + names_[ed.to] +
                           " has a non-positive length or max_speed");
        return false;
      }
      const int id = static_cast<int>(edges_.size());
      if (!edge_id_.emplace(std::make_pair(ed.from, ed.to), id).second) {
        fail("format", "header: duplicate edge " + names_[ed.from] + "->" + names_[ed.to]);
        continue;
      }
      edges_.push_back(ed);
      out_[ed.from].push_back(id);
    }
    for (Edge& e : edges_) {
      auto r = edge_id_.find({e.to, e.from});
      if (r != edge_id_.end()) e.reverse = r->second;
    }
    if (!h.contains("robots") || !h["robots"].is_array() || h["robots"].empty()) {
      fail("format", "header has no robots");
      return false;
    }
    for (const auto& r : h["robots"]) {
      Robot rb;
      if (!r.is_object() || !string(r, "name", rb.name, "header robot") ||
          !number(r, "speed", rb.speed, "header robot"))
        return false;
      if (!(rb.speed > 0.0)) {
        fail("format", "header: robot '" + rb.name + "' has a non-positive speed");
        return false;
      }
      rb.at = node_field(r, "start", "header robot");
      if (rb.at < 0) return false;
      if (!robot_id_.emplace(rb.name, static_cast<int>(robots_.size())).second) {
        fail("format", "header: duplicate robot '" + rb.name + "'");
        return false;
      }
      auto allowed = opt_.allowed_edges.find(rb.name);
      if (allowed != opt_.allowed_edges.end()) {
        rb.allowed.assign(edges_.size(), 0);
        for (std::size_t e = 0; e < edges_.size(); ++e) {
          rb.allowed[e] =
              allowed->second.count({names_[edges_[e].from], names_[edges_[e].to]}) ? 1 : 0;
        }
      }
      for (const Robot& o : robots_) {
        if (o.at == rb.at)
          fail("holding", "robots '" + o.name + "' and '" + rb.name + "' start on the same node '" +
                              names_[rb.at] + "'");
      }
      robots_.push_back(std::move(rb));
    }
    naive_ = planner_ == "naive";
    return true;
  }

  // ---- geometry and state helpers -------------------------------------------------------------
  bool holds(const Robot& r, int n) const {
    if (!r.moving()) return r.at == n;
    return edges_[r.edge].from == n || edges_[r.edge].to == n;
  }
  bool crosses(int e, int f) const {
    const Edge &a = edges_[e], &b = edges_[f];
    std::vector<Point> shared;
    for (int u : {a.from, a.to}) {
      if (u == b.from || u == b.to) shared.push_back(pos_[u]);
    }
    return segments_meet_elsewhere(pos_[a.from], pos_[a.to], pos_[b.from], pos_[b.to], shared);
  }
  bool shares_node(int e, int f) const {
    const Edge &a = edges_[e], &b = edges_[f];
    return a.from == b.from || a.from == b.to || a.to == b.from || a.to == b.to;
  }
  /// Shortest path length over the robot's edges (the header map if it is not restricted).
  double shortest(const Robot& r, int start, int goal) {
    const std::string key = r.allowed.empty() ? std::string() : r.name;
    auto& cache = dist_cache_[key];
    auto it = cache.find(start);
    if (it == cache.end()) {
      std::vector<double> d(names_.size(), std::numeric_limits<double>::infinity());
      using Item = std::pair<double, int>;
      std::priority_queue<Item, std::vector<Item>, std::greater<>> pq;
      d[start] = 0.0;
      pq.emplace(0.0, start);
      while (!pq.empty()) {
        auto [du, u] = pq.top();
        pq.pop();
        if (du > d[u]) continue;
        for (int e : out_[u]) {
          if (!r.allowed.empty() && !r.allowed[e]) continue;
          const double nd = du + edges_[e].length;
          if (nd < d[edges_[e].to]) {
            d[edges_[e].to] = nd;
            pq.emplace(nd, edges_[e].to);
          }
        }
      }
      it = cache.emplace(start, std::move(d)).first;
    }
    return it->second[goal];
  }

  /// Per node: the cheapest path cost to `goal` over the robot's edges, by length or by time
  /// (length / min(robot speed, max_speed)).
  std::vector<double> cost_to(const Robot& r, int goal, bool by_time) const {
    std::vector<std::vector<int>> in(names_.size());
    for (std::size_t e = 0; e < edges_.size(); ++e) {
      if (r.allowed.empty() || r.allowed[e]) in[edges_[e].to].push_back(static_cast<int>(e));
    }
    std::vector<double> d(names_.size(), std::numeric_limits<double>::infinity());
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> pq;
    d[goal] = 0.0;
    pq.emplace(0.0, goal);
    while (!pq.empty()) {
      auto [dv, v] = pq.top();
      pq.pop();
      if (dv > d[v]) continue;
      for (int e : in[v]) {
        const Edge& ed = edges_[e];
        const double nd = dv + (by_time ? ed.length / std::min(r.speed, ed.max_speed) : ed.length);
        if (nd < d[ed.from]) {
          d[ed.from] = nd;
          pq.emplace(nd, ed.from);
        }
      }
    }
    return d;
  }
  void progressed(Robot& r, double t) {
    TraceMetrics& m = rep_.metrics;
    longest_gap_ = std::max(longest_gap_, t - r.last_progress_t);
    r.last_progress_t = t;
    for (std::size_t d : r.pending) {
      if (--deadlock_waiting_[d] == 0) ++m.deadlocks_resolved;
    }
    r.pending.clear();
  }

  // ---- events --------------------------------------------------------------------------------
  void event(const nlohmann::json& j, const std::string& type) {
    double t = 0.0;
    if (!number(j, "t", t, type.empty() ? "event" : type.c_str())) return;
    t_ = t;
    if (t < 0.0) fail("format", "negative time");
    if (t < last_t_)
      fail("format", "time decreases (previous event at t=" + num_str(last_t_) + ")");
    last_t_ = std::max(last_t_, t);
    rep_.metrics.last_t = last_t_;
    if (type == "task") {
      task(j, t);
    } else if (type == "depart") {
      depart(j, t);
    } else if (type == "arrive") {
      arrive(j, t);
    } else if (type == "complete") {
      complete(j, t);
    } else if (type == "plan") {
      plan(j);
    } else if (type == "collision") {
      collision(j, t);
    } else if (type == "delay" || type == "dwell" || type == "breakdown" || type == "repair") {
      noise_event(j, type, t);
    } else {
      fail("format", "unknown event type '" + type + "'");
    }
  }
  static std::string num_str(double v) {
    std::ostringstream s;
    s.precision(17);
    s << v;
    return s.str();
  }

  // A late traversal, a service stop, a breakdown or a repair (execution noise).
  void noise_event(const nlohmann::json& j, const std::string& type, double t) {
    const int ri = robot_field(j, type.c_str());
    if (ri < 0) return;
    Robot& r = robots_[ri];
    if (type == "delay") {
      const int from = node_field(j, "from", "delay");
      const int to = node_field(j, "to", "delay");
      double nominal = 0.0, actual = 0.0;
      const bool nums =
          number(j, "nominal", nominal, "delay") && number(j, "actual", actual, "delay");
      const std::string cause =
          j.contains("cause") && j["cause"].is_string() ? j["cause"].get<std::string>() : "";
      if (cause != "delay" && cause != "speed" && cause != "delay+speed")
        fail("noise", "delay: unknown cause '" + cause + "'");
      if (from < 0 || to < 0 || !nums) return;
      if (!r.moving() || edges_[r.edge].from != from || edges_[r.edge].to != to || r.depart_t != t)
        fail("noise", "robot '" + r.name + "': delay on " + names_[from] + "->" + names_[to] +
                          " is not the edge it just departed along");
      if (!(actual > nominal))
        fail("noise", "robot '" + r.name + "': delay with actual " + num_str(actual) +
                          " s not above nominal " + num_str(nominal) + " s");
      return;
    }
    const int node = node_field(j, "node", type.c_str());
    if (node < 0) return;
    if (r.moving() || r.at != node)
      fail("noise", "robot '" + r.name + "': " + type + " at '" + names_[node] +
                        "', which is not where it stands");
    if (type == "dwell") {
      double until = 0.0;
      if (!number(j, "until", until, "dwell")) return;
      if (r.has_task) fail("noise", "robot '" + r.name + "' dwells with an open task");
      if (!(until > t)) fail("noise", "robot '" + r.name + "': dwell ends before it starts");
      r.busy_until = until;
    } else if (type == "breakdown") {
      const bool permanent =
          j.contains("permanent") && j["permanent"].is_boolean() && j["permanent"].get<bool>();
      if (!j.contains("permanent") || !j["permanent"].is_boolean())
        fail("noise", "breakdown: 'permanent' is not true or false");
      double until = std::numeric_limits<double>::infinity();
      if (!permanent && !number(j, "until", until, "breakdown")) return;
      if (!j.contains("task_lost")) fail("noise", "breakdown: no 'task_lost'");
      const bool lost = j.contains("task_lost") && !j["task_lost"].is_null();
      if (lost) {
        const int goal = node_field(j, "task_lost", "breakdown");
        if (!r.has_task || goal != r.goal)
          fail("noise", "robot '" + r.name + "': breakdown loses a task it does not have");
      } else if (r.has_task) {
        fail("noise", "robot '" + r.name + "': breakdown with an open task that it does not lose");
      }
      r.has_task = false;
      r.goal = -1;
      r.broken = true;
      r.busy_until = until;
    } else {  // repair
      if (!r.broken || !std::isfinite(r.busy_until))
        fail("noise", "robot '" + r.name + "' is repaired without a breakdown that ends");
      else if (t < r.busy_until - 1e-9)
        fail("noise", "robot '" + r.name + "' is repaired before its repair time");
      r.broken = false;
      r.busy_until = -1.0;
    }
  }
  void check_not_busy(const Robot& r, double t, const char* what) {
    if (r.broken || t < r.busy_until - 1e-9)
      fail("noise",
           "robot '" + r.name + "' " + what + " while " + (r.broken ? "broken" : "dwelling"));
  }

  void task(const nlohmann::json& j, double t) {
    ++rep_.metrics.tasks;
    const int ri = robot_field(j, "task");
    const int goal = node_field(j, "goal", "task");
    const int start = node_field(j, "start", "task");
    double optimal = 0.0;
    const bool has_opt = number(j, "optimal", optimal, "task");
    if (ri < 0 || goal < 0 || start < 0 || !has_opt) return;
    Robot& r = robots_[ri];
    check_not_busy(r, t, "gets a task");
    if (r.moving()) {
      fail("task", "robot '" + r.name + "' gets a task while on edge " + edge_name(r.edge));
    } else if (start != r.at) {
      fail("task", "robot '" + r.name + "': task start '" + names_[start] + "' is not its node '" +
                       names_[r.at] + "'");
    }
    if (goal == start)
      fail("task", "robot '" + r.name + "': goal '" + names_[goal] + "' is its start");
    for (const Robot& o : robots_) {
      if (&o == &r) continue;
      if (holds(o, goal))
        fail("task",
             "robot '" + r.name + "': goal '" + names_[goal] + "' is held by '" + o.name + "'");
      if (o.has_task && o.goal == goal)
        fail("task",
             "robot '" + r.name + "': goal '" + names_[goal] + "' is the goal of '" + o.name + "'");
    }
    const double best = shortest(r, start, goal);
    if (!std::isfinite(best)) {
      fail("task", "robot '" + r.name + "': goal '" + names_[goal] + "' is unreachable from '" +
                       names_[start] + "'");
    } else if (std::fabs(best - optimal) > 1e-6) {
      fail("task", "robot '" + r.name + "': optimal " + num_str(optimal) + " from '" +
                       names_[start] + "' to '" + names_[goal] + "', but the shortest path is " +
                       num_str(best));
    }
    r.goal = goal;
    r.has_task = true;
    r.optimal = optimal;
    r.executed = 0.0;
    r.task_t = t;
    r.last_progress_t = t;
    r.to_goal = cost_to(r, goal, false);
    r.best = r.to_goal[start];
    r.optimal_time = cost_to(r, goal, true)[start];
  }

  void depart(const nlohmann::json& j, double t) {
    ++rep_.metrics.departs;
    const int ri = robot_field(j, "depart");
    const int from = node_field(j, "from", "depart");
    const int to = node_field(j, "to", "depart");
    if (ri < 0 || from < 0 || to < 0) return;
    Robot& r = robots_[ri];
    check_not_busy(r, t, "departs");
    if (r.moving()) {
      fail("motion", "robot '" + r.name + "' departs from '" + names_[from] +
                         "' while still on edge " + edge_name(r.edge));
      return;
    }
    if (from != r.at) {
      fail("motion", "robot '" + r.name + "' departs from '" + names_[from] + "' but is at '" +
                         names_[r.at] + "' (teleport)");
      r.at = from;  // carry on from where the trace says it is
    }
    auto eit = edge_id_.find({from, to});
    if (eit == edge_id_.end()) {
      fail("motion", "robot '" + r.name + "' departs along " + names_[from] + "->" + names_[to] +
                         ", which is no map edge");
      return;
    }
    const int e = eit->second;
    if (!r.allowed.empty() && !r.allowed[e])
      fail("motion",
           "robot '" + r.name + "' drives edge " + edge_name(e) + ", which it may not use");
    if (r.has_fragment) {
      bool inside = false;
      for (std::size_t i = 1; i < r.fragment.size() && !inside; ++i)
        inside = r.fragment[i - 1] == from && r.fragment[i] == to;
      if (!inside)
        fail("fragment", "robot '" + r.name + "' departs along " + edge_name(e) +
                             ", which is not a step of its fragment" + fragment_text(r.fragment));
    }
    if (r.has_task && r.at == r.goal)
      fail("task",
           "robot '" + r.name + "' leaves its goal '" + names_[r.goal] + "' without completing it");

    // Conflicts against the state before this depart.
    LastDepart ld;
    ld.t = t;
    ld.robot = ri;
    for (std::size_t oi = 0; oi < robots_.size(); ++oi) {
      const Robot& o = robots_[oi];
      if (static_cast<int>(oi) == ri) continue;
      const int other = static_cast<int>(oi);
      if (holds(o, to)) ld.with[0].insert(other);
      if (o.moving() && (o.edge == e || o.edge == edges_[e].reverse)) ld.with[1].insert(other);
      if (o.moving() && o.edge != e && o.edge != edges_[e].reverse && crosses(e, o.edge)) {
        if (!shares_node(e, o.edge)) ld.with[2].insert(other);
        if (!naive_)
          fail("crossing", "robot '" + r.name + "' on " + edge_name(e) + " crosses robot '" +
                               o.name + "' on " + edge_name(o.edge));
      }
      // Another robot on this edge or its reverse holds `to` as well: one holding violation.
      if (!naive_ && holds(o, to))
        fail("holding", "robot '" + r.name + "' departs along " + edge_name(e) + " into '" +
                            names_[to] + "', held by '" + o.name + "'");
    }
    if (!ld.with[0].empty()) ++rep_.metrics.collisions_node;
    if (!ld.with[1].empty()) ++rep_.metrics.collisions_edge;
    if (!ld.with[2].empty()) ++rep_.metrics.collisions_crossing;
    last_depart_ = ld;

    r.edge = e;
    r.depart_t = t;
  }

  void arrive(const nlohmann::json& j, double t) {
    ++rep_.metrics.arrives;
    const int ri = robot_field(j, "arrive");
    const int node = node_field(j, "node", "arrive");
    if (ri < 0 || node < 0) return;
    Robot& r = robots_[ri];
    if (!r.moving()) {
      fail("motion", "robot '" + r.name + "' arrives at '" + names_[node] +
                         "' without having departed (it is at rest at '" + names_[r.at] + "')");
      return;
    }
    const Edge& e = edges_[r.edge];
    if (node != e.to)
      fail("motion", "robot '" + r.name + "' arrives at '" + names_[node] +
                         "' but departed along " + edge_name(r.edge));
    const double least = e.length / std::min(r.speed, e.max_speed);
    if (t - r.depart_t < least - 1e-9)
      fail("motion", "robot '" + r.name + "' traverses " + edge_name(r.edge) + " in " +
                         num_str(t - r.depart_t) + " s, faster than its " + num_str(least) +
                         " s (length " + num_str(e.length) + " m at min(" + num_str(r.speed) +
                         ", " + num_str(e.max_speed) + ") m/s)");
    r.executed += e.length;
    r.at = node;
    r.edge = -1;
    if (r.has_task && r.to_goal[node] < r.best - 1e-9) {
      r.best = r.to_goal[node];
      progressed(r, t);
    }
  }

  void complete(const nlohmann::json& j, double t) {
    ++rep_.metrics.completes;
    const int ri = robot_field(j, "complete");
    const int goal = node_field(j, "goal", "complete");
    double executed = 0.0, optimal = 0.0;
    const bool nums =
        number(j, "executed", executed, "complete") && number(j, "optimal", optimal, "complete");
    if (ri < 0 || goal < 0 || !nums) return;
    Robot& r = robots_[ri];
    if (!r.has_task) {
      fail("task", "robot '" + r.name + "' completes '" + names_[goal] + "' without a task");
      return;
    }
    if (goal != r.goal)
      fail("task", "robot '" + r.name + "' completes '" + names_[goal] + "' but its goal is '" +
                       names_[r.goal] + "'");
    if (r.moving())
      fail("task", "robot '" + r.name + "' completes while on edge " + edge_name(r.edge));
    else if (r.at != goal)
      fail("task", "robot '" + r.name + "' completes '" + names_[goal] + "' standing at '" +
                       names_[r.at] + "'");
    if (std::fabs(executed - r.executed) > 1e-6 + 1e-9 * r.executed)
      fail("task", "robot '" + r.name + "': executed " + num_str(executed) +
                       " m, but the edges it arrived along since its task sum to " +
                       num_str(r.executed) + " m");
    if (!close(optimal, r.optimal, 1e-9))
      fail("task", "robot '" + r.name + "': complete says optimal " + num_str(optimal) +
                       " m, its task said " + num_str(r.optimal) + " m");
    if (t <= duration_ && r.optimal > 0.0) {
      ++rep_.metrics.throughput;
      sum_exec_ += r.executed;
      sum_opt_ += r.optimal;
      sum_ratio_ += r.executed / r.optimal;
    }
    const double took = t - r.task_t;
    durations_.push_back(took);
    if (took > rep_.metrics.longest_task_s) {
      rep_.metrics.longest_task_s = took;
      rep_.metrics.longest_task_x_optimal = r.optimal_time > 0.0 ? took / r.optimal_time : 0.0;
    }
    r.has_task = false;
    r.goal = -1;
  }

  /// A robot's new fragment: it must start where the robot plans from (its node at rest, the end
  /// of its edge while moving) and follow header edges.
  void fragment(Robot& r, std::vector<int> nodes) {
    if (!nodes.empty()) {
      const int from = r.moving() ? edges_[r.edge].to : r.at;
      if (nodes.front() != from)
        fail("fragment", "robot '" + r.name + "': fragment starts at '" + names_[nodes.front()] +
                             "', but the robot plans from '" + names_[from] + "'");
      for (std::size_t i = 1; i < nodes.size(); ++i) {
        if (!edge_id_.count({nodes[i - 1], nodes[i]}))
          fail("fragment", "robot '" + r.name + "': fragment step " + names_[nodes[i - 1]] + "->" +
                               names_[nodes[i]] + " is no map edge");
      }
    }
    r.fragment = std::move(nodes);
    r.has_fragment = true;
  }

  void plan(const nlohmann::json& j) {
    ++rep_.metrics.plan_calls;
    if (j.contains("deadlocks")) {
      const auto& list = j["deadlocks"];
      if (!list.is_array()) fail("format", "plan: 'deadlocks' is not a list");
      for (const auto& d : list.is_array() ? list : nlohmann::json::array()) {
        if (!d.is_object() || !d.contains("robots") || !d["robots"].is_array()) {
          fail("format", "plan: a deadlock without a 'robots' list");
          continue;
        }
        ++rep_.metrics.deadlocks_detected;
        const std::size_t id = deadlock_waiting_.size();
        deadlock_waiting_.push_back(0);
        for (const auto& n : d["robots"]) {
          const int ri = n.is_string() ? robot_of(n.get<std::string>(), "plan deadlocks") : -1;
          if (ri < 0) continue;
          robots_[ri].pending.push_back(id);
          ++deadlock_waiting_[id];
        }
        if (deadlock_waiting_[id] == 0) ++rep_.metrics.deadlocks_resolved;
      }
    }
    if (j.contains("fragments")) {
      const auto& f = j["fragments"];
      if (!f.is_object()) {
        fail("format", "plan: 'fragments' is not an object");
      } else {
        for (auto it = f.begin(); it != f.end(); ++it) {
          const int ri = robot_of(it.key(), "plan fragments");
          if (!it.value().is_array()) {
            fail("format", "plan: fragment of '" + it.key() + "' is not a list");
            continue;
          }
          std::vector<int> nodes;
          bool ok = true;
          for (const auto& n : it.value()) {
            const int id = n.is_string() ? node_of(n.get<std::string>(), "plan fragments") : -1;
            if (!n.is_string())
              fail("format", "plan: fragment of '" + it.key() + "' holds a non-name");
            ok = ok && id >= 0;
            nodes.push_back(id);
          }
          if (ri < 0 || !ok) continue;
          fragment(robots_[ri], std::move(nodes));
        }
      }
    }
    if (j.contains("critical")) {
      if (!j["critical"].is_array()) {
        fail("format", "plan: 'critical' is not a list");
      } else {
        for (const auto& n : j["critical"]) {
          if (!n.is_string())
            fail("format", "plan: 'critical' holds a non-name");
          else
            node_of(n.get<std::string>(), "plan critical");
        }
      }
    }
    if (j.contains("deferrals")) {
      if (!j["deferrals"].is_object()) {
        fail("format", "plan: 'deferrals' is not an object");
      } else {
        for (auto it = j["deferrals"].begin(); it != j["deferrals"].end(); ++it) {
          robot_of(it.key(), "plan deferrals");
          if (!it.value().is_string())
            fail("format", "plan: deferral of '" + it.key() + "' is not a node name");
          else
            node_of(it.value().get<std::string>(), "plan deferrals");
        }
      }
    }
    if (j.contains("deadlocks")) {
      if (!j["deadlocks"].is_array()) {
        fail("format", "plan: 'deadlocks' is not a list");
      } else {
        for (const auto& d : j["deadlocks"]) {
          if (!d.is_object() || !d.contains("robots") || !d["robots"].is_array()) {
            fail("format", "plan: a deadlock without a robot list");
            continue;
          }
          for (const auto& n : d["robots"]) {
            if (!n.is_string())
              fail("format", "plan: a deadlock names a non-robot");
            else
              robot_of(n.get<std::string>(), "plan deadlocks");
          }
        }
      }
    }
  }

  void collision(const nlohmann::json& j, double t) {
    std::string kind;
    if (!string(j, "kind", kind, "collision")) return;
    int k = kind == "node" ? 0 : kind == "edge" ? 1 : kind == "crossing" ? 2 : -1;
    if (k < 0) {
      fail("format", "collision: unknown kind '" + kind + "'");
      return;
    }
    ++(k == 0   ? rep_.metrics.collision_events_node
       : k == 1 ? rep_.metrics.collision_events_edge
                : rep_.metrics.collision_events_crossing);
    if (!j.contains("robots") || !j["robots"].is_array() || j["robots"].size() != 2 ||
        !j["robots"][0].is_string() || !j["robots"][1].is_string()) {
      fail("format", "collision: 'robots' is not a list of two robot names");
      return;
    }
    const int a = robot_of(j["robots"][0].get<std::string>(), "collision");
    const int b = robot_of(j["robots"][1].get<std::string>(), "collision");
    if (a < 0 || b < 0) return;
    if (!naive_) {
      fail("collision", "a " + kind + " collision between '" + robots_[a].name + "' and '" +
                            robots_[b].name + "' in a run of planner '" + planner_ + "'");
      return;
    }
    if (last_depart_.robot != a || last_depart_.t != t) {
      fail("collision", "a " + kind + " collision of '" + robots_[a].name +
                            "' that does not follow its depart at the same time");
      return;
    }
    if (!last_depart_.with[k].count(b))
      fail("collision", "a " + kind + " collision of '" + robots_[a].name + "' with '" +
                            robots_[b].name + "', which the validator does not see");
    if (last_depart_.reported[k])
      fail("collision",
           "a second " + kind + " collision for one depart of '" + robots_[a].name + "'");
    last_depart_.reported[k] = true;
  }

  // ---- summary ---------------------------------------------------------------------------------
  void finish_metrics() {
    TraceMetrics& m = rep_.metrics;
    const int n = m.throughput;
    m.poe_task = n ? sum_ratio_ / n : 0.0;
    m.poe_avg = sum_opt_ > 0.0 ? sum_exec_ / sum_opt_ : 0.0;
    // Called again at the end of run(): recompute, never accumulate.
    m.longest_stuck_s = longest_gap_;
    m.robots_stuck_at_end = m.tasks_open_over_600s = 0;
    m.oldest_open_task_s = 0.0;
    for (const Robot& r : robots_) {
      if (!r.has_task) continue;
      const double quiet = duration_ - r.last_progress_t;
      m.longest_stuck_s = std::max(m.longest_stuck_s, quiet);
      if (quiet > 300.0) ++m.robots_stuck_at_end;
      const double age = duration_ - r.task_t;
      m.oldest_open_task_s = std::max(m.oldest_open_task_s, age);
      if (age > 600.0) ++m.tasks_open_over_600s;
    }
    std::vector<double> d = durations_;
    std::sort(d.begin(), d.end());
    if (!d.empty()) {
      // Nearest rank: the ceil(0.95 n)-th smallest.
      std::size_t k = static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(d.size())));
      k = std::min(std::max<std::size_t>(k, 1), d.size());
      m.task_p95_s = d[k - 1];
    }
  }

  void summary(const nlohmann::json& s) {
    finish_metrics();
    const TraceMetrics& m = rep_.metrics;
    auto int_field = [&](const nlohmann::json& o, const char* key, const std::string& what,
                         int mine) {
      if (!o.contains(key) || !o[key].is_number_integer()) {
        fail("format", "summary has no integer '" + what + "'");
        return;
      }
      const long long v = o[key].get<long long>();
      if (v != mine)
        fail("metrics", "summary " + what + " is " + std::to_string(v) + ", the trace gives " +
                            std::to_string(mine));
    };
    auto real_field = [&](const char* key, double mine) {
      double v = 0.0;
      if (!number(s, key, v, "summary")) return;
      if (std::fabs(v - mine) > 1e-9 * std::max(std::fabs(v), std::fabs(mine)) + 1e-12)
        fail("metrics", std::string("summary ") + key + " is " + num_str(v) + ", the trace gives " +
                            num_str(mine));
    };
    int_field(s, "throughput", "throughput", m.throughput);
    real_field("poe_task", m.poe_task);
    real_field("poe_avg", m.poe_avg);
    int_field(s, "plan_calls", "plan_calls", m.plan_calls);
    // Liveness, when the summary carries it.
    auto live_real = [&](const char* key, double mine) {
      if (!s.contains(key)) return;
      double v = 0.0;
      if (!number(s, key, v, "summary")) return;
      if (!close(v, mine, 1e-9))
        fail("liveness", std::string("summary ") + key + " is " + num_str(v) +
                             ", the trace gives " + num_str(mine));
    };
    auto live_int = [&](const nlohmann::json& o, const char* key, const std::string& what,
                        int mine) {
      if (!o.contains(key)) return;
      if (!o[key].is_number_integer()) {
        fail("format", "summary has no integer '" + what + "'");
      } else if (o[key].get<long long>() != mine) {
        fail("liveness", "summary " + what + " is " + std::to_string(o[key].get<long long>()) +
                             ", the trace gives " + std::to_string(mine));
      }
    };
    live_real("longest_stuck_s", m.longest_stuck_s);
    live_int(s, "robots_stuck_at_end", "robots_stuck_at_end", m.robots_stuck_at_end);
    live_real("longest_task_s", m.longest_task_s);
    live_real("longest_task_x_optimal", m.longest_task_x_optimal);
    live_real("oldest_open_task_s", m.oldest_open_task_s);
    live_int(s, "tasks_open_over_600s", "tasks_open_over_600s", m.tasks_open_over_600s);
    live_real("task_p95_s", m.task_p95_s);
    if (s.contains("deadlocks") && s["deadlocks"].is_object()) {
      live_int(s["deadlocks"], "detected", "deadlocks.detected", m.deadlocks_detected);
      live_int(s["deadlocks"], "resolved", "deadlocks.resolved", m.deadlocks_resolved);
    }
    if (!s.contains("collisions") || !s["collisions"].is_object()) {
      fail("format", "summary has no 'collisions' object");
      return;
    }
    const auto& c = s["collisions"];
    if (naive_) {
      int_field(c, "node", "collisions.node", m.collisions_node);
      int_field(c, "edge", "collisions.edge", m.collisions_edge);
      int_field(c, "crossing", "collisions.crossing", m.collisions_crossing);
      if (m.collision_events_node != m.collisions_node ||
          m.collision_events_edge != m.collisions_edge ||
          m.collision_events_crossing != m.collisions_crossing)
        fail("collision", "collision events (node " + std::to_string(m.collision_events_node) +
                              ", edge " + std::to_string(m.collision_events_edge) + ", crossing " +
                              std::to_string(m.collision_events_crossing) +
                              ") differ from the validator's count (node " +
                              std::to_string(m.collisions_node) + ", edge " +
                              std::to_string(m.collisions_edge) + ", crossing " +
                              std::to_string(m.collisions_crossing) + ")");
    } else {
      for (const char* k : {"node", "edge", "crossing"}) {
        if (!c.contains(k) || !c[k].is_number_integer()) {
          fail("format", std::string("summary has no integer 'collisions.") + k + "'");
        } else if (c[k].get<long long>() != 0) {
          fail("collision", std::string("summary counts ") + std::to_string(c[k].get<long long>()) +
                                " " + k + " collisions in a run of planner '" + planner_ + "'");
        }
      }
    }
  }

  const TraceCheckOptions& opt_;
  TraceReport rep_;
  std::size_t line_ = 0;
  double t_ = std::numeric_limits<double>::quiet_NaN();
  double last_t_ = 0.0;
  bool summary_seen_ = false;
  std::string planner_;
  bool naive_ = false;
  double duration_ = 0.0;
  std::vector<std::string> names_;
  std::vector<Point> pos_;
  std::unordered_map<std::string, int> node_id_;
  std::vector<Edge> edges_;
  std::map<std::pair<int, int>, int> edge_id_;
  std::vector<std::vector<int>> out_;
  std::vector<Robot> robots_;
  std::unordered_map<std::string, int> robot_id_;
  std::map<std::string, std::unordered_map<int, std::vector<double>>> dist_cache_;
  LastDepart last_depart_;
  double sum_exec_ = 0.0, sum_opt_ = 0.0, sum_ratio_ = 0.0;
  std::vector<double> durations_;      // completed tasks, s
  double longest_gap_ = 0.0;           // longest closed span without progress, s
  std::vector<int> deadlock_waiting_;  // per deadlock: robots yet to progress
};

}  // namespace detail

/// Checks a whole trace (the text of a .jsonl file) against the mrpp-trace/1 contract.
inline TraceReport validate_trace(std::string_view text, const TraceCheckOptions& options = {}) {
  return detail::Checker(options).run(text);
}

/// The lines of a trace as JSON objects (for tests that look at events themselves). Lines that
/// do not parse become discarded values.
inline std::vector<nlohmann::json> parse_trace(std::string_view text) {
  std::vector<nlohmann::json> out;
  std::size_t b = 0;
  while (b < text.size()) {
    std::size_t e = text.find('\n', b);
    if (e == std::string_view::npos) e = text.size();
    out.push_back(nlohmann::json::parse(text.substr(b, e - b), nullptr, false));
    b = e + 1;
  }
  return out;
}

}  // namespace mrpp::trace_check
