#include "mrpp/experiment/aggregate.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <utility>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "mrpp/core/error.hpp"
#include "mrpp/core/text.hpp"
#include "mrpp/experiment/planner_names.hpp"
#include "mrpp/io/files.hpp"

namespace mrpp::experiment {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- helpers -------------------------------------------------------------------------------

/// Sort key: map, paper order of the planner, planner name, fleet size.
struct GroupKey {
  std::string map;
  std::string planner;
  int robots = 0;
  bool operator<(const GroupKey& o) const {
    if (map != o.map) return map < o.map;
    if (planner != o.planner) return paper_order_less(planner, o.planner);
    return robots < o.robots;
  }
};

bool trial_order_less(const TrialResult& a, const TrialResult& b) {
  const GroupKey ka{a.map, a.planner, a.robots};
  const GroupKey kb{b.map, b.planner, b.robots};
  if (ka < kb) return true;
  if (kb < ka) return false;
  return a.seed < b.seed;
}

json number_or_null(double v) {
  if (std::isnan(v) || std::isinf(v)) return nullptr;
  return v;
}

json stat_json(const Stat& s) {
  return json{{"n", s.n},
              {"mean", number_or_null(s.mean)},
              {"sd", number_or_null(s.sd)},
              {"ci95", s.ci95 ? number_or_null(*s.ci95) : json(nullptr)},
              {"min", number_or_null(s.min)},
              {"max", number_or_null(s.max)},
              {"median", number_or_null(s.median)}};
}

constexpr std::string_view kDash = "—";

/// "95.7 ± 2.1", "95.7 ± —" (n = 1), "—" (no value).
std::string mean_ci(const Stat& s, int decimals) {
  if (s.n == 0 || std::isnan(s.mean)) return std::string(kDash);
  if (!s.ci95) return fmt::format("{:.{}f} ± {}", s.mean, decimals, kDash);
  return fmt::format("{:.{}f} ± {:.{}f}", s.mean, decimals, *s.ci95, decimals);
}

std::string fixed_or_dash(double v, int decimals) {
  if (std::isnan(v)) return std::string(kDash);
  return fmt::format("{:.{}f}", v, decimals);
}

/// "5–10", "5, 7, 9": a compact list of fleet sizes.
std::string int_list(const std::vector<int>& v) {
  if (v.empty()) return std::string(kDash);
  bool contiguous = true;
  for (std::size_t i = 1; i < v.size(); ++i) contiguous = contiguous && v[i] == v[i - 1] + 1;
  if (contiguous && v.size() > 2) return fmt::format("{}–{}", v.front(), v.back());
  return fmt::format("{}", fmt::join(v, ", "));
}

std::string seed_list(const std::vector<std::uint64_t>& v) {
  constexpr std::size_t kShown = 12;
  if (v.size() <= kShown) return fmt::format("{}", fmt::join(v, ", "));
  return fmt::format("{}, … {}", fmt::join(v.begin(), v.begin() + 6, ", "), v.back());
}

std::string trial_label(const TrialResult& t) {
  return fmt::format("`{}` ({}) on `{}`, {} robots, seed {}", t.planner, display_name(t.planner),
                     t.map, t.robots, t.seed);
}

template <typename T>
std::vector<T> sorted_unique(std::vector<T> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

/// The last non-empty line of `text`.
std::string last_line(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::string last;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  }
  return last;
}

}  // namespace

// ---- statistics ----------------------------------------------------------------------------

double t_quantile_95(int df) {
  // Student t, 0.975 quantile, df = 1..30.
  static constexpr std::array<double, 30> kTable{
      12.7062047, 4.3026527, 3.1824463, 2.7764451, 2.5705818, 2.4469119, 2.3646243, 2.3060041,
      2.2621572,  2.2281389, 2.2009852, 2.1788128, 2.1603687, 2.1447867, 2.1314495, 2.1199053,
      2.1098156,  2.1009220, 2.0930241, 2.0859634, 2.0796138, 2.0738731, 2.0686576, 2.0638986,
      2.0595386,  2.0555294, 2.0518305, 2.0484071, 2.0452296, 2.0422725};
  if (df < 1) return kNaN;
  if (df <= static_cast<int>(kTable.size())) return kTable[static_cast<std::size_t>(df - 1)];
  return 1.959964;  // normal 0.975 quantile
}

