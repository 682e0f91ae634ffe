#include "mrpp/sim/coordinator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "mrpp/core/error.hpp"
#include "mrpp/planners/registry.hpp"
#include "mrpp/routing/connectivity.hpp"
#include "sim/trace_writer.hpp"

namespace mrpp::sim {

namespace {

// Appends `item` to a JSON list under construction, with a comma before all but the first.
// (Not `s += (i ? "," : "") + item`: GCC 12 warns falsely about that with -Wrestrict.)
void append_item(std::string& s, std::size_t index, const std::string& item) {
  if (index) s += ',';
  s += item;
}

}  // namespace

Coordinator::Coordinator(std::shared_ptr<const map::Map> map, std::vector<RobotSpec> fleet,
                         std::string_view planner, const std::map<std::string, std::string>& params)
    : map_(std::move(map)), fleet_(std::move(fleet)), search_(*map_) {
  const map::Map& m = *map_;
  if (fleet_.empty()) throw ConfigError("the fleet has no robots");
  if (fleet_.size() > m.node_count())
    throw ConfigError(fmt::format("{} robots do not fit map '{}' with {} nodes", fleet_.size(),
                                  m.name(), m.node_count()));
  planner_ = planners::make_planner(planner, params);

  class_of_.resize(fleet_.size());
  for (std::size_t i = 0; i < fleet_.size(); ++i) {
    const RobotSpec& spec = fleet_[i];
    if (!(spec.profile.speed > 0.0) || !std::isfinite(spec.profile.speed))
      throw ConfigError(fmt::format("robot '{}': speed must be positive", spec.name));
    for (std::size_t j = 0; j < i; ++j) {
      if (fleet_[j].name == spec.name)
        throw ConfigError(fmt::format("two robots are named '{}'", spec.name));
    }
    std::size_t cls = classes_.size();
    for (std::size_t j = 0; j < i; ++j) {
      const auto& p = fleet_[j].profile;
      if (p.width == spec.profile.width && p.type == spec.profile.type &&
          p.attributes == spec.profile.attributes) {
        cls = class_of_[j];
        break;
      }
    }
    if (cls == classes_.size()) {
      ProfileClass pc{routing::EdgePermissions(m, spec.profile), {}};
      if (pc.permissions.allowed_count() == 0)
        throw ConfigError(fmt::format("robot '{}' (type '{}', width {} m) fits no edge of map '{}'",
                                      spec.name, spec.profile.type, spec.profile.width, m.name()));
      pc.component = routing::strongly_connected_components(m, &pc.permissions);
      classes_.push_back(std::move(pc));
    }
    class_of_[i] = cls;
  }

  robots_.resize(fleet_.size());
  last_traced_.resize(fleet_.size());
  holder_.assign(m.node_count(), kNoRobot);
  for (std::size_t i = 0; i < fleet_.size(); ++i) {
    const RobotSpec& spec = fleet_[i];
    if (spec.start.empty()) continue;
    auto id = m.find_node(spec.start);
    if (!id)
      throw UnknownNameError(fmt::format("robot '{}': start node '{}' is not on map '{}'",
                                         spec.name, spec.start, m.name()));
    if (holder_[*id] != kNoRobot)
      throw ConfigError(fmt::format("robots share start node '{}'", spec.start));
    holder_[*id] = static_cast<RobotId>(i);
    robots_[i].at = *id;
  }
  std::fill(holder_.begin(), holder_.end(), kNoRobot);
}

std::string Coordinator::node_name(NodeId n) const {
  return map_->node(n).name;
}

RobotId Coordinator::robot_id(std::string_view name) const {
  for (std::size_t i = 0; i < fleet_.size(); ++i) {
    if (fleet_[i].name == name) return static_cast<RobotId>(i);
  }
  std::string known;
  for (std::size_t i = 0; i < fleet_.size() && i < 8; ++i)
    known += fmt::format("{}{}", i ? ", " : "", fleet_[i].name);
  if (fleet_.size() > 8) known += ", ...";
  throw UnknownNameError(fmt::format("no robot named '{}' (robots: {})", name, known));
}

void Coordinator::check_robot(RobotId r) const {
  if (r >= fleet_.size())
    throw UnknownNameError(
        fmt::format("no robot number {} (the fleet has {} robots)", r, fleet_.size()));
}

void Coordinator::check_time(double time, const char* what) const {
  if (!std::isfinite(time) || time < 0.0)
    throw ConfigError(
        fmt::format("{} must be a non-negative number of seconds, got {}", what, time));
}

const RobotState& Coordinator::state(RobotId r) const {
  check_robot(r);
  return robots_[r];
}

const ProfileClass& Coordinator::profile_class(RobotId r) const {
  check_robot(r);
  return classes_[class_of_[r]];
}

std::size_t Coordinator::class_index(RobotId r) const {
  check_robot(r);
  return class_of_[r];
}

const routing::EdgePermissions& Coordinator::permissions(RobotId r) const {
  return profile_class(r).permissions;
}

void Coordinator::update_at_node(RobotId r, NodeId node, double time) {
  check_robot(r);
  check_time(time, "time");
  if (node >= map_->node_count())
    throw UnknownNameError(fmt::format("robot '{}': no node number {} on map '{}'", fleet_[r].name,
                                       node, map_->name()));
  RobotState& s = robots_[r];
  // Standing on at the same node keeps the waiting clock; arriving anywhere restarts it.
  if (s.moving() || s.at != node) s.idle_since = s.pending_idle = std::nullopt;
  s.at = node;
  s.leaving = kNoNode;
  s.progress = {};
}

void Coordinator::update_on_edge(RobotId r, const EdgeProgress& p) {
  check_robot(r);
  const map::Map& m = *map_;
  const std::string& name = fleet_[r].name;
  if (p.edge >= m.edge_count())
    throw UnknownNameError(
        fmt::format("robot '{}': no edge number {} on map '{}'", name, p.edge, m.name()));
  const map::Edge& e = m.edge(p.edge);
  if (!permissions(r).allows(p.edge))
    throw ConfigError(fmt::format(
        "robot '{}' (type '{}', width {} m) may not use edge '{}' -> '{}'", name,
        fleet_[r].profile.type, fleet_[r].profile.width, node_name(e.from), node_name(e.to)));
  check_time(p.since, "time");
  if (!std::isfinite(p.arrival) || p.arrival < p.since)
    throw ConfigError(fmt::format("robot '{}': the arrival time {} is before the report time {}",
                                  name, p.arrival, p.since));
  if (!std::isfinite(p.metres_left) || p.metres_left < 0.0)
    throw ConfigError(
        fmt::format("robot '{}': remaining length must be a non-negative number "
                    "of metres, got {}",
                    name, p.metres_left));
  RobotState& s = robots_[r];
  s.at = e.to;
  s.leaving = e.from;
  s.progress = p;
  s.idle_since = s.pending_idle = std::nullopt;
}

void Coordinator::update_on_edge(RobotId r, EdgeId e, double time,
                                 std::optional<double> remaining_time,
                                 std::optional<double> remaining_length) {
  check_robot(r);
  if (e >= map_->edge_count()) {
    update_on_edge(r, EdgeProgress{e, time, time, 0.0});  // throws, naming the robot
    return;
  }
  const map::Edge& edge = map_->edge(e);
  const double full_time = routing::traversal_time(edge, fleet_[r].profile.speed);
  for (const auto& [value, what] : {std::pair{remaining_time, "remaining time"},
                                    std::pair{remaining_length, "remaining length"}}) {
    if (value && !(std::isfinite(*value) && *value >= 0.0))
      throw ConfigError(fmt::format("robot '{}': {} must be a non-negative number, got {}",
                                    fleet_[r].name, what, *value));
  }
  EdgeProgress p{e, time, 0.0, 0.0};
  if (!remaining_time && !remaining_length) {
    // Just left: as the simulator's executor times a departure.
    p.arrival = time + full_time;
    p.metres_left = edge.length;
  } else if (remaining_time && remaining_length) {
    p.arrival = time + *remaining_time;
    p.metres_left = *remaining_length;
  } else if (remaining_time) {
    p.arrival = time + *remaining_time;
    p.metres_left =
        full_time > 0.0 ? edge.length * std::min(1.0, *remaining_time / full_time) : 0.0;
  } else {
    p.metres_left = *remaining_length;
    p.arrival = time + (edge.length > 0.0 ? full_time * *remaining_length / edge.length : 0.0);
  }
  update_on_edge(r, p);
}

void Coordinator::set_goal(RobotId r, NodeId goal, double time) {
  check_robot(r);
  check_time(time, "time");
  const std::string& name = fleet_[r].name;
  if (goal >= map_->node_count())
    throw UnknownNameError(
        fmt::format("robot '{}': no node number {} on map '{}'", name, goal, map_->name()));
  RobotState& s = robots_[r];
  if (!s.positioned())
    throw ConfigError(
        fmt::format("robot '{}' has no position yet: report where it is first", name));
  if (goal == s.at)
    throw ConfigError(fmt::format("robot '{}' is already at goal '{}'", name, node_name(goal)));
  routing::SearchOptions so;
  so.permissions = &permissions(r);
  const auto route = search_.shortest(s.at, goal, so);
  if (!route)
    throw ConfigError(fmt::format("robot '{}' cannot reach goal '{}' from '{}'", name,
                                  node_name(goal), node_name(s.at)));
  s.goal = goal;
  s.optimal_length = route->length;
  s.task_start_time = time;
  s.planned_for_task = false;
  s.idle_since = s.pending_idle = std::nullopt;
}

void Coordinator::clear_goal(RobotId r) {
  check_robot(r);
  RobotState& s = robots_[r];
  s.goal = kNoNode;
  s.optimal_length = 0.0;
  s.planned_for_task = false;
  s.idle_since = s.pending_idle = std::nullopt;
}

void Coordinator::check_positions() {
  const bool shared_nodes_allowed = planner_->allows_collisions();
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    const RobotState& s = robots_[i];
    if (!s.positioned())
      throw ConfigError(
          fmt::format("robot '{}' has no position yet: report where it is first", fleet_[i].name));
    if (shared_nodes_allowed) continue;
    for (NodeId n : {s.at, s.leaving}) {
      if (n == kNoNode) continue;
      if (holder_[n] != kNoRobot) {
        const std::string& other = fleet_[holder_[n]].name;
        for (const RobotState& c : robots_) {
          for (NodeId k : {c.at, c.leaving}) {
            if (k != kNoNode) holder_[k] = kNoRobot;
          }
        }
        throw ConfigError(fmt::format("robots '{}' and '{}' both hold node '{}'", other,
                                      fleet_[i].name, node_name(n)));
      }
      holder_[n] = static_cast<RobotId>(i);
    }
  }
  if (shared_nodes_allowed) return;
  for (const RobotState& s : robots_) {
    holder_[s.at] = kNoRobot;
    if (s.leaving != kNoNode) holder_[s.leaving] = kNoRobot;
  }
}

