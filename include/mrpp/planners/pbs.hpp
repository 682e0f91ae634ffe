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
  std::string_view name() const override { return "pbs"; }
  const PbsParams& params() const { return params_; }
  /// Statistics of the most recent planning instance.
  const PbsStats& last_stats() const { return stats_; }

 protected:
  void plan_core(const planning::PlanningContext& ctx, planning::Plan& plan) override;

 private:
  struct Candidate {
    std::uint32_t rules_begin = 0, rules_size = 0;  // into rule_arena_
    std::uint32_t parent = kNone;                   // candidate index; kNone for the root
    PbsRule added{};                                // the rule added to the parent's set
    std::uint32_t table = kNone;                    // route-table slot while needed
    std::uint32_t pending_children = 0;             // children queued, not yet tested
    std::uint64_t hash = 0;
  };
  struct Entry {  // one robot on one node, in the conflict index
    RobotId robot;
    std::uint32_t next;  // next entry on the same node, kNone at the end
  };
  static constexpr std::uint32_t kNone = 0xffffffffu;

  void prepare(const planning::PlanningContext& ctx);
  void order_and_ancestors(const Candidate& c);
  bool is_ancestor(RobotId a, RobotId of) const;
  void route_robot(RobotId x, std::vector<std::vector<NodeId>>& table);
  // Conflicting pairs of `table` under the current order; sets first_conflict_.
  int find_conflicts(const std::vector<std::vector<NodeId>>& table);
  bool try_enqueue(std::uint32_t parent, PbsRule added);
  bool find_rule_set(std::uint32_t begin, std::uint32_t size, std::uint64_t hash,
                     std::size_t& slot) const;
  std::uint32_t acquire_table();
  void release_table(Candidate& c);

  PbsParams params_;
  PbsStats stats_;
  // Per instance (buffers reused across instances):
  std::size_t n_ = 0, words_ = 0;
  std::vector<char> routable_;         // allowed to route (new or active with a goal to reach)
  std::vector<std::uint32_t> key_;     // order key: routable first, then name rank
  std::vector<Candidate> candidates_;  // every rule set queued this instance
  std::vector<std::uint32_t> open_;    // candidates not tested yet (a queue, or a stack)
  std::vector<PbsRule> rule_arena_;
  std::vector<std::uint32_t> rule_index_;  // open-addressing set of candidate indices
  std::vector<std::vector<std::vector<NodeId>>> tables_;  // route tables, one per slot
  std::vector<std::uint32_t> free_tables_;
  // Order and ancestors of the candidate being tested:
  std::vector<RobotId> order_;
  std::vector<std::uint32_t> pos_;  // position in order_
  std::vector<std::uint64_t> anc_;  // n_ x words_ bits: ancestors under the rules
  std::vector<std::uint32_t> indeg_, child_begin_, child_list_;
  std::vector<std::uint32_t> heap_;
  std::vector<char> affected_;
  std::vector<NodeId> extra_;  // blocked nodes from the ancestors' routes
  // Conflict index:
  std::vector<std::uint32_t> node_head_;
  std::vector<NodeId> touched_;
  std::vector<Entry> entries_;
  std::vector<std::uint64_t> pair_bits_;  // n_ x n_ bits, robot ids
  std::vector<PbsRule> conflicts_;
  PbsRule first_conflict_{};
  routing::NodeSet reserved_;
};

/// Independent safety check of a plan (a debug aid the tests call; plan_core also runs it in
/// Debug builds): every path of two or more nodes starts at the robot's `at`, no two such paths
/// share a node, and none contains a node another robot holds. Returns one line per violation,
/// naming robots and nodes; empty when the plan is safe.
std::vector<std::string> node_disjointness_violations(const planning::PlanningContext& ctx,
                                                      const planning::Plan& plan);

planning::PlannerInfo pbs_planner_info();

}  // namespace mrpp::planners