Stat describe(std::span<const double> values) {
  std::vector<double> v;
  v.reserve(values.size());
  for (double x : values) {
    if (!std::isnan(x)) v.push_back(x);
  }
  Stat s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  double sum = 0.0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(s.n);
  s.min = v.front();
  s.max = v.back();
  const std::size_t mid = v.size() / 2;
  s.median = v.size() % 2 == 1 ? v[mid] : 0.5 * (v[mid - 1] + v[mid]);
  if (s.n >= 2) {
    double ss = 0.0;
    for (double x : v) ss += (x - s.mean) * (x - s.mean);
    s.sd = std::sqrt(ss / static_cast<double>(s.n - 1));
    s.ci95 = t_quantile_95(s.n - 1) * s.sd / std::sqrt(static_cast<double>(s.n));
  }
  return s;
}

std::string_view to_string(RelativeMethod m) {
  switch (m) {
    case RelativeMethod::kPaired:
      return "paired";
    case RelativeMethod::kRatioOfMeans:
      return "ratio_of_means";
    case RelativeMethod::kUnavailable:
      return "unavailable";
  }
  return "unavailable";
}

std::optional<double> paper_table2_percent(std::string_view planner, int robots) {
  for (const auto& row : kPaperTable2) {
    if (row.planner != planner) continue;
    for (std::size_t i = 0; i < kPaperFleetSizes.size(); ++i) {
      if (kPaperFleetSizes[i] == robots) return row.percent[i];
    }
  }
  return std::nullopt;
}

// ---- summarize -----------------------------------------------------------------------------

namespace {

GroupValue aggregate_field(const TrialField& f, const std::vector<double>& v) {
  GroupValue out{&f, {}, kNaN};
  switch (f.aggregation) {
    case Aggregation::kKey:
      break;
    case Aggregation::kMeanCi:
      out.stat = describe(v);
      break;
    case Aggregation::kMean:
      out.value = describe(v).mean;
      break;
    case Aggregation::kSum:
      out.value = 0.0;
      for (double x : v) out.value += x;
      break;
    case Aggregation::kMax:
      out.value = v.empty() ? kNaN : *std::max_element(v.begin(), v.end());
      break;
    case Aggregation::kTrialsAbove0:
      out.value =
          static_cast<double>(std::count_if(v.begin(), v.end(), [](double x) { return x > 0.0; }));
      break;
  }
  return out;
}

}  // namespace

double GroupSummary::value(std::string_view name) const {
  for (const GroupValue& v : values) {
    if (v.field->group_name == name && v.field->aggregation != Aggregation::kMeanCi) return v.value;
  }
  throw Error(fmt::format("summary: no aggregate named '{}'", name));
}

std::vector<FleetKnee> fleet_knees(const std::vector<GroupSummary>& groups) {
  std::vector<FleetKnee> out;
  // Groups come sorted by map, planner, robots: each (map, planner) is one contiguous run.
  std::vector<std::pair<int, double>> curve;  // (robots, tasks/h), rising robots
  auto close_curve = [&](const GroupSummary& last) {
    if (curve.empty()) return;
    FleetKnee k;
    k.map = last.map;
    k.planner = last.planner;
    k.best_tasks_per_hour = -1.0;
    for (const auto& [robots, tph] : curve) {
      if (tph > k.best_tasks_per_hour) {  // strict: a tie keeps the smaller fleet
        k.best_tasks_per_hour = tph;
        k.best_robots = robots;
      }
    }
    k.threshold_tasks_per_hour = kKneeFraction * k.best_tasks_per_hour;
    for (const auto& [robots, tph] : curve) {
      if (tph >= k.threshold_tasks_per_hour) {
        k.knee_robots = robots;
        k.knee_tasks_per_hour = tph;
        break;
      }
    }
    out.push_back(std::move(k));
    curve.clear();
  };
  for (std::size_t i = 0; i < groups.size(); ++i) {
    const GroupSummary& g = groups[i];
    const double duration_s = g.value("duration_s");
    if (g.throughput.n > 0 && duration_s > 0.0) {
      curve.emplace_back(g.robots, g.throughput.mean * 3600.0 / duration_s);
    }
    const bool last_of_curve =
        i + 1 == groups.size() || groups[i + 1].map != g.map || groups[i + 1].planner != g.planner;
    if (last_of_curve) close_curve(g);
  }
  return out;
}