planning::Plan Coordinator::plan(double t) {
  check_time(t, "planning time");
  if (t < last_plan_time_)
    throw ConfigError(fmt::format("planning time {} is before the previous planning time {}", t,
                                  last_plan_time_));
  check_positions();
  const map::Map& m = *map_;
  views_.resize(robots_.size());
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    RobotState& s = robots_[i];
    // A robot still at the node where it stood through the previous instance has waited since.
    if (s.pending_idle && !s.idle_since && !s.moving()) s.idle_since = s.pending_idle;
    planning::RobotView& v = views_[i];
    v.id = static_cast<RobotId>(i);
    v.name = &fleet_[i].name;
    v.profile = &fleet_[i].profile;
    v.permissions = &classes_[class_of_[i]].permissions;
    v.at = s.at;
    v.leaving = s.leaving;
    if (s.moving()) {
      const EdgeProgress& p = s.progress;
      const double frac = (p.arrival - t) / std::max(1e-12, p.arrival - p.since);
      v.remaining_time = std::max(0.0, p.arrival - t);
      v.remaining_length = std::max(0.0, frac * p.metres_left);
    } else {
      v.remaining_time = v.remaining_length = 0.0;
    }
    v.goal = s.goal;
    v.task_start_time = s.task_start_time;
    v.optimal_length = s.optimal_length;
    v.planned_for_task = s.planned_for_task;
    v.idle_since = s.idle_since ? *s.idle_since : t;
  }
  planning::PlanningContext ctx{&m, t, views_};
  const auto t0 = std::chrono::steady_clock::now();
  planning::Plan plan = planner_->plan(ctx);
  last_wall_us_ =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  last_plan_time_ = t;

  // A planner that breaks its contract is a bug, not bad input.
  if (plan.paths.size() != robots_.size())
    throw std::logic_error(fmt::format("planner '{}' returned {} paths for {} robots",
                                       planner_->name(), plan.paths.size(), robots_.size()));
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    RobotState& s = robots_[i];
    std::vector<NodeId>& p = plan.paths[i];
    if (p.size() < 2) p.clear();
    if (!p.empty() && p.front() != s.at)
      throw std::logic_error(
          fmt::format("planner '{}' gave robot '{}' a path that starts at '{}', "
                      "not at '{}'",
                      planner_->name(), fleet_[i].name, node_name(p.front()), node_name(s.at)));
    for (std::size_t k = 1; k < p.size(); ++k) {
      auto e = m.find_edge(p[k - 1], p[k]);
      if (!e || !classes_[class_of_[i]].permissions.allows(*e))
        throw std::logic_error(fmt::format("planner '{}' gave robot '{}' the non-edge {} -> {}",
                                           planner_->name(), fleet_[i].name, node_name(p[k - 1]),
                                           node_name(p[k])));
    }
    if (!p.empty()) s.planned_for_task = true;
    // Whoever stands with an unreached goal and is still there at the next instance has waited
    // since this one (a released path it did not take, blocked by its executor, counts too).
    if (!s.moving() && s.has_unreached_goal() && !s.pending_idle) s.pending_idle = t;
  }
  return plan;
}

