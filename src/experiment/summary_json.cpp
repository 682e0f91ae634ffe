// summary.json: the summary for programs (schema in docs/experiments.md); the figures read it.

#include <string>

#include "experiment/aggregate_internal.hpp"

namespace mrpp::experiment {

using namespace detail;  // NOLINT(google-build-using-namespace): this area's own helpers

// ---- summary.json --------------------------------------------------------------------------

// The totals' counts and lists under their own names (the trials they name are added below).
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(Totals, trials, maps, planners, fleet_sizes, seeds, durations_s,
                                   collisions_naive, collisions_other, deadlocks_detected,
                                   deadlocks_resolved)

json summary_to_json(const Summary& s) {
  const Totals& tot = s.totals;
  // A trial the totals name: its key fields and its collision and deadlock counts, spelt as in
  // the trial's own JSON.
  auto trial_ref = [](const TrialResult& t) {
    const json all = t;
    json ref;
    for (const char* key :
         {"map", "planner", "robots", "seed", "collisions_node", "collisions_edge",
          "collisions_crossing", "deadlocks_detected", "deadlocks_resolved"}) {
      ref[key] = all.at(key);
    }
    return ref;
  };
  // A row of one planner on one map, with the planner's label, and then `rest`.
  auto planner_row = [](const std::string& map, const std::string& planner, json rest) {
    rest["map"] = map;
    rest["planner"] = planner;
    rest["label"] = display_name(planner);
    return rest;
  };
  json j;
  j["format"] = kSummaryJsonFormat;
  j["version"] = kSummaryJsonVersion;
  j["confidence"] = 0.95;
  json totals = tot;
  totals["collision_trials"] = json::array();
  totals["unresolved_trials"] = json::array();
  for (const auto& t : tot.collision_trials) totals["collision_trials"].push_back(trial_ref(t));
  for (const auto& t : tot.unresolved_trials) totals["unresolved_trials"].push_back(trial_ref(t));
  j["totals"] = std::move(totals);
  // The planners present, in the paper's order, with the registry's labels; `rank` is the place
  // in the registry (unregistered names after it), which the figures' colours follow.
  j["planners"] = json::array();
  std::size_t unregistered = 0;
  for (const std::string& name : tot.planners) {
    std::size_t rank = planners::planner_rank(name);
    if (rank == planners::planner_registry().size()) rank += unregistered++;
    j["planners"].push_back(json{{"name", name}, {"label", display_name(name)}, {"rank", rank}});
  }

  j["groups"] = json::array();
  for (const auto& g : s.groups) {
    json gj = planner_row(g.map, g.planner, {{"robots", g.robots}, {"seeds", g.seeds}});
    for (const GroupValue& v : g.values) {
      const std::string key(v.field->group_name);
      if (v.field->aggregation == Aggregation::kMeanCi) {
        gj[key] = stat_json(v.stat);
      } else if (v.field->integer_aggregate()) {
        gj[key] = static_cast<long long>(std::llround(v.value));
      } else {
        gj[key] = number_or_null(v.value);
      }
    }
    j["groups"].push_back(std::move(gj));
  }
  j["table2"] = json::array();
  for (const auto& r : s.relative) {
    j["table2"].push_back(planner_row(r.map, r.planner,
                                      {{"robots", r.robots},
                                       {"method", to_string(r.method)},
                                       {"percent", stat_json(r.percent)},
                                       {"unpaired", r.unpaired},
                                       {"paper", r.paper ? json(*r.paper) : json(nullptr)}}));
  }
  j["ranges"] = json::array();
  for (const auto& r : s.ranges) {
    j["ranges"].push_back(planner_row(
        r.map, r.planner, {{"min", r.min}, {"max", r.max}, {"fleet_sizes", r.fleet_sizes}}));
  }
  j["poe_by_planner"] = json::array();
  for (const auto& p : s.poe) {
    j["poe_by_planner"].push_back(planner_row(p.map, p.planner,
                                              {{"trials", p.trials},
                                               {"poe_avg", stat_json(p.poe_avg)},
                                               {"poe_task", stat_json(p.poe_task)}}));
  }
  j["fleet_size"] = json::array();
  for (const FleetKnee& k : fleet_knees(s.groups)) {
    j["fleet_size"].push_back(planner_row(k.map, k.planner,
                                          {{"knee_robots", k.knee_robots},
                                           {"knee_throughput", k.knee_tasks_per_hour},
                                           {"best_robots", k.best_robots},
                                           {"best_throughput", k.best_tasks_per_hour},
                                           {"threshold", kKneeFraction},
                                           {"threshold_throughput", k.threshold_tasks_per_hour}}));
  }
  json paper{{"fleet_sizes", kPaperFleetSizes}, {"rows", json::array()}};
  for (const auto& row : kPaperTable2) {
    paper["rows"].push_back(json{
        {"planner", row.planner}, {"label", display_name(row.planner)}, {"percent", row.percent}});
  }
  j["paper_table2"] = std::move(paper);
  return j;
}

}  // namespace mrpp::experiment