Summary summarize(const std::vector<TrialResult>& trials) {
  Summary out;
  std::map<GroupKey, std::vector<const TrialResult*>> groups;
  for (const auto& t : trials) groups[GroupKey{t.map, t.planner, t.robots}].push_back(&t);

  for (auto& [key, members] : groups) {
    std::sort(members.begin(), members.end(),
              [](const TrialResult* a, const TrialResult* b) { return a->seed < b->seed; });
    GroupSummary g;
    g.map = key.map;
    g.planner = key.planner;
    g.robots = key.robots;
    for (const TrialResult* t : members) {
      if (!g.seeds.empty() && g.seeds.back() == t->seed) {
        throw Error(fmt::format("duplicate trial (map {}, planner {}, robots {}, seed {})", t->map,
                                t->planner, t->robots, t->seed));
      }
      g.seeds.push_back(t->seed);
    }
    for (const TrialField& f : kTrialFields) {
      if (f.aggregation == Aggregation::kKey) continue;
      std::vector<double> v;
      for (const TrialResult* t : members) v.push_back(f.value(*t));
      g.values.push_back(aggregate_field(f, v));
      if (f.aggregation == Aggregation::kMeanCi) {
        if (f.name == "throughput") g.throughput = g.values.back().stat;
        if (f.name == "poe_avg") g.poe_avg = g.values.back().stat;
        if (f.name == "poe_task") g.poe_task = g.values.back().stat;
      }
    }
    out.groups.push_back(std::move(g));
  }

  // Table II cells. out.groups is in the same order as `groups`.
  std::map<std::pair<std::string, int>, std::size_t> naive_index;
  {
    std::size_t i = 0;
    for (const auto& [key, members] : groups) {
      if (key.planner == kBaselinePlanner) naive_index[{key.map, key.robots}] = i;
      ++i;
    }
  }
  std::size_t gi = 0;
  for (const auto& [key, members] : groups) {
    const GroupSummary& g = out.groups[gi++];
    if (key.planner == kBaselinePlanner) continue;
    RelativeThroughput r;
    r.map = key.map;
    r.planner = key.planner;
    r.robots = key.robots;
    r.paper = paper_table2_percent(key.planner, key.robots);
    const auto naive_it = naive_index.find({key.map, key.robots});
    if (naive_it != naive_index.end()) {
      std::map<std::uint64_t, int> naive_by_seed;
      for (const TrialResult* t :
           groups.at(GroupKey{key.map, std::string(kBaselinePlanner), key.robots})) {
        naive_by_seed[t->seed] = t->throughput;
      }
      std::vector<double> pct;
      for (const TrialResult* t : members) {
        auto it = naive_by_seed.find(t->seed);
        if (it != naive_by_seed.end() && it->second > 0) {
          pct.push_back(100.0 * t->throughput / it->second);
        } else {
          ++r.unpaired;
        }
      }
      const Stat& p = g.throughput;
      const Stat& b = out.groups[naive_it->second].throughput;
      if (!pct.empty()) {
        r.method = RelativeMethod::kPaired;
        r.percent = describe(pct);
      } else if (b.mean > 0.0) {
        // No usable pair: ratio of the means, CI by the delta method on independent samples:
        // Var(P/B) ~ Var(mean P) / B^2 + (P/B)^2 Var(mean B) / B^2.
        r.method = RelativeMethod::kRatioOfMeans;
        r.unpaired = 0;
        const double ratio = p.mean / b.mean;
        r.percent.n = p.n;
        r.percent.mean = 100.0 * ratio;
        r.percent.min = r.percent.max = r.percent.median = r.percent.mean;
        if (p.n >= 2 && b.n >= 2) {
          const double var = (p.sd * p.sd / p.n) / (b.mean * b.mean) +
                             ratio * ratio * (b.sd * b.sd / b.n) / (b.mean * b.mean);
          r.percent.ci95 = 100.0 * t_quantile_95(std::min(p.n, b.n) - 1) * std::sqrt(var);
        }
      }
    }
    out.relative.push_back(std::move(r));
  }

  // Ranges of each planner's Table II row.
  for (const auto& r : out.relative) {
    if (std::isnan(r.percent.mean)) continue;
    if (out.ranges.empty() || out.ranges.back().map != r.map ||
        out.ranges.back().planner != r.planner) {
      out.ranges.push_back({r.map, r.planner, r.percent.mean, r.percent.mean, {}});
    }
    auto& range = out.ranges.back();
    range.min = std::min(range.min, r.percent.mean);
    range.max = std::max(range.max, r.percent.mean);
    range.fleet_sizes.push_back(r.robots);
  }

  // POE per planner, pooled over fleet sizes.
  std::map<GroupKey, PlannerPoe> poe;
  std::map<GroupKey, std::pair<std::vector<double>, std::vector<double>>> poe_values;
  for (const auto& [key, members] : groups) {
    const GroupKey pk{key.map, key.planner, 0};
    auto& [avg, task] = poe_values[pk];
    for (const TrialResult* t : members) {
      avg.push_back(t->poe_avg);
      task.push_back(t->poe_task);
    }
  }
  for (const auto& [key, values] : poe_values) {
    PlannerPoe p;
    p.map = key.map;
    p.planner = key.planner;
    p.trials = static_cast<int>(values.first.size());
    p.poe_avg = describe(values.first);
    p.poe_task = describe(values.second);
    out.poe.push_back(std::move(p));
  }

  // Totals.
  Totals& tot = out.totals;
  tot.trials = static_cast<int>(trials.size());
  std::vector<TrialResult> ordered = trials;
  std::sort(ordered.begin(), ordered.end(), trial_order_less);
  for (const auto& t : ordered) {
    tot.maps.push_back(t.map);
    tot.planners.push_back(t.planner);
    tot.fleet_sizes.push_back(t.robots);
    tot.seeds.push_back(t.seed);
    tot.durations_s.push_back(t.duration_s);
    if (t.planner == kBaselinePlanner) {
      tot.collisions_naive += t.collisions_total();
    } else {
      tot.collisions_other += t.collisions_total();
      if (t.collisions_total() > 0) tot.collision_trials.push_back(t);
    }
    tot.deadlocks_detected += t.deadlocks_detected;
    tot.deadlocks_resolved += t.deadlocks_resolved;
    if (t.deadlocks_resolved < t.deadlocks_detected) tot.unresolved_trials.push_back(t);
  }
  tot.maps = sorted_unique(std::move(tot.maps));
  tot.fleet_sizes = sorted_unique(std::move(tot.fleet_sizes));
  tot.seeds = sorted_unique(std::move(tot.seeds));
  tot.durations_s = sorted_unique(std::move(tot.durations_s));
  std::vector<std::string> planners = sorted_unique(std::move(tot.planners));
  std::sort(planners.begin(), planners.end(),
            [](const std::string& a, const std::string& b) { return paper_order_less(a, b); });
  tot.planners = std::move(planners);
  return out;
}

