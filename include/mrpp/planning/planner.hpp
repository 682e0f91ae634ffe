#pragma once
// The one planner interface every planner implements (paper Section III: "a modular ... framework
// on which different MRPP algorithms with standardised interfaces can be easily tested").
// The simulator calls plan() at every planning instance; a planner returns, for each robot, the
// nodes it may drive now (its route, or for the Fragment Planners its first fragment).

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "mrpp/map/map.hpp"
#include "mrpp/routing/permissions.hpp"

namespace mrpp::planning {

/// What a planner sees of one robot at a planning instance.
struct RobotView {
  RobotId id = kNoRobot;
  const std::string* name = nullptr;
  const routing::RobotProfile* profile = nullptr;
  const routing::EdgePermissions* permissions = nullptr;
  /// The node the robot plans from: where it stands, or the end node of the edge it is on.
  NodeId at = kNoNode;
  /// While on an edge: the node it left, which it still holds until it arrives. kNoNode at rest.
  NodeId leaving = kNoNode;
  /// Metres and seconds still to go on the current edge (0 at rest).
  double remaining_length = 0.0, remaining_time = 0.0;
  NodeId goal = kNoNode;          ///< current goal (kNoNode: none)
  double task_start_time = 0.0;   ///< s, when the current task was given
  double optimal_length = 0.0;    ///< m, empty-map shortest route of the current task
  bool planned_for_task = false;  ///< has been given a non-empty fragment since its task began
  /// Since when the robot has stood still with a goal it has not reached (s); equals the
  /// planning time when it is moving or was given a path at the last instance.
  double idle_since = 0.0;

  bool moving() const { return leaving != kNoNode; }
  double speed() const { return profile->speed; }
};

/// One planning instance.
struct PlanningContext {
  const map::Map* map = nullptr;
  double time = 0.0;                  ///< s, simulated
  std::span<const RobotView> robots;  ///< indexed by RobotId
};

/// The kinds of deadlock spatial deferral detects (docs/planners.md, spatial deferral).
enum class DeadlockKind {
  kCycle,    ///< idle robots waiting for each other in a cycle
  kStall,    ///< a robot stood still too long behind one that stands still
  kStarved,  ///< a robot stood still too long although nobody stands in its way: the others'
             ///< routes keep taking its way
};

/// How a detected deadlock was met at this instance.
enum class DeadlockResolution {
  kNone,      ///< nothing could be done this instance
  kDeferral,  ///< a robot was sent aside
  kPriority,  ///< the starved robot is planned first until its task is done
};

/// The trace's names for them (the only place they become text).
constexpr std::string_view to_string(DeadlockKind k) {
  switch (k) {
    case DeadlockKind::kCycle:
      return "cycle";
    case DeadlockKind::kStall:
      return "stall";
    case DeadlockKind::kStarved:
      return "starved";
  }
  return "?";
}
constexpr std::string_view to_string(DeadlockResolution r) {
  switch (r) {
    case DeadlockResolution::kNone:
      return "none";
    case DeadlockResolution::kDeferral:
      return "deferral";
    case DeadlockResolution::kPriority:
      return "priority";
  }
  return "?";
}

/// A deadlock the planner detected (and, where `resolution` says so, met).
struct DeadlockReport {
  DeadlockKind kind = DeadlockKind::kCycle;
  std::vector<RobotId> robots;
  DeadlockResolution resolution = DeadlockResolution::kNone;
  /// Unresolved because no robot of the deadlock had a side node it may be sent to.
  bool no_side_node = false;
};

/// What a planning instance decides.
struct Plan {
  /// Per robot: the nodes it may drive now, starting with RobotView::at. Fewer than two nodes:
  /// it waits where it is (a moving robot stops at the end of its edge).
  std::vector<std::vector<NodeId>> paths;
  /// Optional, for the trace and viewer: the critical points of this instance.
  std::vector<NodeId> critical;
  /// Deadlocks detected at this instance, robots sent aside (robot -> side node) and starved
  /// robots given priority.
  std::vector<DeadlockReport> deadlocks;
  std::vector<std::pair<RobotId, NodeId>> deferrals;
  std::vector<RobotId> prioritised;
  /// Optional, for the trace: resources held between instances (the Corridor Planner's corridor
  /// grants) and robots waiting for one. `resource` names it ("<first node>..<last node>" for a
  /// corridor); `direction` is 1 towards its last node, -1 towards its first, 0 where it has none
  /// (a dead end, entered and left by its mouth).
  struct Grant {
    std::string resource;
    int direction = 0;
    std::vector<RobotId> robots;
  };
  std::vector<Grant> grants;  ///< every grant held after this instance
  std::vector<Grant> queues;  ///< robots refused the resource at this instance
};

/// The planner contract. Planners keep state between instances (lifelong planning); reset()
/// clears it. Planners never print and never parse arguments: parameters come through the
/// registry by name.
class Planner {
 public:
  virtual ~Planner() = default;
  /// Registry name, e.g. "fragment-space-time".
  virtual std::string_view name() const = 0;
  /// True only for planners that ignore other robots (Naive): the simulator then lets robots
  /// pass through each other and counts collisions instead of treating them as bugs.
  virtual bool allows_collisions() const { return false; }
  /// Forget all state carried between instances. Settings are kept.
  virtual void reset() {}
  /// One planning instance. Must return one path per robot in ctx.robots.
  virtual Plan plan(const PlanningContext& ctx) = 0;
};

// ---------------------------------------------------------------------------------------------
// Parameters: every planner declares each of its parameters once (name, type, range, meaning and
// the settings field it sets, as OMPL's declareParam does); the default is that field's value in
// the planner's default settings. The parser, the defaults and `mrpp planners` all read the one
// declaration. The registry of planners by name sits above the planners, in
// mrpp/planners/registry.hpp.

enum class ParamType { kInt, kDouble, kBool, kChoice };

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::kDouble;
  std::string default_value;
  std::string description;
  std::vector<std::string> choices;  ///< for kChoice
  std::optional<double> min, max;    ///< for kInt / kDouble: the inclusive range, if any
};

