#pragma once
// A Scene (support/scene.hpp) for the Corridor Planner's admission tests: robots "robot0",
// "robot1", ... standing with a task, each one's way the fewest-hops path to its goal.

#include <span>
#include <string>
#include <vector>

#include "mrpp/planners/corridor_admission.hpp"
#include "support/graph_paths.hpp"
#include "support/scene.hpp"

namespace mrpp::test {

class AdmissionScene : public Scene {
 public:
  using Scene::Scene;

  /// A robot standing at `at` with a task to `goal` given at `since`.
  RobotId add(const std::string& at, const std::string& goal, double since) {
    ways_.emplace_back();
    return Scene::add({.name = "robot" + std::to_string(robots().size()),
                       .at = at,
                       .goal = goal,
                       .task_start = since});
  }
  /// Each robot's way, kept here so the spans stay valid while the admission runs.
  planners::CorridorAdmission::Way way() {
    return [this](const planning::RobotView& r) {
      ways_[r.id] = bfs_path(map(), r.at, r.goal);
      return std::span<const NodeId>(ways_[r.id]);
    };
  }

 private:
  std::vector<std::vector<NodeId>> ways_;
};

}  // namespace mrpp::test