// ---- summary.md ----------------------------------------------------------------------------

std::string render_summary_md(const Summary& s) {
  const Totals& tot = s.totals;
  std::string md;
  auto line = [&md](std::string_view text = {}) {
    md += text;
    md += '\n';
  };

  line("# Experiment summary");
  line();
  std::vector<std::string> durations;
  for (double d : tot.durations_s) durations.push_back(fmt::format("{:g} s", d));
  line(fmt::format(
      "Generated by `mrpp aggregate` from {} trials. Map{}: {}. Trial length: {}. "
      "Intervals are two-sided 95% confidence intervals over seeds (Student t, df = n − 1); "
      "`± —` means a single seed.",
      tot.trials, tot.maps.size() == 1 ? "" : "s", fmt::format("`{}`", fmt::join(tot.maps, "`, `")),
      fmt::join(durations, ", ")));
  line();
  line(fmt::format(
      "**Trials:** {} · **seeds:** {} ({}) · **fleet sizes:** {} · **collisions, non-naive "
      "planners:** {} · **collisions, naive (not checked, by design):** {} · **deadlocks:** {} "
      "detected, {} resolved",
      tot.trials, tot.seeds.size(), seed_list(tot.seeds), int_list(tot.fleet_sizes),
      tot.collisions_other, tot.collisions_naive, tot.deadlocks_detected, tot.deadlocks_resolved));
  line();
  if (!tot.collision_trials.empty()) {
    line(fmt::format(
        "> **⚠ COLLISIONS: {} collisions in {} trial(s) of planners that must be collision-free. "
        "These results are not valid until this is fixed.**",
        tot.collisions_other, tot.collision_trials.size()));
    line(">");
    for (const auto& t : tot.collision_trials) {
      line(fmt::format("> - {}: {} node, {} edge, {} crossing", trial_label(t), t.collisions_node,
                       t.collisions_edge, t.collisions_crossing));
    }
    line();
  }
  if (!tot.unresolved_trials.empty()) {
    line(fmt::format("> **Warning: {} trial(s) ended with unresolved deadlocks:**",
                     tot.unresolved_trials.size()));
    line(">");
    for (const auto& t : tot.unresolved_trials) {
      line(fmt::format("> - {}: {} detected, {} resolved", trial_label(t), t.deadlocks_detected,
                       t.deadlocks_resolved));
    }
    line();
  }
  if (tot.durations_s.size() > 1) {
    line(
        "> **Warning: trials of different lengths are mixed; throughput is per trial, so compare "
        "like with like.**");
    line();
  }

  const std::vector<FleetKnee> knees = fleet_knees(s.groups);
  for (const std::string& map : tot.maps) {
    std::vector<int> sizes;
    std::vector<std::string> planners;
    for (const auto& g : s.groups) {
      if (g.map != map) continue;
      sizes.push_back(g.robots);
      if (planners.empty() || planners.back() != g.planner) planners.push_back(g.planner);
    }
    sizes = sorted_unique(std::move(sizes));
    auto group = [&](const std::string& planner, int robots) -> const GroupSummary* {
      for (const auto& g : s.groups) {
        if (g.map == map && g.planner == planner && g.robots == robots) return &g;
      }
      return nullptr;
    };
    auto cell = [&](const std::string& planner, int robots) -> const RelativeThroughput* {
      for (const auto& r : s.relative) {
        if (r.map == map && r.planner == planner && r.robots == robots) return &r;
      }
      return nullptr;
    };
    auto header = [&](std::string_view first, std::string_view last) {
      std::string h = fmt::format("| {} |", first);
      std::string rule = "|---|";
      for (int n : sizes) {
        h += fmt::format(" {} |", n);
        rule += "--:|";
      }
      if (!last.empty()) {
        h += fmt::format(" {} |", last);
        rule += "--:|";
      }
      line(h);
      line(rule);
    };

    line(fmt::format("## Map `{}`", map));
    line();

    // Table II.
    line("### Throughput as % of Naive planner for different fleet size (paper Table II)");
    line();
    bool any_ratio = false;
    bool any_unpaired = false;
    bool any_paper = false;
    for (const auto& r : s.relative) {
      if (r.map != map) continue;
      any_ratio = any_ratio || r.method == RelativeMethod::kRatioOfMeans;
      any_unpaired = any_unpaired || (r.method == RelativeMethod::kPaired && r.unpaired > 0);
      any_paper = any_paper || r.paper.has_value();
    }
    {
      std::string h = "| Planner | |";
      std::string rule = "|---|---|";
      for (int n : sizes) {
        h += fmt::format(" {} |", n);
        rule += "--:|";
      }
      h += " Range |";
      rule += "--:|";
      line(h);
      line(rule);
    }
    for (const auto& planner : planners) {
      if (planner == kBaselinePlanner) continue;
      std::string row = fmt::format("| {} | ours |", display_name(planner));
      for (int n : sizes) {
        const RelativeThroughput* r = cell(planner, n);
        std::string c = r ? mean_ci(r->percent, 1) : std::string(kDash);
        if (r && r->method == RelativeMethod::kRatioOfMeans) c += " †";
        if (r && r->method == RelativeMethod::kPaired && r->unpaired > 0) c += " ‡";
        row += fmt::format(" {} |", c);
      }
      std::string range(kDash);
      for (const auto& pr : s.ranges) {
        if (pr.map == map && pr.planner == planner) {
          range = fmt::format("{:.0f}–{:.0f}", pr.min, pr.max);
        }
      }
      row += fmt::format(" {} |", range);
      line(row);
      bool has_paper = false;
      double pmin = 1e300;
      double pmax = -1e300;
      std::string prow = "| | paper |";
      for (int n : sizes) {
        auto p = paper_table2_percent(planner, n);
        if (p) {
          has_paper = true;
          pmin = std::min(pmin, *p);
          pmax = std::max(pmax, *p);
        }
        prow += fmt::format(" {} |", p ? fmt::format("{:.2f}", *p) : std::string(kDash));
      }
      prow += fmt::format(
          " {} |", has_paper ? fmt::format("{:.0f}–{:.0f}", pmin, pmax) : std::string(kDash));
      if (has_paper) line(prow);
    }
    line();
    line(
        "- Cells: mean ± 95% CI over seeds of 100 × throughput(planner, seed) / throughput(Naive, "
        "same seed) (paired by seed). Range: min–max of the row's means.");
    if (any_ratio) {
      line(
          "- † ratio of means: no seed of this planner had a Naive trial with the same seed, so "
          "the cell is 100 × mean(planner) / mean(Naive); CI by the delta method.");
    }
    if (any_unpaired) {
      line(
          "- ‡ some seeds of this planner had no Naive trial with the same seed (or Naive "
          "completed no task) and were left out; see summary.json `unpaired`.");
    }
    if (any_paper) {
      line(
          "- paper: Table II of the paper (Kent strawberry farm, one-hour trials), for "
          "comparison.");
    }
    line();

    // Absolute throughput.
    line("### Throughput (tasks completed per trial)");
    line();
    header("Planner", "");
    for (const auto& planner : planners) {
      std::string row = fmt::format("| {} |", display_name(planner));
      for (int n : sizes) {
        const GroupSummary* g = group(planner, n);
        row += fmt::format(" {} |", g ? mean_ci(g->throughput, 1) : std::string(kDash));
      }
      line(row);
    }
    line();

    // Fleet-size advice.
    line("### Fleet size (knee of the throughput curve)");
    line();
    line(fmt::format(
        "Knee: the smallest fleet whose mean throughput is at least {:.0f} % of the planner's best "
        "mean on this map, so adding robots beyond the knee buys under {:.0f} % of the best "
        "throughput. Throughput in tasks per hour, mean over seeds.",
        100.0 * kKneeFraction, 100.0 * (1.0 - kKneeFraction)));
    line();
    line("| Planner | Knee (robots) | Throughput at knee | Best (robots) | Best throughput |");
    line("|---|--:|--:|--:|--:|");
    for (const FleetKnee& k : knees) {
      if (k.map != map) continue;
      line(fmt::format("| {} | {} | {:.1f} | {} | {:.1f} |", display_name(k.planner), k.knee_robots,
                       k.knee_tasks_per_hour, k.best_robots, k.best_tasks_per_hour));
    }
    line();

    // POE per planner.
    line("### POE_avg per planner (all fleet sizes pooled)");
    line();
    line(
        "POE_avg = Σ executed distance / Σ optimal distance over a trial's tasks (paper eq. 2); "
        "POE_task = mean over tasks of executed / optimal (eq. 1). 1.0 is optimal.");
    line();
    line("| Planner | Trials | POE_avg | Median | Min–max | POE_task |");
    line("|---|--:|--:|--:|--:|--:|");
    for (const auto& p : s.poe) {
      if (p.map != map) continue;
      const std::string minmax = p.poe_avg.n == 0
                                     ? std::string(kDash)
                                     : fmt::format("{:.3f}–{:.3f}", p.poe_avg.min, p.poe_avg.max);
      line(fmt::format("| {} | {} | {} | {} | {} | {} |", display_name(p.planner), p.trials,
                       mean_ci(p.poe_avg, 3), fixed_or_dash(p.poe_avg.median, 3), minmax,
                       mean_ci(p.poe_task, 3)));
    }
    line();

    // Every group: one column per distinct TrialField::column, in table order.
    line("### Per planner and fleet size");
    line();
    std::vector<std::string_view> columns;
    for (const TrialField& f : kTrialFields) {
      if (f.aggregation == Aggregation::kKey || f.column.empty()) continue;
      if (std::find(columns.begin(), columns.end(), f.column) == columns.end())
        columns.push_back(f.column);
    }
    std::string head = "| Planner | Robots | Seeds |";
    std::string rule = "|---|--:|--:|";
    for (std::string_view c : columns) {
      head += fmt::format(" {} |", c);
      rule += "--:|";
    }
    line(head);
    line(rule);
    for (const auto& g : s.groups) {
      if (g.map != map) continue;
      std::string row =
          fmt::format("| {} | {} | {} |", display_name(g.planner), g.robots, g.seeds.size());
      for (std::string_view c : columns) {
        std::vector<std::string> parts;
        for (const GroupValue& v : g.values) {
          if (v.field->column != c) continue;
          if (v.field->aggregation == Aggregation::kMeanCi) {
            parts.push_back(mean_ci(v.stat, v.field->decimals));
          } else if (v.field->integer_aggregate()) {
            parts.push_back(fmt::format("{:.0f}", v.value));
          } else {
            parts.push_back(fixed_or_dash(v.value, v.field->decimals));
          }
        }
        const bool spaced = c.find(" / ") != std::string_view::npos;
        row += fmt::format(" {} |", fmt::join(parts, spaced ? " / " : "/"));
      }
      line(row);
    }
    line();
  }
  return md;
}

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

