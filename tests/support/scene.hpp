#pragma once
// A planning instance built by hand for tests: a map (drawn in ASCII, support/ascii_map.hpp, or
// built), robots on it, and the storage their RobotViews point into (names and profiles live in
// deques so the views' pointers stay valid as robots are added). Planner and resolver tests
// derive from Scene to add what only they need.

#include <algorithm>
#include <deque>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "mrpp/map/map.hpp"
#include "mrpp/planning/deferral.hpp"
#include "mrpp/planning/planner.hpp"
#include "mrpp/routing/permissions.hpp"
#include "support/ascii_map.hpp"

namespace mrpp::test {

/// The names planning tests use, brought in at once with `using namespace
/// mrpp::test::scene_names;`.
namespace scene_names {
using mrpp::kNoNode;
using mrpp::kNoRobot;
using mrpp::NodeId;
using mrpp::RobotId;
using mrpp::map::Map;
using mrpp::planning::DeferralParams;
using mrpp::planning::Plan;
using mrpp::planning::PlanningContext;
using mrpp::planning::RobotView;
using Names = std::vector<std::string>;
}  // namespace scene_names

/// One robot of a Scene. The first five fields keep the order of the corridor tests'
/// positional form {name, at, goal, leaving, task_start}; designated initializers name any.
struct RobotSetup {
  std::string name{}, at{}, goal{};  ///< goal "": none (parked)
  std::string leaving{};             ///< "": at rest on `at`; else on the edge leaving -> at
  double task_start = 0.0;
  std::optional<double> speed{};  ///< unset: RobotProfile's default
  double remaining_length = 0.0, remaining_time = 0.0;
  bool planned = false;
  double idle_since = 0.0;
};

class Scene {
 public:
  using Names = std::vector<std::string>;

  explicit Scene(const std::string& picture, const AsciiMapOptions& o = {})
      : Scene(ascii_map("test scene", picture, o)) {}
  explicit Scene(map::Map m) : map_(std::move(m)), perms_(routing::EdgePermissions::all(map_)) {}
  // The views point into this object.
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  RobotId add(const RobotSetup& s) {
    names_.push_back(s.name);
    profiles_.push_back({});
    if (s.speed) profiles_.back().speed = *s.speed;
    planning::RobotView v;
    v.id = static_cast<RobotId>(robots_.size());
    v.name = &names_.back();
    v.profile = &profiles_.back();
    v.permissions = &perms_;
    v.at = id(s.at);
    v.leaving = s.leaving.empty() ? kNoNode : id(s.leaving);
    v.remaining_length = s.remaining_length;
    v.remaining_time = s.remaining_time;
    v.goal = s.goal.empty() ? kNoNode : id(s.goal);
    v.planned_for_task = s.planned;
    v.idle_since = s.idle_since;
    v.task_start_time = s.task_start;
    robots_.push_back(v);
    return v.id;
  }
  /// Moves a robot (between instances, as the simulator would).
  void place(RobotId r, const std::string& at, const std::string& leaving = "") {
    robots_[r].at = id(at);
    robots_[r].leaving = leaving.empty() ? kNoNode : id(leaving);
    robots_[r].planned_for_task = true;
  }

  planning::RobotView& robot(RobotId r) { return robots_[r]; }
  const std::vector<planning::RobotView>& robots() const { return robots_; }
  const std::string& robot_name(RobotId r) const { return names_[r]; }
  planning::PlanningContext ctx(double t = 0.0) const { return {&map_, t, robots_}; }
  const map::Map& map() const { return map_; }

  NodeId id(const std::string& n) const { return map_.node_id(n); }
  /// A node's name; "-" for none.
  std::string name(NodeId n) const { return n == kNoNode ? "-" : map_.node(n).name; }
  Names names(const std::vector<NodeId>& nodes) const {
    Names out;
    for (NodeId n : nodes) out.push_back(map_.node(n).name);
    return out;
  }
  /// Node names sorted by name (for sets such as the critical points).
  Names sorted(const std::vector<NodeId>& nodes) const {
    Names out = names(nodes);
    std::sort(out.begin(), out.end());
    return out;
  }

 private:
  map::Map map_;
  routing::EdgePermissions perms_;
  std::deque<std::string> names_;
  std::deque<routing::RobotProfile> profiles_;
  std::vector<planning::RobotView> robots_;
};

}  // namespace mrpp::test
