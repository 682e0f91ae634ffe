#include "mrpp/planners/pbs.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <bit>
#include <stdexcept>
#include <utility>

#include "mrpp/core/error.hpp"
#include "mrpp/planning/plan_check.hpp"

namespace mrpp::planners {

namespace {

std::uint64_t mix(std::uint64_t x) {  // splitmix64 finaliser
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// Order-independent hash of a rule set: a sum of mixed rules, so a child's hash is its parent's
// plus the added rule's.
std::uint64_t rule_hash(PbsRule r) {
  return mix((static_cast<std::uint64_t>(r.first) << 32) | r.second);
}

}  // namespace

/// Everything one planning instance's search uses, kept between instances so that its buffers
/// are reused. `self` is the planner running it (set by run()): the BasePlanner services
/// (groups, filtered routing, held nodes) and the parameters and statistics live there.
struct PbsPlanner::Search {
  struct Candidate {
    std::uint32_t rules_begin = 0, rules_size = 0;  // into rule_arena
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

  void run(PbsPlanner& planner, const planning::PlanningContext& ctx, planning::Plan& plan);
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

  PbsPlanner* self = nullptr;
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

PbsPlanner::PbsPlanner(PbsParams params, planning::DeferralParams deferral)
    : BasePlanner(deferral), params_(params), search_(std::make_unique<Search>()) {
  if (params_.max_attempts < 1)
    throw ConfigError(fmt::format("planner 'pbs': max_attempts must be at least 1, got {}",
                                  params_.max_attempts));
}

PbsPlanner::~PbsPlanner() = default;

void PbsPlanner::plan_core(const planning::PlanningContext& ctx, planning::Plan& plan) {
  search_->run(*this, ctx, plan);
}

void PbsPlanner::Search::prepare(const planning::PlanningContext& ctx) {
  n_ = ctx.robots.size();
  words_ = (n_ + 63) / 64;
  const planning::Groups g = self->get_groups(ctx);
  routable_.assign(n_, 0);
  for (const auto* group : {&g.new_active, &g.active}) {
    for (RobotId id : *group) routable_[id] = self->allow_routing(ctx.robots[id]) ? 1 : 0;
  }
  // Order key: robots that route first (prio -1 in the paper), the rest last (+inf); by name.
  std::vector<RobotId> all(n_);
  for (RobotId id = 0; id < n_; ++id) all[id] = id;
  const std::vector<RobotId> by_name = self->get_priorities(all, planning::Heuristic::kName);
  key_.assign(n_, 0);
  for (std::size_t i = 0; i < n_; ++i) {
    const RobotId id = by_name[i];
    key_[id] = static_cast<std::uint32_t>(i + (routable_[id] ? 0 : n_));
  }

  candidates_.clear();
  rule_arena_.clear();
  rule_index_.assign(64, kNone);
  free_tables_.clear();
  for (std::uint32_t s = 0; s < tables_.size(); ++s) {
    tables_[s].resize(n_);
    free_tables_.push_back(s);
  }
  const std::size_t nodes = ctx.map->node_count();
  if (node_head_.size() != nodes) {
    node_head_.assign(nodes, kNone);
    reserved_.resize(nodes);
  }
  pair_bits_.assign((n_ * n_ + 63) / 64, 0);
  pos_.resize(n_);
  affected_.resize(n_);
}

bool PbsPlanner::Search::is_ancestor(RobotId a, RobotId of) const {
  return (anc_[of * words_ + a / 64] >> (a % 64)) & 1u;
}

void PbsPlanner::Search::order_and_ancestors(const Candidate& c) {
  const PbsRule* rules = rule_arena_.data() + c.rules_begin;
  // Children lists of the rule DAG (counting sort by the earlier robot).
  indeg_.assign(n_, 0);
  child_begin_.assign(n_ + 1, 0);
  for (std::uint32_t i = 0; i < c.rules_size; ++i) {
    ++child_begin_[rules[i].first + 1];
    ++indeg_[rules[i].second];
  }
  for (std::size_t i = 0; i < n_; ++i) child_begin_[i + 1] += child_begin_[i];
  child_list_.resize(c.rules_size);
  {
    std::vector<std::uint32_t>& fill = heap_;  // borrowed as a cursor array
    fill.assign(child_begin_.begin(), child_begin_.end() - 1);
    for (std::uint32_t i = 0; i < c.rules_size; ++i)
      child_list_[fill[rules[i].first]++] = rules[i].second;
  }
  // Kahn's algorithm, always taking the available robot with the smallest key: a topological
  // order of the rules, ties by name, robots that do not route last.
  auto later = [&](std::uint32_t a, std::uint32_t b) { return key_[a] > key_[b]; };
  heap_.clear();
  for (RobotId id = 0; id < n_; ++id) {
    if (indeg_[id] == 0) heap_.push_back(id);
  }
  std::make_heap(heap_.begin(), heap_.end(), later);
  order_.clear();
  anc_.assign(n_ * words_, 0);
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), later);
    const RobotId x = heap_.back();
    heap_.pop_back();
    pos_[x] = static_cast<std::uint32_t>(order_.size());
    order_.push_back(x);
    // x is final (all its parents came before it): hand its ancestors and itself on.
    for (std::uint32_t k = child_begin_[x]; k < child_begin_[x + 1]; ++k) {
      const RobotId y = child_list_[k];
      for (std::size_t w = 0; w < words_; ++w) anc_[y * words_ + w] |= anc_[x * words_ + w];
      anc_[y * words_ + x / 64] |= std::uint64_t{1} << (x % 64);
      if (--indeg_[y] == 0) {
        heap_.push_back(y);
        std::push_heap(heap_.begin(), heap_.end(), later);
      }
    }
  }
  if (order_.size() != n_) throw std::logic_error("pbs: a rule set with a cycle was queued");
}

void PbsPlanner::Search::route_robot(RobotId x, std::vector<std::vector<NodeId>>& table) {
  // GetAgentsToConsider: every ancestor under the rules; their routes are blocked.
  extra_.clear();
  for (std::size_t w = 0; w < words_; ++w) {
    for (std::uint64_t bits = anc_[x * words_ + w]; bits != 0; bits &= bits - 1) {
      const RobotId y = static_cast<RobotId>(w * 64 + std::countr_zero(bits));
      extra_.insert(extra_.end(), table[y].begin(), table[y].end());
    }
  }
  const routing::NodeSet& blocked = self->held_by_others(x, extra_);
  std::vector<NodeId>& mine = table[x];
  mine.clear();
  if (auto route = self->route_for_active(self->ctx().robots[x], &blocked))
    mine.assign(route->nodes.begin(), route->nodes.end());
}

int PbsPlanner::Search::find_conflicts(const std::vector<std::vector<NodeId>>& table) {
  entries_.clear();
  touched_.clear();
  conflicts_.clear();
  // The first conflict: smallest (position of a, position of b) in the order.
  std::pair<std::uint32_t, std::uint32_t> best{kNone, kNone};
  for (RobotId x : order_) {
    if (!routable_[x]) continue;
    const std::vector<NodeId>& route = table[x];
    for (const NodeId v : route) {
      // Every robot already on v comes earlier in the order than x.
      for (std::uint32_t e = node_head_[v]; e != kNone; e = entries_[e].next) {
        const RobotId a = entries_[e].robot;
        if (a == x) continue;
        const std::size_t bit = static_cast<std::size_t>(a) * n_ + x;
        std::uint64_t& word = pair_bits_[bit / 64];
        const std::uint64_t mask = std::uint64_t{1} << (bit % 64);
        if (!(word & mask)) {
          word |= mask;
          conflicts_.push_back({a, x});
        }
        if (std::pair{pos_[a], pos_[x]} < best) {
          best = {pos_[a], pos_[x]};
          first_conflict_ = {a, x};
        }
      }
      if (node_head_[v] == kNone) touched_.push_back(v);
      entries_.push_back({x, node_head_[v]});
      node_head_[v] = static_cast<std::uint32_t>(entries_.size() - 1);
    }
  }
  for (NodeId v : touched_) node_head_[v] = kNone;
  for (const PbsRule& p : conflicts_) {
    const std::size_t bit = static_cast<std::size_t>(p.first) * n_ + p.second;
    pair_bits_[bit / 64] &= ~(std::uint64_t{1} << (bit % 64));
  }
  return static_cast<int>(conflicts_.size());
}

bool PbsPlanner::Search::find_rule_set(std::uint32_t begin, std::uint32_t size, std::uint64_t hash,
                                       std::size_t& slot) const {
  const std::size_t mask = rule_index_.size() - 1;
  for (slot = hash & mask; rule_index_[slot] != kNone; slot = (slot + 1) & mask) {
    const Candidate& c = candidates_[rule_index_[slot]];
    if (c.hash == hash && c.rules_size == size &&
        std::equal(rule_arena_.begin() + c.rules_begin, rule_arena_.begin() + c.rules_begin + size,
                   rule_arena_.begin() + begin))
      return true;
  }
  return false;
}

bool PbsPlanner::Search::try_enqueue(std::uint32_t parent, PbsRule added) {
  // GetRulesets: skip a child whose new rule closes a cycle (second already before first). A
  // conflict never joins a robot to one of its ancestors (it avoided their routes), so this is a
  // guard only.
  if (is_ancestor(added.second, added.first)) return false;
  const Candidate& p = candidates_[parent];
  // The child's rules, sorted (the canonical form), written at the end of the arena.
  const auto begin = static_cast<std::uint32_t>(rule_arena_.size());
  const auto size = p.rules_size + 1;
  const std::uint64_t hash = p.hash + rule_hash(added);
  const std::uint32_t p_begin = p.rules_begin, p_size = p.rules_size;
  rule_arena_.resize(begin + size);
  auto src = rule_arena_.begin() + p_begin;
  auto split = std::lower_bound(src, src + p_size, added);
  auto out = std::copy(src, split, rule_arena_.begin() + begin);
  *out++ = added;
  std::copy(split, src + p_size, out);
  // FilterUntested: drop rule sets already queued or tested.
  std::size_t slot = 0;
  if (find_rule_set(begin, size, hash, slot)) {
    rule_arena_.resize(begin);
    return false;
  }
  Candidate c;
  c.rules_begin = begin;
  c.rules_size = size;
  c.parent = parent;
  c.added = added;
  c.hash = hash;
  candidates_.push_back(c);
  open_.push_back(static_cast<std::uint32_t>(candidates_.size() - 1));
  rule_index_[slot] = static_cast<std::uint32_t>(candidates_.size() - 1);
  if (candidates_.size() * 2 > rule_index_.size()) {  // keep the load under one half
    rule_index_.assign(rule_index_.size() * 2, kNone);
    const std::size_t mask = rule_index_.size() - 1;
    for (std::uint32_t i = 0; i < candidates_.size(); ++i) {
      std::size_t s = candidates_[i].hash & mask;
      while (rule_index_[s] != kNone) s = (s + 1) & mask;
      rule_index_[s] = i;
    }
  }
  return true;
}

std::uint32_t PbsPlanner::Search::acquire_table() {
  if (free_tables_.empty()) {
    tables_.emplace_back(n_);
    return static_cast<std::uint32_t>(tables_.size() - 1);
  }
  const std::uint32_t s = free_tables_.back();
  free_tables_.pop_back();
  return s;
}

void PbsPlanner::Search::release_table(Candidate& c) {
  if (c.table == kNone) return;
  free_tables_.push_back(c.table);
  c.table = kNone;
}

void PbsPlanner::Search::run(PbsPlanner& planner, const planning::PlanningContext& ctx,
                             planning::Plan& plan) {
  self = &planner;
  prepare(ctx);
  self->stats_ = {};
  // The root: no rules.
  candidates_.push_back(Candidate{});
  open_.assign(1, 0);
  {
    std::size_t slot = 0;
    find_rule_set(0, 0, 0, slot);
    rule_index_[slot] = 0;
  }
  std::uint32_t best = kNone;
  int best_conflicts = 0, best_fails = 0;
  int unavoidable = 0;
  const bool fifo = self->params_.search == PbsSearch::kFifo;
  std::size_t head = 0;  // FIFO: open_[head] is next; LIFO: open_.back() is
  while (head < open_.size() && self->stats_.attempts < self->params_.max_attempts) {
    std::uint32_t ci = 0;
    if (fifo) {
      ci = open_[head++];
    } else {
      ci = open_.back();
      open_.pop_back();
    }
    ++self->stats_.attempts;
    order_and_ancestors(candidates_[ci]);
    const std::uint32_t slot = acquire_table();
    candidates_[ci].table = slot;
    std::vector<std::vector<NodeId>>& table = tables_[slot];
    const std::uint32_t parent = candidates_[ci].parent;
    if (parent == kNone) {
      for (auto& route : table) route.clear();
      std::fill(affected_.begin(), affected_.end(), 1);
    } else {
      // Only the new rule's lower robot and its descendants see a different blocked set.
      const RobotId b = candidates_[ci].added.second;
      const std::vector<std::vector<NodeId>>& from = tables_[candidates_[parent].table];
      for (RobotId x = 0; x < n_; ++x) {
        affected_[x] = x == b || is_ancestor(b, x);
        if (!affected_[x]) table[x].assign(from[x].begin(), from[x].end());
      }
      Candidate& p = candidates_[parent];
      if (--p.pending_children == 0 && parent != best) release_table(p);
    }
    for (RobotId x : order_) {
      if (!affected_[x]) continue;
      if (routable_[x]) {
        route_robot(x, table);
      } else {
        table[x].clear();  // RouteForInactive: it stays where it is
      }
    }
    int fails = 0;
    for (RobotId x = 0; x < n_; ++x) fails += routable_[x] && table[x].empty();
    if (parent == kNone) unavoidable = fails;
    const int conflicts = find_conflicts(table);

    if (best == kNone || std::tie(conflicts, fails) < std::tie(best_conflicts, best_fails)) {
      if (best != kNone && candidates_[best].pending_children == 0)
        release_table(candidates_[best]);
      best = ci;
      self->stats_.best_attempt = self->stats_.attempts;
      best_conflicts = conflicts;
      best_fails = fails;
    }
    if (conflicts == 0 && fails == unavoidable) break;
    if (conflicts > 0) {
      // The child that keeps the current order is tested first: queued first (FIFO), or
      // pushed last (LIFO).
      const PbsRule keep = first_conflict_, swap{keep.second, keep.first};
      std::uint32_t added = try_enqueue(ci, fifo ? keep : swap) ? 1 : 0;
      added += try_enqueue(ci, fifo ? swap : keep) ? 1 : 0;
      candidates_[ci].pending_children = added;
    }
    if (candidates_[ci].pending_children == 0 && ci != best) release_table(candidates_[ci]);
  }

  // The best candidate, made safe: in its order, a robot whose route shares a node with the route
  // of a robot above it that keeps its route waits.
  const Candidate& chosen = candidates_[best];
  order_and_ancestors(chosen);
  const std::vector<std::vector<NodeId>>& table = tables_[chosen.table];
  reserved_.clear();
  for (RobotId x : order_) {
    const std::vector<NodeId>& route = table[x];
    if (route.size() < 2) continue;
    const bool clash =
        std::any_of(route.begin(), route.end(), [&](NodeId v) { return reserved_.contains(v); });
    if (clash) {
      self->stats_.made_to_wait.push_back(x);
      continue;
    }
    for (NodeId v : route) reserved_.insert(v);
    plan.paths[x] = route;
  }
  self->stats_.conflicts = best_conflicts;
  self->stats_.fails = best_fails;
  self->stats_.unavoidable_fails = unavoidable;
  self->stats_.solved = best_conflicts == 0 && best_fails == unavoidable;
  self->stats_.rules.assign(rule_arena_.begin() + chosen.rules_begin,
                            rule_arena_.begin() + chosen.rules_begin + chosen.rules_size);
  self->stats_.order = order_;

#ifndef NDEBUG
  const std::vector<std::string> bad = planning::plan_violations(ctx, plan);
  if (!bad.empty()) throw std::logic_error("pbs: unsafe plan: " + bad.front());
#endif
}

planning::PlannerInfo pbs_planner_info() {
  planning::ParamDeclarations<PbsParams> params;
  params
      .declare_int(
          "max_attempts", &PbsParams::max_attempts,
          "rule sets tested per planning instance; see docs/planners.md for the measurement "
          "behind the default",
          1)
      .declare_choice<PbsSearch>(
          "search", &PbsParams::search, {{"fifo", PbsSearch::kFifo}, {"lifo", PbsSearch::kLifo}},
          "order of testing queued rule sets: fifo (breadth-first, the paper's algorithm) or lifo "
          "(depth-first, the paper's prose and Ma et al.)");
  return planning::declare_deferring_planner(
      "pbs", "PBS",
      "priority-based search over pairwise rules, first-in first-out (paper Alg. PBSPlanner, "
      "after Ma et al. 2019)",
      params, planning::registry_deferral_defaults(),
      [](const PbsParams& o, const planning::DeferralParams& d) {
        return std::make_unique<PbsPlanner>(o, d);
      });
}

}  // namespace mrpp::planners
