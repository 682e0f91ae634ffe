// Priority lapses for a robot that cannot use it (priority_lapse_s,
// src/planning/deferral_priority_lapse.cpp). Worked by hand on a small ASCII map, and run with
// the option off to show the answer is the option's doing.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "mrpp/planning/deferral.hpp"
#include "support/resolver_scene.hpp"

namespace {

using namespace mrpp::test::scene_names;  // NOLINT(google-build-using-namespace)
using mrpp::planning::DeadlockKind;
using mrpp::planning::DeferralResolver;
using mrpp::planning::DeferralResult;
using mrpp::test::kHeadlandAndDeadEndRow;
using mrpp::test::ResolverScene;
using Texts = std::vector<std::string>;

/// The robots routed first (prioritised or deferred), by name.
Texts routed_first(const ResolverScene& s, const DeferralResult& r) {
  Texts out;
  for (const auto& [id, route] : r.paths) out.push_back(s.robot_name(id));
  return out;
}

// A at h1 (to h3) has stood still since 0 s, B at d5 (to d3) since 5 s; nobody stands on either's
// way, so at 70 s both are starved (idle >= stall_timeout_s, 60 s) and A, idle longest, is given
// priority. Neither moves (as if their ways were taken every time). Priority is one robot at a
// time and lasts until the task is done: without the lapse A still holds it at 130 s and B never
// gets its turn. With priority_lapse_s = 60, A has not moved for 60 s since it was given priority
// at 70 s: at 130 s it lapses, A may not have it again until 190 s, and B is given it.
DeferralResult after_a_minute(double lapse_s, ResolverScene& s) {
  s.add({.name = "A", .at = "h1", .goal = "h3", .idle_since = 0.0});
  s.add({.name = "B", .at = "d5", .goal = "d3", .idle_since = 5.0});
  DeferralParams p;
  p.priority_lapse_s = lapse_s;
  DeferralResolver resolver(p);
  const DeferralResult first = s.update(resolver, 70.0);
  EXPECT_EQ(first.prioritised.size(), 1u);
  EXPECT_EQ(routed_first(s, first), (Texts{"A"}));
  EXPECT_EQ(routed_first(s, s.update(resolver, 100.0)), (Texts{"A"}));  // 30 s: not yet
  return s.update(resolver, 130.0);
}

TEST(PriorityLapse, PassesToTheNextCandidateWhenItsRobotHasNotMoved) {
  ResolverScene s(kHeadlandAndDeadEndRow);
  const DeferralResult r = after_a_minute(60.0, s);
  ASSERT_EQ(r.prioritised.size(), 1u);
  EXPECT_EQ(s.robot_name(r.prioritised[0]), "B");
  EXPECT_EQ(routed_first(s, r), (Texts{"B"}));
  ASSERT_EQ(r.deadlocks.size(), 1u);
  EXPECT_EQ(r.deadlocks[0].kind, DeadlockKind::kStarved);
}

TEST(PriorityLapse, WithoutItTheFirstRobotKeepsPriority) {
  ResolverScene s(kHeadlandAndDeadEndRow);
  const DeferralResult r = after_a_minute(0.0, s);
  EXPECT_TRUE(r.prioritised.empty());
  EXPECT_EQ(routed_first(s, r), (Texts{"A"}));
}

// A robot that moves keeps its priority: A drove to h2 at 120 s, so at 130 s it has stood still
// for only 10 s.
TEST(PriorityLapse, ARobotThatMovesKeepsIt) {
  ResolverScene s(kHeadlandAndDeadEndRow);
  const RobotId a = s.add({.name = "A", .at = "h1", .goal = "h3", .idle_since = 0.0});
  s.add({.name = "B", .at = "d5", .goal = "d3", .idle_since = 5.0});
  DeferralParams p;
  p.priority_lapse_s = 60.0;
  DeferralResolver resolver(p);
  EXPECT_EQ(routed_first(s, s.update(resolver, 70.0)), (Texts{"A"}));
  s.place(a, "h2");
  s.robot(a).idle_since = 120.0;
  const DeferralResult r = s.update(resolver, 130.0);
  EXPECT_TRUE(r.prioritised.empty());
  EXPECT_EQ(routed_first(s, r), (Texts{"A"}));
}

}  // namespace