// ---- figures -------------------------------------------------------------------------------

fs::path find_plot_script() {
  constexpr const char* kScript = "plot_figures.py";
  std::vector<fs::path> candidates;
  fs::path exe_dir;
  try {
    exe_dir = files::running_executable().parent_path();
  } catch (const files::FileError&) {
    // Only the source tree's copy is left to try.
  }
  if (!exe_dir.empty()) {
    candidates.push_back(exe_dir / kScript);
    candidates.push_back(exe_dir / "scripts" / kScript);
    candidates.push_back(exe_dir / ".." / "share" / "mrpp" / "scripts" / kScript);
  }
#ifdef MRPP_SCRIPTS_DIR
  candidates.push_back(fs::path(MRPP_SCRIPTS_DIR) / kScript);
#endif
  for (const auto& c : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(c, ec)) return c.lexically_normal();
  }
  std::vector<std::string> names;
  names.reserve(candidates.size());
  for (const auto& c : candidates) names.push_back(c.lexically_normal().string());
  throw Error(
      fmt::format("draw figures: {} not found (looked in: {})", kScript, fmt::join(names, ", ")));
}

void draw_figures(const fs::path& summary_json, const fs::path& trials_csv, const fs::path& out_dir,
                  const fs::path& python) {
  std::error_code ec;
  if (!fs::exists(python, ec) || access(python.c_str(), X_OK) != 0) {
    throw Error(fmt::format(
        "draw figures: {} not found; install python3 and python3-matplotlib (apt-get install -y "
        "python3-matplotlib), or skip the figures (mrpp aggregate --no-plots)",
        python.string()));
  }
  const fs::path script = find_plot_script();
  files::ProcessOptions run;
  run.merge_stderr = true;
  files::ProcessResult r;
  try {
    r = files::run_process({python.string(), script.string(), summary_json.string(),
                            trials_csv.string(), out_dir.string()},
                           run);
  } catch (const files::FileError& e) {
    throw Error(fmt::format("draw figures: {}", e.what()));
  }
  const std::string& output = r.out;
  const int code = r.signal != 0 ? 128 + r.signal : r.exit_code;
  // plot_figures.py exits 3 when matplotlib cannot be imported.
  if (code == 3) {
    throw Error(fmt::format(
        "draw figures: matplotlib is not installed for {} (apt-get install -y python3-matplotlib), "
        "or skip the figures (mrpp aggregate --no-plots)",
        python.string()));
  }
  if (code != 0) {
    const std::string why = last_line(output);
    throw Error(fmt::format("draw figures: {} failed (exit {}){}{}", script.string(), code,
                            why.empty() ? "" : ": ", text::one_line(why, 300)));
  }
  for (std::string_view f : kFigureFiles) {
    if (!fs::is_regular_file(out_dir / f, ec) || fs::file_size(out_dir / f, ec) == 0) {
      throw Error(fmt::format("draw figures: {} did not write {}", script.string(),
                              (out_dir / f).string()));
    }
  }
}

