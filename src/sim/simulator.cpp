#include "mrpp/sim/simulator.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <queue>
#include <stdexcept>

#include "mrpp/core/error.hpp"
#include "mrpp/planners/registry.hpp"
#include "mrpp/planning/planner.hpp"
#include "mrpp/routing/connectivity.hpp"
#include "mrpp/routing/route_search.hpp"
#include "sim/rng.hpp"
#include "sim/trace_writer.hpp"

namespace mrpp::sim {

namespace {

constexpr double kStuckAtEndS = 300.0;

// Appends `item` to a JSON list under construction, with a comma before all but the first.
// (Not `s += (i ? "," : "") + item`: GCC 12 warns falsely about that with -Wrestrict.)
void append_item(std::string& s, std::size_t index, const std::string& item) {
  if (index) s += ',';
  s += item;
}

struct Robot {
  const RobotSpec* spec = nullptr;
  std::size_t profile_class = 0;  // index into the distinct permission masks
  NodeId at = kNoNode;            // at rest: its node; moving: the edge's end node
  NodeId leaving = kNoNode;       // moving: the node it left
  EdgeId edge = kNoEdge;
  double depart_t = 0.0, arrive_t = 0.0;
  NodeId goal = kNoNode;
  NodeId task_start = kNoNode;
  double task_t = 0.0, optimal = 0.0, executed = 0.0;
  bool planned = false;
  std::vector<NodeId> path;  // latest path from the planner; path[pos] == at
  std::size_t pos = 0;
  bool idle = false;
  double idle_since = 0.0;
  int tasks = 0;
  std::vector<NodeId> last_traced_path;

  bool moving() const { return leaving != kNoNode; }
};

struct ProfileClass {
  routing::EdgePermissions permissions;
  std::vector<int> component;  // SCC id per node
};

class Simulation {
 public:
  explicit Simulation(const SimulationConfig& c)
      : cfg_(c), m_(*c.map), rng_(c.seed), trace_(c.trace), search_(m_) {}

  SimulationResult run();

 private:
  void validate_and_place();
  void assign_task(Robot& r, double t);
  void plan_instance(double t);
  void try_depart(Robot& r, double t);
  void arrive(Robot& r, double t);
  void mark_idle(Robot& r, double t);
  void clear_idle(Robot& r, double t);
  std::string plan_fields(const planning::Plan& plan, double wall_us);
  const std::string& rname(const Robot& r) const { return r.spec->name; }
  const std::string& nname(NodeId n) const { return m_.node(n).name; }
  RobotId other_holder(NodeId n, const Robot& self) const;
  RobotId other_on_edge(EdgeId e, const Robot& self) const;