/// Parameter values as given by a user (name -> text), checked against the specs.
class ParamValues {
 public:
  ParamValues() = default;
  ParamValues(std::span<const ParamSpec> specs, const std::map<std::string, std::string>& given,
              std::string_view planner);
  int get_int(const std::string& name) const;
  double get_double(const std::string& name) const;
  bool get_bool(const std::string& name) const;
  const std::string& get_choice(const std::string& name) const;

 private:
  const std::string& raw(const std::string& name) const;
  std::map<std::string, std::string> values_;
};

/// A parameter value as `mrpp planners` prints it and the parser reads it back.
std::string param_text(int v);
std::string param_text(double v);
std::string param_text(bool v);

/// The parameters of one planner, declared once, over its settings type S: each declaration
/// names the field of S it sets; the defaults are the fields of the settings given at
/// construction. A field is most simply a pointer to a member of S (`&S::hold_out`); a lambda
/// returning a reference reaches deeper.
template <class S>
class ParamDeclarations {
 public:
  template <class T>
  using Field = std::function<T&(S&)>;

  explicit ParamDeclarations(S defaults = {}) : defaults_(std::move(defaults)) {}

  ParamDeclarations& declare_int(std::string name, Field<int> field, std::string description,
                                 std::optional<double> min = {}, std::optional<double> max = {}) {
    return add(
        {std::move(name), ParamType::kInt, {}, std::move(description), {}, min, max},
        [field](S& s) { return param_text(field(s)); },
        [field](S& s, const ParamValues& v, const std::string& n) { field(s) = v.get_int(n); });
  }
  ParamDeclarations& declare_double(std::string name, Field<double> field, std::string description,
                                    std::optional<double> min = {},
                                    std::optional<double> max = {}) {
    return add(
        {std::move(name), ParamType::kDouble, {}, std::move(description), {}, min, max},
        [field](S& s) { return param_text(field(s)); },
        [field](S& s, const ParamValues& v, const std::string& n) { field(s) = v.get_double(n); });
  }
  ParamDeclarations& declare_bool(std::string name, Field<bool> field, std::string description) {
    return add(
        {std::move(name), ParamType::kBool, {}, std::move(description), {}, {}, {}},
        [field](S& s) { return param_text(field(s)); },
        [field](S& s, const ParamValues& v, const std::string& n) { field(s) = v.get_bool(n); });
  }
  /// A choice among named values of the field's type (an enum, or a bool with two names).
  template <class T>
  ParamDeclarations& declare_choice(std::string name, Field<T> field,
                                    std::vector<std::pair<std::string, T>> choices,
                                    std::string description) {
    std::vector<std::string> names;
    names.reserve(choices.size());
    for (const auto& c : choices) names.push_back(c.first);
    return add(
        {std::move(name), ParamType::kChoice, {}, std::move(description), names, {}, {}},
        [field, choices](S& s) {
          for (const auto& c : choices)
            if (c.second == field(s)) return c.first;
          return std::string("?");
        },
        [field, choices](S& s, const ParamValues& v, const std::string& n) {
          const std::string& text = v.get_choice(n);
          for (const auto& c : choices)
            if (c.first == text) field(s) = c.second;
        });
  }
  /// Every parameter of `sub`, setting the part of S that `field` names (defaults from S).
  template <class Sub, class F>
  ParamDeclarations& include(const ParamDeclarations<Sub>& sub, F field_fn) {
    const Field<Sub> field = field_fn;
    decls_.reserve(decls_.size() + sub.decls_.size());
    for (const auto& d : sub.decls_) {
      decls_.push_back({d.spec, [get = d.get, field](S& s) { return get(field(s)); },
                        [set = d.set, field](S& s, const ParamValues& v, const std::string& n) {
                          set(field(s), v, n);
                        }});
    }
    return *this;
  }

