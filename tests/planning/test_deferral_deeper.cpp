// Where "never deeper" gives way (src/planning/deferral_deeper.cpp): with defer_never_deeper on,
// a deeper side node may still be taken when it is nearer than any other by more than
// `deeper_penalty_m`. Worked by hand on a small ASCII map; each case also run with the option
// off, to show the answer is the option's doing.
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

DeferralParams never_deeper(double penalty_m) {
  DeferralParams p;
  p.never_deeper = true;
  p.deeper_penalty_m = penalty_m;
  return p;
}

// X at d3 wants out (to h1); Y at d2 wants in (to d4): a wait-for cycle after 5 s. X's only side
// node is d5, deeper in its own row, 8 m away (d4 is Y's goal). Y's nearest is h3: d1 and h2 are
// on X's way and h1 is X's goal, so d2 -> d1 -> h2 -> h3, 4 + 4 + 5 = 13 m. Never deeper sends Y
// out to h3; with a penalty of 4 m X's deeper move counts 8 + 4 = 12 m < 13 m and X goes to d5;
// with 6 m it counts 14 m and Y goes again.
DeferralResult cycle(double penalty_m, ResolverScene& s) {
  s.add({.name = "X", .at = "d3", .goal = "h1"});
  s.add({.name = "Y", .at = "d2", .goal = "d4"});
  DeferralResolver resolver(never_deeper(penalty_m));
  return s.update(resolver, 10.0);
}

TEST(DeferralDeeper, ANearDeeperNodeIsTakenPastThePenalty) {
  ResolverScene s(kHeadlandAndDeadEndRow);
  const DeferralResult r = cycle(4.0, s);
  ASSERT_EQ(r.deadlocks.size(), 1u);
  EXPECT_EQ(r.deadlocks[0].kind, DeadlockKind::kCycle);
  EXPECT_EQ(s.deferrals(r), (Texts{"X->d5"}));
}

TEST(DeferralDeeper, WithoutThePenaltyNeverDeeperSendsTheOtherOut) {
  ResolverScene s(kHeadlandAndDeadEndRow);
  EXPECT_EQ(s.deferrals(cycle(0.0, s)), (Texts{"Y->h3"}));
}

TEST(DeferralDeeper, ADeeperNodeNotNearEnoughIsNotTaken) {
  ResolverScene s(kHeadlandAndDeadEndRow);
  EXPECT_EQ(s.deferrals(cycle(6.0, s)), (Texts{"Y->h3"}));
}

// Never deeper off: the penalty changes nothing, the nearest side node wins (X -> d5).
TEST(DeferralDeeper, ThePenaltyAppliesOnlyWithNeverDeeper) {
  ResolverScene s(kHeadlandAndDeadEndRow);
  s.add({.name = "X", .at = "d3", .goal = "h1"});
  s.add({.name = "Y", .at = "d2", .goal = "d4"});
  DeferralParams p;
  p.deeper_penalty_m = 100.0;
  DeferralResolver resolver(p);
  EXPECT_EQ(s.deferrals(s.update(resolver, 10.0)), (Texts{"X->d5"}));
}

}  // namespace