  const SimulationConfig& cfg_;
  const map::Map& m_;
  detail::Rng rng_;
  detail::TraceWriter trace_;
  routing::RouteSearch search_;
  std::unique_ptr<planning::Planner> planner_;
  bool interlock_ = true;
  std::vector<ProfileClass> classes_;
  std::vector<Robot> robots_;
  std::vector<int> hold_count_;  // robots holding each node
  std::vector<int> edge_occ_;    // robots on each edge
  std::vector<NodeId> goal_of_;  // per node: robot whose goal it is, or kNoRobot
  using Arrival = std::pair<double, RobotId>;
  std::priority_queue<Arrival, std::vector<Arrival>, std::greater<>> arrivals_;
  std::vector<metrics::CompletedTask> completed_;
  std::vector<double> plan_us_;
  metrics::RunMetrics met_;
  double waiting_total_ = 0.0;
  std::vector<planning::RobotView> views_;
  bool any_idle_ = false;
};

void Simulation::validate_and_place() {
  const std::size_t n_nodes = m_.node_count();
  if (cfg_.fleet.empty()) throw ConfigError("the fleet has no robots");
  if (!(cfg_.duration > 0.0) || !std::isfinite(cfg_.duration))
    throw ConfigError(
        fmt::format("duration must be a positive number of seconds, got {}", cfg_.duration));
  if (!(cfg_.replan_interval > 0.0)) throw ConfigError("replan interval must be positive");
  if (cfg_.fleet.size() * 2 > n_nodes)
    throw ConfigError(fmt::format(
        "{} robots do not fit map '{}' with {} nodes: every robot needs a node to stand on and a "
        "free node as its goal",
        cfg_.fleet.size(), m_.name(), n_nodes));
  planner_ = planners::make_planner(cfg_.planner, cfg_.planner_params);
  interlock_ = !planner_->allows_collisions();

  robots_.resize(cfg_.fleet.size());
  for (std::size_t i = 0; i < cfg_.fleet.size(); ++i) {
    const RobotSpec& spec = cfg_.fleet[i];
    if (!(spec.profile.speed > 0.0) || !std::isfinite(spec.profile.speed))
      throw ConfigError(fmt::format("robot '{}': speed must be positive", spec.name));
    robots_[i].spec = &spec;
    // Robots with equal profiles share one mask and one component labelling.
    std::size_t cls = classes_.size();
    for (std::size_t j = 0; j < i; ++j) {
      const auto& p = cfg_.fleet[j].profile;
      if (p.width == spec.profile.width && p.type == spec.profile.type &&
          p.attributes == spec.profile.attributes) {
        cls = robots_[j].profile_class;
        break;
      }
    }
    if (cls == classes_.size()) {
      ProfileClass pc{routing::EdgePermissions(m_, spec.profile), {}};
      if (pc.permissions.allowed_count() == 0)
        throw ConfigError(fmt::format("robot '{}' (type '{}', width {} m) fits no edge of map '{}'",
                                      spec.name, spec.profile.type, spec.profile.width, m_.name()));
      pc.component = routing::strongly_connected_components(m_, &pc.permissions);
      classes_.push_back(std::move(pc));
    }
    robots_[i].profile_class = cls;
  }

  hold_count_.assign(n_nodes, 0);
  edge_occ_.assign(m_.edge_count(), 0);
  goal_of_.assign(n_nodes, kNoRobot);
  // Given starts first (they must be distinct), then random ones in each robot's largest
  // strongly connected component.
  for (Robot& r : robots_) {
    if (r.spec->start.empty()) continue;
    auto id = m_.find_node(r.spec->start);
    if (!id)
      throw UnknownNameError(fmt::format("robot '{}': start node '{}' is not on map '{}'",
                                         r.spec->name, r.spec->start, m_.name()));
    if (hold_count_[*id])
      throw ConfigError(fmt::format("robots share start node '{}'", nname(*id)));
    r.at = *id;
    hold_count_[*id] = 1;
  }
  for (Robot& r : robots_) {
    const auto& comp = classes_[r.profile_class].component;
    if (r.at != kNoNode) {
      // A start from which the robot can go nowhere and come back is unusable.
      const int c = comp[r.at];
      if (std::count(comp.begin(), comp.end(), c) < 2)
        throw ConfigError(
            fmt::format("robot '{}': from start node '{}' it can reach no other node "
                        "and come back",
                        rname(r), nname(r.at)));
      continue;
    }
    std::vector<int> size(n_nodes + 1, 0);
    for (int c : comp) ++size[c];
    const int best = static_cast<int>(std::max_element(size.begin(), size.end()) - size.begin());
    std::vector<NodeId> free;
    for (NodeId v = 0; v < n_nodes; ++v) {
      if (comp[v] == best && !hold_count_[v]) free.push_back(v);
    }
    if (free.size() < 2)
      throw ConfigError(
          fmt::format("no free start node left for robot '{}' on map '{}'", rname(r), m_.name()));
    r.at = free[rng_.below(free.size())];
    hold_count_[r.at] = 1;
  }
}

void Simulation::assign_task(Robot& r, double t) {
  const auto& comp = classes_[r.profile_class].component;
  const int home = comp[r.at];
  std::vector<NodeId> candidates;
  for (NodeId v = 0; v < m_.node_count(); ++v) {
    if (v != r.at && comp[v] == home && hold_count_[v] == 0 && goal_of_[v] == kNoRobot)
      candidates.push_back(v);
  }
  if (r.goal != kNoNode && goal_of_[r.goal] == static_cast<RobotId>(&r - robots_.data()))
    goal_of_[r.goal] = kNoRobot;
  r.goal = kNoNode;
  if (candidates.empty()) return;  // retried at the next planning instance
  r.goal = candidates[rng_.below(candidates.size())];
  goal_of_[r.goal] = static_cast<RobotId>(&r - robots_.data());
  routing::SearchOptions so;
  so.permissions = &classes_[r.profile_class].permissions;
  r.optimal = search_.shortest(r.at, r.goal, so)->length;
  r.task_start = r.at;
  r.task_t = t;
  r.executed = 0.0;
  r.planned = false;
  trace_.task(t, rname(r), nname(r.goal), nname(r.at), r.optimal);
}

RobotId Simulation::other_holder(NodeId n, const Robot& self) const {
  for (const Robot& o : robots_) {
    if (&o != &self && (o.at == n || o.leaving == n))
      return static_cast<RobotId>(&o - robots_.data());
  }
  return kNoRobot;
}

RobotId Simulation::other_on_edge(EdgeId e, const Robot& self) const {
  for (const Robot& o : robots_) {
    if (&o != &self && o.moving() && o.edge == e) return static_cast<RobotId>(&o - robots_.data());
  }
  return kNoRobot;
}

void Simulation::mark_idle(Robot& r, double t) {
  if (!r.idle) {
    r.idle = true;
    r.idle_since = t;
  }
  any_idle_ = true;
}

void Simulation::clear_idle(Robot& r, double t) {
  if (!r.idle) return;
  r.idle = false;
  const double stuck = t - r.idle_since;
  waiting_total_ += stuck;
  met_.longest_stuck_s = std::max(met_.longest_stuck_s, stuck);
}

void Simulation::try_depart(Robot& r, double t) {
  const bool has_goal = r.goal != kNoNode && r.goal != r.at;
  if (r.pos + 1 >= r.path.size()) {
    if (has_goal) mark_idle(r, t);
    return;
  }
  const NodeId next = r.path[r.pos + 1];
  const EdgeId e = *m_.find_edge(r.at, next);
  auto crossing_busy = [&]() -> EdgeId {
    for (EdgeId x : m_.crossing_edges(e)) {
      if (edge_occ_[x] > 0) return x;
    }
    return kNoEdge;
  };
  const EdgeId busy = crossing_busy();
  // The executor's one safety rule: wait at the node while a crossing edge is in use (robots
  // passing through each other, as Naive does, are the only exception).
  if (interlock_ && busy != kNoEdge) {
    mark_idle(r, t);
    return;
  }
  // Collisions are counted, never prevented: for every planner but Naive one is a planner bug.
  const RobotId on_same = other_on_edge(e, r);
  const RobotId on_reverse =
      m_.edge(e).reverse != kNoEdge ? other_on_edge(m_.edge(e).reverse, r) : kNoRobot;
  const RobotId at_next = hold_count_[next] > 0 ? other_holder(next, r) : kNoRobot;
  auto collide = [&](const char* kind, RobotId other, int& counter) {
    ++counter;
    trace_.collision(t, kind, rname(r), rname(robots_[other]));
  };

  clear_idle(r, t);
  trace_.depart(t, rname(r), nname(r.at), nname(next));
  if (on_same != kNoRobot || on_reverse != kNoRobot)
    collide("edge", on_same != kNoRobot ? on_same : on_reverse, met_.collisions_edge);
  if (at_next != kNoRobot) collide("node", at_next, met_.collisions_node);
  if (busy != kNoEdge) {
    for (const Robot& o : robots_) {
      if (o.moving() && o.edge == busy) {
        collide("crossing", static_cast<RobotId>(&o - robots_.data()), met_.collisions_crossing);
        break;
      }
    }
  }
  r.leaving = r.at;
  r.at = next;
  r.edge = e;
  ++hold_count_[next];
  ++edge_occ_[e];
  r.depart_t = t;
  r.arrive_t = t + routing::traversal_time(m_.edge(e), r.spec->profile.speed);
  ++r.pos;
  arrivals_.emplace(r.arrive_t, static_cast<RobotId>(&r - robots_.data()));
  met_.sim_events += 1;
}

void Simulation::arrive(Robot& r, double t) {
  --edge_occ_[r.edge];
  --hold_count_[r.leaving];
  r.executed += m_.edge(r.edge).length;
  r.leaving = kNoNode;
  r.edge = kNoEdge;
  trace_.arrive(t, rname(r), nname(r.at));
  met_.sim_events += 1;
  if (r.at == r.goal) {
    trace_.complete(t, rname(r), nname(r.goal), r.executed, r.optimal);
    completed_.push_back({t, r.executed, r.optimal});
    ++r.tasks;
    r.path.clear();
    r.pos = 0;
    assign_task(r, t);
  }
}

std::string Simulation::plan_fields(const planning::Plan& plan, double wall_us) {
  std::string s;
  if (!plan.critical.empty()) {
    s += R"(,"critical":[)";
    for (std::size_t i = 0; i < plan.critical.size(); ++i)
      append_item(s, i, detail::json_string(nname(plan.critical[i])));
    s += "]";
  }
  // Only the robots whose fragment changed since the last plan event: the viewer carries the
  // others over. This keeps hour-long traces small.
  std::string frag;
  for (Robot& r : robots_) {
    const std::vector<NodeId>& p = r.path;
    if (p == r.last_traced_path) continue;
    r.last_traced_path = p;
    append_item(frag, frag.empty() ? 0 : 1, detail::json_string(rname(r)));
    frag += ":[";
    for (std::size_t i = 0; i < p.size(); ++i)
      append_item(frag, i, detail::json_string(nname(p[i])));
    frag += "]";
  }
  if (!frag.empty()) {
    s += R"(,"fragments":{)";
    s += frag;
    s += "}";
  }
  if (!plan.deadlocks.empty()) {
    s += R"(,"deadlocks":[)";
    for (std::size_t i = 0; i < plan.deadlocks.size(); ++i) {
      const auto& d = plan.deadlocks[i];
      s += fmt::format(R"({}{{"kind":{},"resolution":{},"robots":[)", i ? "," : "",
                       detail::json_string(d.kind),
                       detail::json_string(d.resolution.empty() ? "none" : d.resolution));
      for (std::size_t j = 0; j < d.robots.size(); ++j)
        append_item(s, j, detail::json_string(rname(robots_[d.robots[j]])));
      s += "]}";
    }
    s += "]";
  }
  if (!plan.deferrals.empty()) {
    s += R"(,"deferrals":{)";
    for (std::size_t i = 0; i < plan.deferrals.size(); ++i)
      s += fmt::format("{}{}:{}", i ? "," : "",
                       detail::json_string(rname(robots_[plan.deferrals[i].first])),
                       detail::json_string(nname(plan.deferrals[i].second)));
    s += "}";
  }
  if (!plan.prioritised.empty()) {
    s += R"(,"prioritised":[)";
    for (std::size_t i = 0; i < plan.prioritised.size(); ++i)
      append_item(s, i, detail::json_string(rname(robots_[plan.prioritised[i]])));
    s += "]";
  }
  if (cfg_.trace_timing) s += fmt::format(R"(,"wall_us":{})", std::llround(wall_us));
  return s;
}

void Simulation::plan_instance(double t) {
  for (Robot& r : robots_) {
    if (r.goal == kNoNode && !r.moving()) assign_task(r, t);
  }
  views_.resize(robots_.size());
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    Robot& r = robots_[i];
    planning::RobotView& v = views_[i];
    v.id = static_cast<RobotId>(i);
    v.name = &r.spec->name;
    v.profile = &r.spec->profile;
    v.permissions = &classes_[r.profile_class].permissions;
    v.at = r.at;
    v.leaving = r.leaving;
    if (r.moving()) {
      const double frac = (r.arrive_t - t) / std::max(1e-12, r.arrive_t - r.depart_t);
      v.remaining_time = r.arrive_t - t;
      v.remaining_length = frac * m_.edge(r.edge).length;
    } else {
      v.remaining_time = v.remaining_length = 0.0;
    }
    v.goal = r.goal;
    v.task_start_time = r.task_t;
    v.optimal_length = r.optimal;
    v.planned_for_task = r.planned;
    v.idle_since = r.idle ? r.idle_since : t;
  }
  planning::PlanningContext ctx{&m_, t, views_};
  const auto t0 = std::chrono::steady_clock::now();
  planning::Plan plan = planner_->plan(ctx);
  const double wall_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  plan_us_.push_back(wall_us);
  ++met_.plan_calls;
  if (plan.paths.size() != robots_.size())
    throw std::logic_error(fmt::format("planner '{}' returned {} paths for {} robots",
                                       planner_->name(), plan.paths.size(), robots_.size()));
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    Robot& r = robots_[i];
    std::vector<NodeId>& p = plan.paths[i];
    if (p.size() < 2) p.clear();
    if (!p.empty() && p.front() != r.at)
      throw std::logic_error(
          fmt::format("planner '{}' gave robot '{}' a path that starts at '{}', "
                      "not at '{}'",
                      planner_->name(), rname(r), nname(p.front()), nname(r.at)));
    for (std::size_t k = 1; k < p.size(); ++k) {
      auto e = m_.find_edge(p[k - 1], p[k]);
      if (!e || !classes_[r.profile_class].permissions.allows(*e))
        throw std::logic_error(fmt::format("planner '{}' gave robot '{}' the non-edge {} -> {}",
                                           planner_->name(), rname(r), nname(p[k - 1]),
                                           nname(p[k])));
    }
    r.path = std::move(p);
    r.pos = 0;
    if (!r.path.empty()) r.planned = true;
  }
  met_.deadlocks_detected += static_cast<int>(plan.deadlocks.size());
  for (const auto& d : plan.deadlocks) met_.deadlocks_resolved += d.resolution.empty() ? 0 : 1;
  if (trace_.enabled()) trace_.plan(t, plan_fields(plan, wall_us));
  any_idle_ = false;
  for (Robot& r : robots_) {
    if (!r.moving()) try_depart(r, t);
  }
}

