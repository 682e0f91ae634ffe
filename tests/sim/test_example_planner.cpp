// The worked example of docs/planners.md, "Add a planner": a whole planner in one file, made
// available with one registration line. It is prioritised planning with the robots' ids as the
// fixed order (paper Alg. PrioritisedPlanner with the plainest heuristic) and at most
// `max_routed` robots given a route per instance; spatial deferral comes with BasePlanner.
// The conformance suite (test_conformance.cpp) runs it like every registered planner.

#include <gtest/gtest.h>

#include <memory>
#include <string_view>
#include <vector>

#include "mrpp/core/error.hpp"
#include "mrpp/planners/registry.hpp"
#include "mrpp/planning/base_planner.hpp"
#include "mrpp/planning/deferral.hpp"
#include "support/example_planner.hpp"

namespace {

namespace planning = mrpp::planning;

// Its settings: the defaults live here, once.
struct ExampleSettings {
  int max_routed = 0;  // robots given a route per instance; 0: all
  planning::DeferralParams deferral = planning::registry_deferral_defaults();
};

class ExamplePlanner final : public planning::BasePlanner {
 public:
  explicit ExamplePlanner(const ExampleSettings& s) : BasePlanner(s.deferral), s_(s) {}
  std::string_view name() const override { return "example-id-order"; }

 protected:
  void plan_core(const planning::PlanningContext& ctx, planning::Plan& plan) override {
    std::vector<mrpp::NodeId> reserved;  // every node of the routes given so far
    int routed = 0;
    for (const planning::RobotView& r : ctx.robots) {
      if (s_.max_routed > 0 && routed == s_.max_routed) break;
      if (!allow_routing(r)) continue;
      auto route = route_for_active(r, &held_by_others(r.id, reserved));
      if (!route) continue;  // waits where it is; what it holds blocks the others already
      reserved.insert(reserved.end(), route->nodes.begin(), route->nodes.end());
      plan.paths[r.id] = std::move(route->nodes);
      ++routed;
    }
  }

 private:
  ExampleSettings s_;
};

// Its registry entry: name, label, description, each parameter declared once.
planning::PlannerInfo example_planner_info() {
  using S = ExampleSettings;
  planning::ParamDeclarations<S> params;
  params
      .declare_int("max_routed", &S::max_routed,
                   "robots given a route per planning instance (0: all)", 0)
      .include(planning::deferral_declarations(), &S::deferral);
  return planning::declare_planner<S>(
      "example-id-order", "Example (id order)",
      "prioritised planning in robot id order (the docs' worked example; paper Alg. "
      "PrioritisedPlanner)",
      params, [](const S& s) -> std::unique_ptr<planning::Planner> {
        return std::make_unique<ExamplePlanner>(s);
      });
}

TEST(ExamplePlanner, IsRegisteredWithItsDeclaredParameters) {
  mrpp::test::register_example_planner();
  const auto& info = mrpp::planners::planner_info("example-id-order");
  EXPECT_EQ(info.label, "Example (id order)");
  ASSERT_FALSE(info.params.empty());
  EXPECT_EQ(info.params.front().name, "max_routed");
  EXPECT_EQ(mrpp::planners::make_planner("example-id-order", {{"max_routed", "2"}})->name(),
            "example-id-order");
  EXPECT_THROW(mrpp::planners::make_planner("example-id-order", {{"max_routed", "-1"}}),
               mrpp::ConfigError);
  EXPECT_THROW(mrpp::planners::register_planner(example_planner_info()), mrpp::ConfigError);
}

}  // namespace

void mrpp::test::register_example_planner() {
  static const bool once = [] {
    mrpp::planners::register_planner(example_planner_info());  // the one registration line
    return true;
  }();
  (void)once;
}
