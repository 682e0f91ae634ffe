// Admission control of the Corridor Planner (mrpp/planners/corridor_admission.hpp).

#include "mrpp/planners/corridor_admission.hpp"

#include <algorithm>

#include "mrpp/map/map.hpp"
#include "mrpp/planners/corridor_admission_order.hpp"
#include "mrpp/planners/corridor_step_deeper.hpp"

namespace mrpp::planners {

namespace {
constexpr char kByAge = 1, kInTheWay = 2;  // how a robot was admitted
constexpr int kMinByAge = 2;
constexpr std::size_t kHoldSearchNodes = 256;  // nodes searched for a wide place to wait at
bool has_task(const planning::RobotView& r) {
  return r.goal != kNoNode && r.goal != r.at;
}
}  // namespace

void CorridorAdmission::update(const planning::PlanningContext& ctx, int cap, const Way& way,
                               double age_limit_s, bool count_in_way, bool hold_out,
                               bool step_deeper) {
  const std::size_t n = ctx.robots.size();
  learn_map(*ctx.map);
  admitted_.resize(n, 0);
  task_.resize(n, 0.0);
  held_.assign(n, 0);
  on_way_.resize(ctx.map->node_count(), 0);
  count_ = 0;
  int by_age = 0;  // admitted in age order (kByAge)
  for (const planning::RobotView& r : ctx.robots) {
    char& a = admitted_[r.id];
    if (!has_task(r)) {
      a = 0;
      continue;
    }
    // Admitted for an earlier task, or not metered at all.
    if (a && task_[r.id] != r.task_start_time) a = 0;
    // Admitted for being in the way: only while it still is (decided again below).
    if (a == kInTheWay && !r.moving()) a = 0;
    if (cap < 0) a = kByAge;
    if (a) {
      task_[r.id] = r.task_start_time;
      frontier_.push_back(r.id);
      ++count_;
      if (a == kByAge) ++by_age;
    }
  }
  // Closure: whoever holds a node on an admitted robot's way is admitted too (it must move).
  const auto mark = [&](RobotId id) {
    const std::span<const NodeId> w = way(ctx.robots[id]);
    for (std::size_t k = 1; k < w.size(); ++k) {
      if (!on_way_[w[k]]) marked_.push_back(w[k]);
      on_way_[w[k]] = 1;
    }
  };
  const auto in_the_way = [&](const planning::RobotView& r) {
    return on_way_[r.at] || (r.leaving != kNoNode && on_way_[r.leaving]);
  };
  const auto admit = [&](const planning::RobotView& r, char how) {
    admitted_[r.id] = how;
    if (how == kByAge) ++by_age;
    task_[r.id] = r.task_start_time;
    frontier_.push_back(r.id);
    ++count_;
  };
  std::vector<RobotId> waiting;  // oldest task first
  for (const planning::RobotView& r : ctx.robots)
    if (has_task(r) && !admitted_[r.id]) waiting.push_back(r.id);
  std::stable_sort(waiting.begin(), waiting.end(), [&](RobotId a, RobotId b) {
    return ctx.robots[a].task_start_time < ctx.robots[b].task_start_time;
  });
  // Who stands (or arrives) where: robots the next admission would have to bring along.
  at_node_.assign(ctx.map->node_count(), kNoRobot);
  for (const planning::RobotView& r : ctx.robots) {
    at_node_[r.at] = r.id;
    if (r.leaving != kNoNode) at_node_[r.leaving] = r.id;
  }
  for (;;) {
    while (!frontier_.empty()) {
      const RobotId id = frontier_.back();
      frontier_.pop_back();
      mark(id);
      // Held robots standing on the new marks.
      for (RobotId w : waiting) {
        const planning::RobotView& h = ctx.robots[w];
        if (admitted_[w] || !in_the_way(h)) continue;
        // It may step deeper into its row, ahead of the admitted robots going in, instead.
        if (step_deeper &&
            step_deeper_target(h.at, places_.deeper_nodes(), at_node_, on_way_) != kNoNode)
          continue;
        admit(h, kInTheWay);
      }
    }
    // With count_in_way the cap bounds every robot pursuing a task (the fleet in the corridor
    // system), those admitted for standing in the way too; at least kMinByAge are admitted by
    // the order below all the same, so the oldest tasks never starve behind robots in the way.
    // Without it only those admitted by the order count.
    const int counted = count_in_way ? static_cast<int>(count_) : by_age;
    if (counted >= cap && (!count_in_way || by_age >= std::min(cap, kMinByAge))) break;
    // The oldest that can go alone, unless one has waited too long (corridor_admission_order.hpp).
    const std::size_t next = next_to_admit(ctx, waiting, admitted_, at_node_, way, age_limit_s);
    if (next == waiting.size()) break;
    admit(ctx.robots[waiting[next]], kByAge);
  }
  for (RobotId w : waiting) held_[w] = !admitted_[w];
  place_held(ctx, hold_out, step_deeper);
  way_mark_.assign(on_way_.begin(), on_way_.end());
  for (NodeId v : marked_) on_way_[v] = 0;
  marked_.clear();
}

void CorridorAdmission::learn_map(const map::Map& m) {
  if (dead_for_ == &m) return;
  // Dead-end rows: each node's next node towards the dead end.
  dead_for_ = &m;
  places_ = HoldPlaces(m);
}

void CorridorAdmission::place_held(const planning::PlanningContext& ctx, bool hold_out,
                                   bool step_deeper) {
  const map::Map& m = *ctx.map;
  learn_map(m);
  at_node_.assign(m.node_count(), kNoRobot);
  for (const planning::RobotView& r : ctx.robots) {
    at_node_[r.at] = r.id;
    if (r.leaving != kNoNode) at_node_[r.leaving] = r.id;
  }
  hold_at_.assign(ctx.robots.size(), kNoNode);
  park_.resize(ctx.robots.size(), kNoNode);
  const auto free = [&](NodeId w) { return at_node_[w] == kNoRobot && !on_way_[w]; };
  for (const planning::RobotView& r : ctx.robots) {
    NodeId& p = park_[r.id];
    if (!hold_out || !held_[r.id] || p == r.at) p = kNoNode;
    // On its way to a wide place: keep it while the place stays free and off the ways.
    if (p != kNoNode && (on_way_[p] || (at_node_[p] != kNoRobot && at_node_[p] != r.id)))
      p = kNoNode;
    if (p == kNoNode && hold_out && held_[r.id] && !r.moving() && places_.in_dead_end(r.at))
      p = places_.nearest(r.at, free, kHoldSearchNodes);
    if (p != kNoNode) {
      hold_at_[r.id] = p;
      at_node_[p] = r.id;  // one robot per place
    }
  }
  for (const planning::RobotView& r : ctx.robots) {
    if (!held_[r.id] || hold_at_[r.id] != kNoNode) continue;
    if (step_deeper && (on_way_[r.at] || (r.moving() && on_way_[r.leaving]))) {
      const NodeId t = step_deeper_target(r.at, places_.deeper_nodes(), at_node_, on_way_);
      if (t != kNoNode) {
        hold_at_[r.id] = t;
        at_node_[t] = r.id;
      }
      continue;
    }
    if (r.moving()) continue;
    NodeId v = r.at;
    for (NodeId next = places_.deeper(v); next != kNoNode; next = places_.deeper(v)) {
      if (at_node_[next] != kNoRobot || on_way_[next]) break;
      v = next;
    }
    if (v != r.at) hold_at_[r.id] = v;
  }
}

int CorridorAdmission::derived_cap(const map::Map& m) {
  // Dead-end rows are where extra robots only add waiting (a robot in a row blocks every robot
  // going deeper). One robot pursuing a task per row, counting those admitted for standing in
  // the way (docs/results.md, Corridor Planner, dead-end farms: 0.8 and 1.0 per row measured;
  // before the cap counted them, 0.6 per row of those admitted by age alone). Maps without dead
  // ends are not metered.
  int dead_ends = 0;
  for (const map::Corridor& k : m.corridors())
    if (k.dead_end_row()) ++dead_ends;
  // Metered only where dead-end rows hold most of the map (not, say, the odd spur off a farm
  // of open rows: there a small cap starves the open rows).
  std::size_t in_dead_ends = 0;
  for (const map::Corridor& k : m.corridors())
    if (k.dead_end_row()) in_dead_ends += k.nodes.size();
  if (dead_ends == 0 || 2 * in_dead_ends < m.node_count()) return -1;
  return std::max(2, dead_ends);
}

}  // namespace mrpp::planners
