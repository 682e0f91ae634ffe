#include "mrpp/sim/simulator.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <queue>
#include <stdexcept>

#include "mrpp/core/error.hpp"
#include "mrpp/metrics/liveness.hpp"
#include "mrpp/planners/registry.hpp"
#include "mrpp/planning/planner.hpp"
#include "mrpp/routing/connectivity.hpp"
#include "mrpp/routing/route_search.hpp"
#include "mrpp/sim/coordinator.hpp"
#include "sim/rng.hpp"
#include "sim/trace_writer.hpp"

namespace mrpp::sim {

namespace {

constexpr double kNotSo = -1.0;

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
  std::vector<NodeId> path;  // latest path from the planner; path[pos] == at
  std::size_t pos = 0;
  bool idle = false;
  double idle_since = 0.0;
  int tasks = 0;
  // Execution noise: when it should have arrived by the plan's times, and until when it stands
  // for service or broken (kNotSo: it does not; infinity: broken for good).
  double nominal_arrive_t = 0.0;
  double dwell_until = kNotSo, broken_until = kNotSo;
  bool breakdown_pending = false;  // broke down on an edge: stops on reaching its node
  double late_wait_since = kNotSo;
  NodeId hop_from = kNoNode, hop_goal = kNoNode, hop = kNoNode;  // next node of the direct route

  bool moving() const { return leaving != kNoNode; }
  bool immobile() const { return dwell_until != kNotSo || broken_until != kNotSo; }
};

class Simulation {
 public:
  explicit Simulation(const SimulationConfig& c)
      : cfg_(c),
        m_(*c.map),
        rng_(c.seed),
        trace_(c.trace),
        search_(m_),
        noise_(c.noise, c.seed, c.fleet.size()) {}

  SimulationResult run();

 private:
  void validate_and_place();
  void assign_task(Robot& r, double t);
  void plan_instance(double t);
  void try_depart(Robot& r, double t);
  void arrive(Robot& r, double t);
  void mark_idle(Robot& r, double t);
  void clear_idle(Robot& r, double t);
  const std::string& rname(const Robot& r) const { return r.spec->name; }
  const std::string& nname(NodeId n) const { return m_.node(n).name; }
  RobotId other_holder(NodeId n, const Robot& self) const;
  RobotId other_on_edge(EdgeId e, const Robot& self) const;
  // Execution noise (src/sim/noise.cpp draws it; these apply it).
  double next_noise_event() const;
  void apply_noise_events(double t);
  void break_down(Robot& r, double t);
  bool late(const Robot& o, double t) const;
  void note_wait(Robot& r, double t, RobotId blocker);
  RobotId late_blocker(Robot& r, double t);
  std::string noise_header() const;