// ---- aggregate -----------------------------------------------------------------------------

AggregateReport aggregate(const AggregateOptions& opt, const ProgressFn& progress) {
  auto say = [&](const std::string& msg) {
    if (progress) progress(msg);
  };
  if (opt.inputs.empty()) throw Error("aggregate: no input directory or file given");
  if (opt.out_dir.empty()) throw Error("aggregate: no output directory given");
  const fs::path out = opt.out_dir;
  std::error_code ec;
  if (fs::exists(out, ec) && !fs::is_directory(out, ec)) {
    throw Error(fmt::format("{}: exists and is not a directory", out.string()));
  }

  AggregateReport report;
  std::vector<SourcedTrial> sourced = collect_trials(
      opt.inputs, {out / "trials.csv", out / "summary.json", out / files::kManifestName},
      &report.collected);
  say(fmt::format(
      "read {} trials from {} files{}", sourced.size(), report.collected.files_read.size(),
      report.collected.files_ignored.empty()
          ? std::string()
          : fmt::format(" ({} other JSON files ignored)", report.collected.files_ignored.size())));
  if (sourced.empty()) {
    std::vector<std::string> names;
    for (const auto& p : opt.inputs) names.push_back(p.string());
    throw Error(fmt::format("aggregate: no trials found in {}", fmt::join(names, ", ")));
  }
  std::vector<TrialResult> trials;
  trials.reserve(sourced.size());
  for (auto& st : sourced) trials.push_back(std::move(st.trial));
  AggregateReport written = write_outputs(std::move(trials), out, opt.plots, progress);
  written.collected = std::move(report.collected);
  return written;
}

