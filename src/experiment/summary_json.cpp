// summary.json: the summary for programs (schema in docs/experiments.md); the figures read it.

#include <string>

#include "experiment/aggregate_internal.hpp"

namespace mrpp::experiment {

using namespace detail;  // NOLINT(google-build-using-namespace): this area's own helpers

// ---- summary.json --------------------------------------------------------------------------

json summary_to_json(const Summary& s) {
  const Totals& tot = s.totals;
  auto trial_ref = [](const TrialResult& t) {
    return json{{"map", t.map},
                {"planner", t.planner},
                {"robots", t.robots},
                {"seed", t.seed},
                {"collisions_node", t.collisions_node},
                {"collisions_edge", t.collisions_edge},
                {"collisions_crossing", t.collisions_crossing},
                {"deadlocks_detected", t.deadlocks_detected},
                {"deadlocks_resolved", t.deadlocks_resolved}};
  };
  json j;
  j["format"] = kSummaryJsonFormat;
  j["version"] = kSummaryJsonVersion;
  j["confidence"] = 0.95;
  json totals{{"trials", tot.trials},
              {"maps", tot.maps},
              {"planners", tot.planners},
              {"fleet_sizes", tot.fleet_sizes},
              {"seeds", tot.seeds},
              {"durations_s", tot.durations_s},
              {"collisions_naive", tot.collisions_naive},
              {"collisions_other", tot.collisions_other},
              {"deadlocks_detected", tot.deadlocks_detected},
              {"deadlocks_resolved", tot.deadlocks_resolved},
              {"collision_trials", json::array()},
              {"unresolved_trials", json::array()}};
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
    json gj{{"map", g.map},
            {"planner", g.planner},
            {"label", display_name(g.planner)},
            {"robots", g.robots},
            {"seeds", g.seeds}};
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
    j["table2"].push_back(json{{"map", r.map},
                               {"planner", r.planner},
                               {"label", display_name(r.planner)},
                               {"robots", r.robots},
                               {"method", to_string(r.method)},
                               {"percent", stat_json(r.percent)},
                               {"unpaired", r.unpaired},
                               {"paper", r.paper ? json(*r.paper) : json(nullptr)}});
  }
  j["ranges"] = json::array();
  for (const auto& r : s.ranges) {
    j["ranges"].push_back(json{{"map", r.map},
                               {"planner", r.planner},
                               {"label", display_name(r.planner)},
                               {"min", r.min},
                               {"max", r.max},
                               {"fleet_sizes", r.fleet_sizes}});
  }
  j["poe_by_planner"] = json::array();
  for (const auto& p : s.poe) {
    j["poe_by_planner"].push_back(json{{"map", p.map},
                                       {"planner", p.planner},
                                       {"label", display_name(p.planner)},
                                       {"trials", p.trials},
                                       {"poe_avg", stat_json(p.poe_avg)},
                                       {"poe_task", stat_json(p.poe_task)}});
  }
  j["fleet_size"] = json::array();
  for (const FleetKnee& k : fleet_knees(s.groups)) {
    j["fleet_size"].push_back(json{{"map", k.map},
                                   {"planner", k.planner},
                                   {"label", display_name(k.planner)},
                                   {"knee_robots", k.knee_robots},
                                   {"knee_throughput", k.knee_tasks_per_hour},
                                   {"best_robots", k.best_robots},
                                   {"best_throughput", k.best_tasks_per_hour},
                                   {"threshold", kKneeFraction},
                                   {"threshold_throughput", k.threshold_tasks_per_hour}});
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