  /// The settings the defaults are read from.
  const S& defaults() const { return defaults_; }

  /// The specs, each with its default as text.
  std::vector<ParamSpec> specs() const {
    std::vector<ParamSpec> out;
    out.reserve(decls_.size());
    S d = defaults_;
    for (const Decl& decl : decls_) {
      out.push_back(decl.spec);
      out.back().default_value = decl.get(d);
    }
    return out;
  }
  /// The default settings with every parameter of `values` set.
  S settings(const ParamValues& values) const {
    S s = defaults_;
    for (const Decl& decl : decls_) decl.set(s, values, decl.spec.name);
    return s;
  }

 private:
  template <class>
  friend class ParamDeclarations;
  struct Decl {
    ParamSpec spec;  // default_value empty: read from the settings
    std::function<std::string(S&)> get;
    std::function<void(S&, const ParamValues&, const std::string&)> set;
  };
  ParamDeclarations& add(ParamSpec spec, std::function<std::string(S&)> get,
                         std::function<void(S&, const ParamValues&, const std::string&)> set) {
    decls_.push_back({std::move(spec), std::move(get), std::move(set)});
    return *this;
  }
  S defaults_;
  std::vector<Decl> decls_;
};

/// One registry entry.
struct PlannerInfo {
  std::string name;
  std::string label;        ///< as in the paper's tables, e.g. "FP (space-time)"
  std::string description;  ///< one line, with the paper reference
  std::vector<ParamSpec> params;
  std::function<std::unique_ptr<Planner>(const ParamValues&)> make;
};

/// A registry entry from a planner's declarations and its factory over its settings.
template <class S>
PlannerInfo declare_planner(std::string name, std::string label, std::string description,
                            const ParamDeclarations<S>& params,
                            std::function<std::unique_ptr<Planner>(const S&)> make) {
  return {std::move(name), std::move(label), std::move(description), params.specs(),
          [params, make](const ParamValues& v) { return make(params.settings(v)); }};
}

}  // namespace mrpp::planning
