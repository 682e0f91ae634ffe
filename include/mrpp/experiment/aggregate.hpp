#pragma once
// Aggregation of trial results into the paper's tables and figures (Section IV):
//   * per (map, planner, fleet size) group: seeds, mean and 95% confidence interval of throughput,
//     POE_avg and POE_task;
//   * Table II: throughput as % of the naive planner per fleet size, paired by seed where
//     possible, with the min-max range of the per-fleet-size means per planner;
//   * summary.md (for people), summary.json (for programs; schema in docs/experiments.md);
//   * the three figures, drawn by scripts/plot_figures.py from summary.json (every statistic and
//     label) and trials.csv (the per-trial points only).
// Nothing here prints; `aggregate` reports progress through a callback.

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "mrpp/experiment/trials.hpp"

namespace mrpp::experiment {

// ---- statistics ----------------------------------------------------------------------------

/// The 0.975 quantile of Student's t with `df` degrees of freedom, i.e. the factor of a two-sided
/// 95% confidence interval. Tabulated for df 1..30; df > 30 gives the normal value 1.959964.
/// df < 1 gives NaN.
double t_quantile_95(int df);

/// Descriptive statistics of a sample. NaN inputs are skipped (a trial with no completed task
/// has no POE); `n` counts the values used.
struct Stat {
  int n = 0;
  double mean = std::numeric_limits<double>::quiet_NaN();    ///< NaN when n == 0
  double sd = std::numeric_limits<double>::quiet_NaN();      ///< sample sd (n - 1); NaN if n < 2
  std::optional<double> ci95;                                ///< half-width; none when n < 2
  double min = std::numeric_limits<double>::quiet_NaN();     ///< NaN when n == 0
  double max = std::numeric_limits<double>::quiet_NaN();     ///< NaN when n == 0
  double median = std::numeric_limits<double>::quiet_NaN();  ///< NaN when n == 0
};

/// mean, sd, min, max, median and the t-based 95% CI half-width t_quantile_95(n-1) * sd / sqrt(n).
Stat describe(std::span<const double> values);

// ---- the summary ---------------------------------------------------------------------------

/// One trial field combined over a group's trials, as its TrialField::aggregation says.
struct GroupValue {
  const TrialField* field = nullptr;
  Stat stat;           ///< kMeanCi fields
  double value = 0.0;  ///< the other aggregations (an integer when field->integer_aggregate())
};

/// All trials of one (map, planner, fleet size).
struct GroupSummary {
  std::string map;
  std::string planner;  ///< registry name
  int robots = 0;
  std::vector<std::uint64_t> seeds;  ///< sorted
  /// Every non-key field of kTrialFields, in its order.
  std::vector<GroupValue> values;
  /// The paper's statistics, for Table II (also in `values`).
  Stat throughput;  ///< tasks per trial
  Stat poe_avg;
  Stat poe_task;

