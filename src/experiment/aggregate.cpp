// Statistics, grouping (summarize, fleet-size knees) and the whole `mrpp aggregate` / the output
// half of `mrpp experiment`.

#include <array>
#include <map>
#include <sstream>
#include <utility>

#include "experiment/aggregate_internal.hpp"
#include "mrpp/core/enum_names.hpp"
#include "mrpp/core/error.hpp"
#include "mrpp/io/files.hpp"

namespace mrpp::experiment {

using namespace detail;  // NOLINT(google-build-using-namespace): this area's own helpers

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
  static constexpr EnumName<RelativeMethod> kNames[] = {
      {RelativeMethod::kPaired, "paired"},
      {RelativeMethod::kRatioOfMeans, "ratio_of_means"},
      {RelativeMethod::kUnavailable, "unavailable"}};
  return enum_name(kNames, m, "unavailable");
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
                              const ProgressFn& progress, const std::vector<ExtraOutput>& extra) {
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
  for (const ExtraOutput& e : extra) {
    files::write_file(staging.file(e.name), e.text, e.name);
    names.push_back(e.name);
  }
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