  const SimulationConfig& cfg_;
  const map::Map& m_;
  detail::Rng rng_;
  detail::TraceWriter trace_;
  // The planning state, planner and plan checks: the step API's, so both plan alike.
  std::unique_ptr<Coordinator> coord_;
  routing::RouteSearch search_;  // direct routes, to tell who waits behind a late robot
  planning::Planner* planner_ = nullptr;
  bool interlock_ = true;
  const std::vector<ProfileClass>& classes() const { return coord_->profile_classes(); }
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
  bool any_idle_ = false;
  detail::NoiseModel noise_;
  NoiseMetrics noise_met_;
  std::unique_ptr<metrics::LivenessTracker> live_;  // task age and progress toward goals
};

void Simulation::validate_and_place() {
  const std::size_t n_nodes = m_.node_count();
  if (cfg_.fleet.empty()) throw ConfigError("the fleet has no robots");
  if (!(cfg_.duration > 0.0) || !std::isfinite(cfg_.duration))
    throw ConfigError(
        fmt::format("duration must be a positive number of seconds, got {}", cfg_.duration));
  if (!(cfg_.replan_interval > 0.0)) throw ConfigError("replan interval must be positive");
  validate_noise(cfg_.noise);
  if (cfg_.fleet.size() * 2 > n_nodes)
    throw ConfigError(fmt::format(
        "{} robots do not fit map '{}' with {} nodes: every robot needs a node to stand on and a "
        "free node as its goal",
        cfg_.fleet.size(), m_.name(), n_nodes));
  // The coordinator checks the fleet and makes the planner and the permission classes.
  coord_ = std::make_unique<Coordinator>(cfg_.map, cfg_.fleet, cfg_.planner, cfg_.planner_params);
  planner_ = &coord_->planner();
  interlock_ = !planner_->allows_collisions();

  robots_.resize(cfg_.fleet.size());
  for (std::size_t i = 0; i < cfg_.fleet.size(); ++i) {
    robots_[i].spec = &cfg_.fleet[i];
    robots_[i].profile_class = coord_->class_index(static_cast<RobotId>(i));
  }
  std::vector<metrics::LivenessTracker::RobotInfo> live;
  for (const Robot& r : robots_)
    live.push_back({&classes()[r.profile_class].permissions, r.spec->profile.speed});
  live_ = std::make_unique<metrics::LivenessTracker>(m_, std::move(live));

  for (const auto& failure : cfg_.noise.fail_at) {
    const std::string& name = failure.first;  // not a structured binding: lambdas capture it
    const double when = failure.second;
    const auto it = std::find_if(cfg_.fleet.begin(), cfg_.fleet.end(),
                                 [&](const RobotSpec& f) { return f.name == name; });
    if (it == cfg_.fleet.end())
      throw UnknownNameError(fmt::format("scripted failure of robot '{}': no such robot", name));
    noise_.schedule_failure(static_cast<std::size_t>(it - cfg_.fleet.begin()), when);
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
    const auto& comp = classes()[r.profile_class].component;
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
  const auto& comp = classes()[r.profile_class].component;
  const int home = comp[r.at];
  std::vector<NodeId> candidates;
  for (NodeId v = 0; v < m_.node_count(); ++v) {
    if (v != r.at && comp[v] == home && hold_count_[v] == 0 && goal_of_[v] == kNoRobot)
      candidates.push_back(v);
  }
  if (r.goal != kNoNode && goal_of_[r.goal] == static_cast<RobotId>(&r - robots_.data()))
    goal_of_[r.goal] = kNoRobot;
  r.goal = kNoNode;
  const auto id = static_cast<RobotId>(&r - robots_.data());
  coord_->update_at_node(id, r.at, t);
  coord_->clear_goal(id);
  if (candidates.empty()) return;  // retried at the next planning instance
  r.goal = candidates[rng_.below(candidates.size())];
  goal_of_[r.goal] = id;
  coord_->set_goal(id, r.goal, t);
  r.optimal = coord_->state(id).optimal_length;
  r.task_start = r.at;
  r.task_t = t;
  r.executed = 0.0;
  trace_.task(t, rname(r), nname(r.goal), nname(r.at), r.optimal);
  live_->task_given(static_cast<std::size_t>(&r - robots_.data()), t, r.at, r.goal);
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
}

void Simulation::try_depart(Robot& r, double t) {
  const bool has_goal = r.goal != kNoNode && r.goal != r.at;
  if (r.immobile() || r.pos + 1 >= r.path.size()) {
    note_wait(r, t, r.immobile() ? kNoRobot : late_blocker(r, t));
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
  // The executor's safety rules: depart onto a node only when no other robot holds it, and wait
  // at the node while a crossing edge is in use (robots passing through each other, as Naive
  // does, are the only exception). On time, a correct planner never meets the first; when a robot
  // is late it does, and the robot behind waits until the next planning instance.
  if (interlock_ && (busy != kNoEdge || hold_count_[next] > 0)) {
    note_wait(r, t, busy != kNoEdge ? other_on_edge(busy, r) : other_holder(next, r));
    mark_idle(r, t);
    return;
  }
  note_wait(r, t, kNoRobot);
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
  const double nominal = routing::traversal_time(m_.edge(e), r.spec->profile.speed);
  const RobotId id = static_cast<RobotId>(&r - robots_.data());
  const detail::NoiseModel::Traversal go = noise_.traversal(id, nominal);
  r.nominal_arrive_t = t + nominal;
  r.arrive_t = t + go.time;
  if (go.time > nominal) {
    ++noise_met_.delays;
    noise_met_.delay_time_s +=
        std::min(r.arrive_t, cfg_.duration) - std::min(r.nominal_arrive_t, cfg_.duration);
    const char* cause = go.delayed ? (go.speed_factor < 1.0 ? "delay+speed" : "delay") : "speed";
    trace_.delay(t, rname(r), nname(r.leaving), nname(next), nominal, go.time, cause);
  }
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
  const std::size_t id = static_cast<std::size_t>(&r - robots_.data());
  live_->arrived(id, t, r.at);
  if (r.at == r.goal) {
    trace_.complete(t, rname(r), nname(r.goal), r.executed, r.optimal);
    live_->task_completed(id, t);
    completed_.push_back({t, r.executed, r.optimal});
    ++r.tasks;
    r.path.clear();
    r.pos = 0;
    if (const double d = noise_.dwell(static_cast<RobotId>(&r - robots_.data())); d > 0.0) {
      // Service at the goal: the next task comes when it is done (apply_noise_events).
      goal_of_[r.goal] = kNoRobot;
      r.goal = kNoNode;
      coord_->clear_goal(static_cast<RobotId>(id));
      r.dwell_until = t + d;
      ++noise_met_.dwells;
      noise_met_.dwell_time_s += std::min(r.dwell_until, cfg_.duration) - t;
      trace_.dwell(t, rname(r), nname(r.at), r.dwell_until);
    } else {
      assign_task(r, t);
    }
  }
  if (r.breakdown_pending) break_down(r, t);
}

double Simulation::next_noise_event() const {
  if (!noise_.enabled()) return INFINITY;
  double next = INFINITY;
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    const Robot& r = robots_[i];
    if (r.dwell_until != kNotSo) next = std::min(next, r.dwell_until);
    if (r.broken_until != kNotSo) {
      next = std::min(next, r.broken_until);
    } else if (!r.breakdown_pending) {
      next = std::min(next, noise_.next_breakdown(i));
    }
  }
  return next;
}

void Simulation::apply_noise_events(double t) {
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    Robot& r = robots_[i];
    if (r.broken_until != kNotSo && r.broken_until <= t) {
      r.broken_until = kNotSo;
      trace_.repair(t, rname(r), nname(r.at));
      noise_.repaired(i, t);
    }
    if (r.dwell_until != kNotSo && r.dwell_until <= t) r.dwell_until = kNotSo;  // task: next plan
    if (r.broken_until == kNotSo && !r.breakdown_pending && noise_.next_breakdown(i) <= t) {
      if (r.moving()) {
        r.breakdown_pending = true;
      } else {
        break_down(r, t);
      }
    }
  }
}

// The robot stops where it stands: its open task is lost, it gets no new one until repaired, and
// the planners see it as a parked robot (no goal) to route around.
void Simulation::break_down(Robot& r, double t) {
  const std::size_t id = static_cast<std::size_t>(&r - robots_.data());
  r.breakdown_pending = false;
  note_wait(r, t, kNoRobot);
  clear_idle(r, t);
  if (r.dwell_until != kNotSo) {
    noise_met_.dwell_time_s -= std::min(r.dwell_until, cfg_.duration) - t;
    r.dwell_until = kNotSo;
  }
  std::string lost;
  if (r.goal != kNoNode) {
    lost = nname(r.goal);
    ++noise_met_.tasks_lost;
    goal_of_[r.goal] = kNoRobot;
    r.goal = kNoNode;
    coord_->clear_goal(static_cast<RobotId>(id));
    live_->task_lost(id);
  }
  r.path.clear();
  r.pos = 0;
  r.broken_until = noise_.break_down(id, t);
  ++noise_met_.breakdowns;
  const bool permanent = !std::isfinite(r.broken_until);
  if (permanent) ++noise_met_.permanent_failures;
  noise_met_.repair_time_s += std::min(r.broken_until, cfg_.duration) - t;
  trace_.breakdown(t, rname(r), nname(r.at), permanent ? -1.0 : r.broken_until, lost);
}

bool Simulation::late(const Robot& o, double t) const {
  return (o.moving() && t > o.nominal_arrive_t) || o.immobile();
}

void Simulation::note_wait(Robot& r, double t, RobotId blocker) {
  if (blocker != kNoRobot && late(robots_[blocker], t)) {
    if (r.late_wait_since == kNotSo) r.late_wait_since = t;
  } else if (r.late_wait_since != kNotSo) {
    noise_met_.late_wait_s += t - r.late_wait_since;
    r.late_wait_since = kNotSo;
  }
}

// The late robot, if any, that stands on the next node of `r`'s direct (empty-map) route: a
// robot the planner holds back for it waits because another is late. Waits further down a chain
// (behind a robot that waits for a late one) are not counted.
RobotId Simulation::late_blocker(Robot& r, double t) {
  if (!noise_.enabled() || r.goal == kNoNode || r.goal == r.at) return kNoRobot;
  if (r.hop_from != r.at || r.hop_goal != r.goal) {
    routing::SearchOptions so;
    so.permissions = &classes()[r.profile_class].permissions;
    const auto route = search_.shortest(r.at, r.goal, so);
    r.hop = route && route->nodes.size() > 1 ? route->nodes[1] : kNoNode;
    r.hop_from = r.at;
    r.hop_goal = r.goal;
  }
  if (r.hop == kNoNode || hold_count_[r.hop] == 0) return kNoRobot;
  const RobotId o = other_holder(r.hop, r);
  return o != kNoRobot && late(robots_[o], t) ? o : kNoRobot;
}

std::string Simulation::noise_header() const {
  if (!noise_.enabled()) return {};
  const NoiseConfig& n = cfg_.noise;
  return fmt::format(
      R"(,"noise":{{"delay_p":{},"delay_factor":{},"delay_pause_s":{},"speed_noise":{},)"
      R"("dwell_s":{},"dwell_random_s":{},"breakdown_rate":{},"repair_mean_s":{},)"
      R"("permanent_share":{}}})",
      n.delay_p, n.delay_factor, n.delay_pause_s, n.speed_noise, n.dwell_s, n.dwell_random_s,
      n.breakdown_rate, n.repair_mean_s, n.permanent_share);
}

void Simulation::plan_instance(double t) {
  for (Robot& r : robots_) {
    if (r.goal == kNoNode && !r.moving() && !r.immobile()) assign_task(r, t);
  }
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    const Robot& r = robots_[i];
    const auto id = static_cast<RobotId>(i);
    // The planner is told the plan's (nominal) times: a late robot is not announced.
    if (r.moving())
      coord_->update_on_edge(id, {r.edge, r.depart_t, r.nominal_arrive_t, m_.edge(r.edge).length});
    else
      coord_->update_at_node(id, r.at, t);
  }
  planning::Plan plan = coord_->plan(t);
  const double wall_us = coord_->last_plan_wall_us();
  plan_us_.push_back(wall_us);
  ++met_.plan_calls;
  if (trace_.enabled()) {
    std::string fields = coord_->trace_fields(plan);
    if (cfg_.trace_timing) fields += fmt::format(R"(,"wall_us":{})", std::llround(wall_us));
    trace_.plan(t, fields);
  }
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    robots_[i].path = std::move(plan.paths[i]);
    robots_[i].pos = 0;
  }
  met_.deadlocks_detected += static_cast<int>(plan.deadlocks.size());
  for (const auto& d : plan.deadlocks) live_->deadlock(t, d.robots);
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
  for (const ProfileClass& pc : classes()) {
    for (EdgeId e = 0; e < m_.edge_count(); ++e) edge_in_trace[e] |= pc.permissions.allows(e);
  }
  std::vector<NodeId> starts;
  for (const Robot& r : robots_) starts.push_back(r.at);
  trace_.header(m_, edge_in_trace, planner_->name(), cfg_.seed, cfg_.duration, cfg_.fleet, starts,
                noise_header());

  for (Robot& r : robots_) assign_task(r, 0.0);
  double last_plan = 0.0;
  if (noise_.enabled()) apply_noise_events(0.0);  // a failure at 0 strikes before anyone moves
  plan_instance(0.0);
  while (true) {
    const double next_arrival = arrivals_.empty() ? INFINITY : arrivals_.top().first;
    const double next_tick = any_idle_ ? last_plan + cfg_.replan_interval : INFINITY;
    const double t = std::min({next_arrival, next_tick, next_noise_event()});
    if (!(t <= cfg_.duration)) break;
    while (!arrivals_.empty() && arrivals_.top().first == t) {
      const RobotId id = arrivals_.top().second;
      arrivals_.pop();
      arrive(robots_[id], t);
    }
    if (noise_.enabled()) apply_noise_events(t);
    plan_instance(t);
    last_plan = t;
  }
  for (Robot& r : robots_) {
    clear_idle(r, cfg_.duration);
    note_wait(r, cfg_.duration, kNoRobot);
  }
  live_->finish(cfg_.duration, met_);

  met_.duration_s = cfg_.duration;
  metrics::compute_task_metrics(completed_, cfg_.duration, met_);
  met_.plan_us_p50 = metrics::percentile(plan_us_, 50);
  met_.plan_us_p95 = metrics::percentile(plan_us_, 95);
  met_.plan_us_max = plan_us_.empty() ? 0.0 : *std::max_element(plan_us_.begin(), plan_us_.end());
  met_.waiting_share = waiting_total_ / (cfg_.duration * static_cast<double>(robots_.size()));
  for (const Robot& r : robots_) met_.tasks_per_robot.push_back(r.tasks);
  nlohmann::ordered_json summary = metrics::summary_json(met_, cfg_.trace_timing);
  if (noise_.enabled()) summary["noise"] = noise_json(noise_met_);
  trace_.summary(summary.dump());

  SimulationResult res;
  res.metrics = met_;
  res.planner = std::string(planner_->name());
  res.robots = robots_.size();
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  res.noise = noise_met_;
  return res;
}

}  // namespace

SimulationResult run_simulation(const SimulationConfig& config) {
  if (!config.map) throw ConfigError("no map given");
  Simulation sim(config);
  return sim.run();
}

}  // namespace mrpp::sim