SimulationResult Simulation::run() {
  const auto wall0 = std::chrono::steady_clock::now();
  validate_and_place();
  // The trace's map: edges that at least one robot may use.
  std::vector<char> edge_in_trace(m_.edge_count(), 0);
  for (const ProfileClass& pc : classes_) {
    for (EdgeId e = 0; e < m_.edge_count(); ++e) edge_in_trace[e] |= pc.permissions.allows(e);
  }
  std::vector<NodeId> starts;
  for (const Robot& r : robots_) starts.push_back(r.at);
  trace_.header(m_, edge_in_trace, planner_->name(), cfg_.seed, cfg_.duration, cfg_.fleet, starts);

  for (Robot& r : robots_) assign_task(r, 0.0);
  double last_plan = 0.0;
  plan_instance(0.0);
  while (true) {
    const double next_arrival = arrivals_.empty() ? INFINITY : arrivals_.top().first;
    const double next_tick = any_idle_ ? last_plan + cfg_.replan_interval : INFINITY;
    const double t = std::min(next_arrival, next_tick);
    if (!(t <= cfg_.duration)) break;
    while (!arrivals_.empty() && arrivals_.top().first == t) {
      const RobotId id = arrivals_.top().second;
      arrivals_.pop();
      arrive(robots_[id], t);
    }
    plan_instance(t);
    last_plan = t;
  }
  for (Robot& r : robots_) {
    if (r.idle && cfg_.duration - r.idle_since > kStuckAtEndS) ++met_.robots_stuck_at_end;
    clear_idle(r, cfg_.duration);
  }

  met_.duration_s = cfg_.duration;
  metrics::compute_task_metrics(completed_, cfg_.duration, met_);
  met_.plan_us_p50 = metrics::percentile(plan_us_, 50);
  met_.plan_us_p95 = metrics::percentile(plan_us_, 95);
  met_.plan_us_max = plan_us_.empty() ? 0.0 : *std::max_element(plan_us_.begin(), plan_us_.end());
  met_.waiting_share = waiting_total_ / (cfg_.duration * static_cast<double>(robots_.size()));
  for (const Robot& r : robots_) met_.tasks_per_robot.push_back(r.tasks);
  trace_.summary(metrics::summary_json(met_, cfg_.trace_timing).dump());

  SimulationResult res;
  res.metrics = met_;
  res.planner = std::string(planner_->name());
  res.robots = robots_.size();
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return res;
}

}  // namespace

SimulationResult run_simulation(const SimulationConfig& config) {
  if (!config.map) throw ConfigError("no map given");
  Simulation sim(config);
  return sim.run();
}

}  // namespace mrpp::sim
