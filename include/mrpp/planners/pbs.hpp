#pragma once
// PBS Planner (paper Section III-D, Algorithm PBSPlanner FindRoutes, after Ma, Harabor, Stuckey,
// Li and Koenig 2019, "Searching with Consistent Prioritization for Multi-Agent Path Finding").
// At every planning instance all new and active robots start without priorities. A candidate is a
// rule set: pairwise rules "a before b". Robots are routed in a topological order of the rules
// (ties by name; inactive robots last: they do not route, but the nodes they hold block everyone,
// the paper's prio = +inf), each on its filtered map: its permissible sub-graph minus the nodes
// other robots hold and every node of the routes of its ancestors under the rules (the paper's
// GetAgentsToConsider: the robots it must come after, transitively, as in Ma et al.'s partial
// order). Two routes sharing a node are a conflict; the first conflict (a, b) branches into
// r + {a before b} and r + {b before a} (GetRulesets), rule sets already queued or tested are
// dropped (FilterUntested), and the queue is explored first-in first-out until a candidate has no
// conflict and no fail (a robot allowed to route that got no route), or `max_attempts` rule sets
// have been tested.
//
// Departures from the paper (docs/planners.md, section PBS, gives the reasons):
//  - Result: the paper leaves the routes of the last rule set tested. Here the best candidate is
//    kept (fewest conflicting pairs, then fewest fails, then the earliest tested), and the plan is
//    made safe: robots are taken in that candidate's order and one whose route shares a node with
//    the route of a robot ranked above it that keeps its route waits (empty path). No two
//    handed-out routes share a node, and none enters a node another robot holds.
//  - Stop: "no fail" is read as "no fail that some rule set could avoid". A robot with no route
//    on the map filtered by held nodes alone (the root candidate) has none under any rule set, so
//    the search also stops at zero conflicts with only those fails. Under the best-candidate rule
//    this returns exactly what running on to max_attempts would.
//  - Only the robots a new rule affects (its lower robot and that robot's descendants) are routed
//    again; every other route is copied from the parent candidate. Routing is deterministic and a
//    route depends only on the held nodes and the ancestors' routes, so this is the paper's
//    "replan everyone" with the same result, faster.
//  - The paper's text calls the search depth-first; its algorithm pops the first candidate and
//    appends new ones, i.e. first-in first-out (breadth-first). This follows the algorithm by
//    default; `search=lifo` gives the depth-first reading (the {a before b} child first).
//  - Space-only, as the algorithm's OccupiedNodes and the rest of the framework: a route blocks all
//    its nodes for its whole duration (the paper's Table I says space-time; Ma et al. plan in
//    space-time).
//  - The first conflict (the paper does not say which): the pair whose higher-ranked robot comes
//    earliest in the candidate's order, then the lower one earliest.
//  - Spatial deferral (the BasePlanner's deadlock resolution) runs before PBS, as for PP.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mrpp/planning/base_planner.hpp"

namespace mrpp::planners {

/// A pairwise priority rule: `first` is routed before `second`, and `second` (with everyone who
/// must come after it) avoids every node of the route of `first`.
struct PbsRule {
  RobotId first = kNoRobot;
  RobotId second = kNoRobot;
  // NOLINTNEXTLINE(modernize-use-nullptr): clang-tidy 14 misreads defaulted comparisons.
  auto operator<=>(const PbsRule&) const = default;
};

/// In which order queued rule sets are tested.
enum class PbsSearch {
  kFifo,  ///< first-in first-out, breadth-first: the paper's algorithm (PopFirst, append)
  kLifo,  ///< last-in first-out, depth-first: the paper's prose and Ma et al.'s PBS
};

struct PbsParams {
  /// Rule sets tested per planning instance, >= 1 (1: the root only, no priorities).
  int max_attempts = 16;
  PbsSearch search = PbsSearch::kFifo;
};

/// What the last planning instance did: for tests, benchmarks and debugging.
struct PbsStats {
  int attempts = 0;            ///< rule sets tested
  int best_attempt = 0;        ///< when the candidate kept was tested (1 = the root)
  int conflicts = 0;           ///< conflicting pairs in the candidate kept
  int fails = 0;               ///< robots allowed to route without a route in the candidate kept
  int unavoidable_fails = 0;   ///< robots without a route even with no rules (the root)
  bool solved = false;         ///< the kept candidate has no conflict and only unavoidable fails
  std::vector<PbsRule> rules;  ///< the kept candidate's rule set, sorted
  std::vector<RobotId> order;  ///< the kept candidate's planning order (every robot)
  std::vector<RobotId> made_to_wait;  ///< robots the safety step stopped, in order
};

class PbsPlanner final : public planning::BasePlanner {
 public:
  explicit PbsPlanner(PbsParams params = {}, planning::DeferralParams deferral = {});
  ~PbsPlanner() override;
  std::string_view name() const override { return "pbs"; }
  const PbsParams& params() const { return params_; }
  /// Statistics of the most recent planning instance.
  const PbsStats& last_stats() const { return stats_; }

 protected:
  void plan_core(const planning::PlanningContext& ctx, planning::Plan& plan) override;

 private:
  // The search state and its buffers, reused across instances (src/planners/pbs.cpp): kept out
  // of this header so that a change to the search recompiles pbs.cpp only.
  struct Search;
  friend struct Search;

  PbsParams params_;
  PbsStats stats_;
  std::unique_ptr<Search> search_;
};

planning::PlannerInfo pbs_planner_info();

}  // namespace mrpp::planners