std::string Coordinator::trace_fields(const planning::Plan& plan) {
  using detail::json_string;
  auto robot = [&](RobotId r) { return json_string(fleet_.at(r).name); };
  auto node = [&](NodeId n) { return json_string(map_->node(n).name); };
  std::string s;
  if (!plan.critical.empty()) {
    s += R"(,"critical":[)";
    for (std::size_t i = 0; i < plan.critical.size(); ++i)
      append_item(s, i, node(plan.critical[i]));
    s += "]";
  }
  // Only the robots whose fragment changed since the last plan event: the viewer carries the
  // others over. This keeps hour-long traces small.
  std::string frag;
  for (std::size_t r = 0; r < robots_.size() && r < plan.paths.size(); ++r) {
    const std::vector<NodeId>& p = plan.paths[r];
    if (p == last_traced_[r]) continue;
    last_traced_[r] = p;
    append_item(frag, frag.empty() ? 0 : 1, robot(static_cast<RobotId>(r)));
    frag += ":[";
    for (std::size_t i = 0; i < p.size(); ++i) append_item(frag, i, node(p[i]));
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
      s += fmt::format(R"({}{{"kind":{},"resolution":{},{}"robots":[)", i ? "," : "",
                       json_string(planning::to_string(d.kind)),
                       json_string(planning::to_string(d.resolution)),
                       d.no_side_node ? R"("no_side_node":true,)" : "");
      for (std::size_t j = 0; j < d.robots.size(); ++j) append_item(s, j, robot(d.robots[j]));
      s += "]}";
    }
    s += "]";
  }
  if (!plan.deferrals.empty()) {
    s += R"(,"deferrals":{)";
    for (std::size_t i = 0; i < plan.deferrals.size(); ++i)
      s += fmt::format("{}{}:{}", i ? "," : "", robot(plan.deferrals[i].first),
                       node(plan.deferrals[i].second));
    s += "}";
  }
  if (!plan.prioritised.empty()) {
    s += R"(,"prioritised":[)";
    for (std::size_t i = 0; i < plan.prioritised.size(); ++i)
      append_item(s, i, robot(plan.prioritised[i]));
    s += "]";
  }
  append_grants(s, "grants", plan.grants, last_grants_);
  append_grants(s, "queues", plan.queues, last_queues_);
  return s;
}

// Grants and queues (planners that hold resources between instances): the full list, written
// only when it changed since the last plan event, like fragments.
void Coordinator::append_grants(std::string& s, const char* field,
                                const std::vector<planning::Plan::Grant>& list,
                                std::string& last) const {
  std::string items;
  for (std::size_t i = 0; i < list.size(); ++i) {
    std::string robots;
    for (std::size_t j = 0; j < list[i].robots.size(); ++j)
      append_item(robots, j, detail::json_string(fleet_.at(list[i].robots[j]).name));
    append_item(items, i,
                fmt::format(R"({{"corridor":{},"direction":{},"robots":[{}]}})",
                            detail::json_string(list[i].resource), list[i].direction, robots));
  }
  if (items == last) return;
  last = items;
  s += fmt::format(R"(,"{}":[{}])", field, items);
}

}  // namespace mrpp::sim
