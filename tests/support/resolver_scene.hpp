#pragma once
// A Scene (support/scene.hpp) driven through the deferral resolver directly: every robot is
// planned for its task, and its desired route is its empty-map shortest route, as BasePlanner
// gives it.

#include <span>
#include <string>
#include <vector>

#include "mrpp/planning/deferral.hpp"
#include "mrpp/routing/route_search.hpp"
#include "support/scene.hpp"

namespace mrpp::test {

class ResolverScene : public Scene {
 public:
  explicit ResolverScene(const std::string& picture) : Scene(picture), search_(map()) {}

  RobotId add(RobotSetup s) {
    s.planned = true;
    return Scene::add(s);
  }

  /// One planning instance at time t.
  planning::DeferralResult update(planning::DeferralResolver& resolver, double t) {
    holder_.assign(map().node_count(), kNoRobot);
    routes_.assign(robots().size(), {});
    for (const planning::RobotView& r : robots()) {
      holder_[r.at] = r.id;
      if (r.goal == kNoNode || r.goal == r.at) continue;
      routing::SearchOptions o;
      o.permissions = r.permissions;
      if (auto route = search_.shortest(r.at, r.goal, o)) routes_[r.id] = route->nodes;
    }
    const planning::DeferralResolver::DesiredRoute desired = [this](const planning::RobotView& r) {
      return std::span<const NodeId>(routes_[r.id]);
    };
    return resolver.update(ctx(t), holder_, search_, desired);
  }

  /// The deferrals as "robot->node" texts.
  std::vector<std::string> deferrals(const planning::DeferralResult& d) const {
    std::vector<std::string> out;
    for (auto [r, n] : d.deferrals) out.push_back(robot_name(r) + "->" + name(n));
    return out;
  }

 private:
  routing::RouteSearch search_;
  std::vector<RobotId> holder_;
  std::vector<std::vector<NodeId>> routes_;
};

/// A headland h1 h2 h3 with a dead-end row d1..d5 off h2: 5 m a column, 2 m a line (4 m a row
/// step). The map of the never-deeper and priority-lapse cases.
inline const char* const kHeadlandAndDeadEndRow = R"(
h1---h2---h3
     |
     d1
     |
     d2
     |
     d3
     |
     d4
     |
     d5
)";

}  // namespace mrpp::test