  /// The aggregate whose TrialField::group_name is `name` ("runs_stuck_at_end", "wall_s");
  /// throws mrpp::Error for an unknown name or a kMeanCi field.
  double value(std::string_view name) const;
};

/// How a Table II cell was computed.
enum class RelativeMethod {
  kPaired,        ///< mean and CI over seeds of 100 * planner(seed) / naive(seed)
  kRatioOfMeans,  ///< 100 * mean(planner) / mean(naive); no seed of the planner had a naive twin
  kUnavailable,   ///< no naive trial (or naive mean 0) for this map and fleet size
};
/// "paired", "ratio_of_means", "unavailable".
std::string_view to_string(RelativeMethod m);

/// One Table II cell: throughput of `planner` as % of naive at one fleet size.
struct RelativeThroughput {
  std::string map;
  std::string planner;
  int robots = 0;
  RelativeMethod method = RelativeMethod::kUnavailable;
  /// Paired: statistics of the per-seed percentages (n = pairs).
  /// Ratio of means: mean = the ratio in %, n = planner seeds, ci95 by the delta method with
  /// df = min(n_planner, n_naive) - 1 (none if either has fewer than 2 seeds).
  Stat percent;
  int unpaired = 0;             ///< planner seeds left out of a paired cell (no usable naive twin)
  std::optional<double> paper;  ///< the paper's Table II value, if it has this cell
};

/// Spread of a planner's Table II row: min and max of the per-fleet-size mean %, as the paper's
/// "87-96".
struct PlannerRange {
  std::string map;
  std::string planner;
  double min = 0.0;  ///< %
  double max = 0.0;  ///< %
  std::vector<int> fleet_sizes;
};

/// POE of one planner pooled over every fleet size (the paper's POE distribution figure).
struct PlannerPoe {
  std::string map;
  std::string planner;
  int trials = 0;
  Stat poe_avg;
  Stat poe_task;
};

/// Whole-run counts, for the sanity line of summary.md.
struct Totals {
  int trials = 0;
  std::vector<std::string> maps;      ///< sorted
  std::vector<std::string> planners;  ///< paper order
  std::vector<int> fleet_sizes;       ///< sorted
  std::vector<std::uint64_t> seeds;   ///< sorted, distinct over all trials
  std::vector<double> durations_s;    ///< distinct trial lengths, sorted
  long long collisions_naive = 0;     ///< expected: naive ignores other robots
  long long collisions_other = 0;     ///< must be 0
  long long deadlocks_detected = 0;
  long long deadlocks_resolved = 0;
  std::vector<TrialResult> collision_trials;   ///< non-naive trials with a collision
  std::vector<TrialResult> unresolved_trials;  ///< trials with deadlocks_resolved < detected
};

struct Summary {
  std::vector<GroupSummary> groups;          ///< by map, paper order, robots
  std::vector<RelativeThroughput> relative;  ///< non-naive groups, same order
  std::vector<PlannerRange> ranges;          ///< non-naive planners with a defined cell
  std::vector<PlannerPoe> poe;               ///< every planner, paper order
  Totals totals;
};

/// Fleet-size advice: the knee of one planner's throughput curve on one map.
struct FleetKnee {
  std::string map;
  std::string planner;
  int knee_robots = 0;                    ///< smallest fleet with mean >= kKneeFraction * best
  double knee_tasks_per_hour = 0.0;       ///< mean over seeds at the knee
  int best_robots = 0;                    ///< smallest fleet with the highest mean
  double best_tasks_per_hour = 0.0;       ///< the highest mean
  double threshold_tasks_per_hour = 0.0;  ///< kKneeFraction * best_tasks_per_hour
};
/// A fleet within this fraction of the best mean throughput counts as saturated.
inline constexpr double kKneeFraction = 0.95;

/// One knee per (map, planner) of `groups` (in their order: map, paper order), from each group's
/// mean throughput in tasks per hour (mean tasks per trial * 3600 / mean trial length). Groups
/// with no throughput value are skipped.
std::vector<FleetKnee> fleet_knees(const std::vector<GroupSummary>& groups);

/// Groups and summarises `trials` (which must not hold two trials with the same map, planner,
/// robots and seed; throws mrpp::Error otherwise).
Summary summarize(const std::vector<TrialResult>& trials);

/// summary.md: Table II (ours beside the paper's), absolute throughput, the fleet-size knee per
/// planner, POE per planner, a
/// per-group table and the sanity counts (collisions of non-naive planners flagged loudly).
std::string render_summary_md(const Summary& s);

/// Value of summary.json's "format" key.
inline constexpr std::string_view kSummaryJsonFormat = "mrpp-summary";
inline constexpr int kSummaryJsonVersion = 1;
/// summary.json; schema in docs/experiments.md. Undefined numbers (NaN, missing CI) are null.
nlohmann::json summary_to_json(const Summary& s);

// ---- the paper's Table II ------------------------------------------------------------------

struct PaperTable2Row {
  std::string_view planner;       ///< registry name
  std::array<double, 6> percent;  ///< % of naive at kPaperFleetSizes
};
inline constexpr std::array<int, 6> kPaperFleetSizes{5, 6, 7, 8, 9, 10};
/// Table II of the paper, copied as printed (Kent strawberry farm map, one-hour trials).
inline constexpr std::array<PaperTable2Row, 6> kPaperTable2{{
    {"pp-name", {54.3, 50.45, 46.15, 50.00, 44.13, 47.62}},
    {"pp-shortest-route", {63.98, 56.70, 58.30, 51.09, 58.01, 50.34}},
    {"pp-task-start", {67.74, 60.27, 59.51, 45.65, 41.28, 49.66}},
    {"pbs", {51.08, 37.95, 37.65, 39.13, 21.00, 31.63}},
    {"fragment-space-only", {91.4, 84.82, 87.04, 84.06, 81.49, 77.89}},
    {"fragment-space-time", {95.7, 87.05, 91.09, 92.39, 88.26, 95.92}},
}};
/// The paper's value for (planner, fleet size), if Table II has it.
std::optional<double> paper_table2_percent(std::string_view planner, int robots);

// ---- figures -------------------------------------------------------------------------------

/// The files draw_figures writes (PNG and SVG of each of the paper's three figures).
inline constexpr std::array<std::string_view, 6> kFigureFiles{
    "fig_throughput_vs_poe.png", "fig_throughput_vs_poe.svg",    "fig_poe_distribution.png",
    "fig_poe_distribution.svg",  "fig_throughput_vs_robots.png", "fig_throughput_vs_robots.svg",
};

/// Where plot_figures.py is: next to the running binary (same folder, "scripts/" below it, or
/// "../share/mrpp/scripts/"), else the source tree's scripts/ folder (MRPP_SCRIPTS_DIR). Throws
/// mrpp::Error if none exists.
std::filesystem::path find_plot_script();

/// Runs `python plot_figures.py summary_json trials_csv out_dir`, writing kFigureFiles into
/// out_dir. Throws mrpp::Error with one clear line when python or its matplotlib is missing or the
/// script fails.
void draw_figures(const std::filesystem::path& summary_json,
                  const std::filesystem::path& trials_csv, const std::filesystem::path& out_dir,
                  const std::filesystem::path& python = "/usr/bin/python3");

// ---- the whole `mrpp aggregate` ------------------------------------------------------------

struct AggregateOptions {
  std::vector<std::filesystem::path> inputs;  ///< directories and/or files (see collect_trials)
  std::filesystem::path out_dir;              ///< created if missing
  bool plots = true;
};

struct AggregateReport {
  CollectReport collected;
  Summary summary;
  std::vector<std::filesystem::path> written;  ///< final paths, in OUT
};

/// Progress messages, one line each, no trailing newline.
using ProgressFn = std::function<void(std::string_view)>;

/// Collects the trials in `opt.inputs` (OUT/trials.csv and OUT/summary.json are outputs, never
/// inputs), writes OUT/trials.csv (sorted by map, paper order, robots, seed), OUT/summary.md,
/// OUT/summary.json and, if `opt.plots`, the figures. Everything is produced in a hidden staging
/// folder inside OUT first and renamed into place only once all of it succeeded: on error no
/// file in OUT is touched. Throws mrpp::Error.
AggregateReport aggregate(const AggregateOptions& opt, const ProgressFn& progress = {});

/// The output half of `aggregate`, for trials already in memory (what `mrpp experiment` ran):
/// sorts them, summarises them once and writes OUT/trials.csv, summary.md, summary.json and, if
/// `plots`, the figures, as one set (see aggregate), together with `extra` files (name, text)
/// the caller made beside the trials (noise.csv). `collected` stays empty.
struct ExtraOutput {
  std::string name;
  std::string text;
};
AggregateReport write_outputs(std::vector<TrialResult> trials, const std::filesystem::path& out,
                              bool plots, const ProgressFn& progress = {},
                              const std::vector<ExtraOutput>& extra = {});

}  // namespace mrpp::experiment