AggregateReport write_outputs(std::vector<TrialResult> trials, const fs::path& out, bool plots,
                              const ProgressFn& progress) {
  auto say = [&](const std::string& msg) {
    if (progress) progress(msg);
  };
  AggregateReport report;
  std::error_code ec;
  std::sort(trials.begin(), trials.end(), trial_order_less);
  report.summary = summarize(trials);
  std::ostringstream csv;
  write_trials_csv(csv, trials);
  const std::string md = render_summary_md(report.summary);
  const std::string js = summary_to_json(report.summary).dump(2) + "\n";

  fs::create_directories(out, ec);
  if (ec) throw Error(fmt::format("{}: cannot create: {}", out.string(), ec.message()));
  // Everything is made in a private staging folder inside OUT first, then committed as one set
  // (files::commit_outputs: OUT/manifest.json, written last, marks the set complete).
  files::StagingDir staging(out, "mrpp-aggregate");
  std::vector<std::string> names{"trials.csv", "summary.md", "summary.json"};
  files::write_file(staging.file("trials.csv"), csv.str(), "trials.csv");
  files::write_file(staging.file("summary.md"), md, "summary.md");
  files::write_file(staging.file("summary.json"), js, "summary.json");
  if (plots) {
    say("drawing figures");
    for (std::string_view f : kFigureFiles) (void)staging.file(f);
    draw_figures(staging.path() / "summary.json", staging.path() / "trials.csv", staging.path());
    for (std::string_view f : kFigureFiles) names.emplace_back(f);
  }
  files::commit_outputs(staging, out, names);
  for (const auto& f : names) report.written.push_back(out / f);
  report.written.push_back(out / files::kManifestName);
  say(fmt::format("wrote {} files and {} to {}", names.size(), files::kManifestName, out.string()));
  return report;
}

}  // namespace mrpp::experiment
