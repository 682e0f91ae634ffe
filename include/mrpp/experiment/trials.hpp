#pragma once
// One simulated trial's outcome (paper Section IV) and its two file forms:
//   * trials.csv: one row per trial, a fixed header (kTrialColumns), RFC 4180 quoting;
//   * a per-trial JSON object, {"format": "mrpp-trial", "version": 1, <the same keys>}.
// Column meanings and units are documented in docs/experiments.md.
// Readers are strict: any malformed input throws mrpp::Error naming the source and line.

#include <array>
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace mrpp::experiment {

/// The measured outcome of one trial: one map, one planner, one fleet size, one seed.
/// POE values are NaN when the trial completed no task (written "nan" in CSV, null in JSON).
/// Every member is described once, in kTrialFields below; the files, the checks and the
/// aggregation all follow that table.
struct TrialResult {
  std::string map;
  std::string planner;
  int robots = 0;
  std::uint64_t seed = 0;
  double duration_s = 0.0;
  int throughput = 0;
  double poe_task = 0.0;
  double poe_avg = 0.0;
  int collisions_node = 0;
  int collisions_edge = 0;
  int collisions_crossing = 0;
  int deadlocks_detected = 0;
  int deadlocks_resolved = 0;
  double longest_stuck_s = 0.0;
  int robots_stuck_at_end = 0;
  double longest_task_s = 0.0;
  double longest_task_x_optimal = 0.0;
  double oldest_open_task_s = 0.0;
  int tasks_open_over_600s = 0;
  double task_p95_s = 0.0;
  double plan_us_p50 = 0.0;
  double plan_us_p95 = 0.0;
  double wall_s = 0.0;
  // What execution noise cost (all 0, and throughput_without_noise == throughput, without noise).
  int throughput_without_noise = 0;
  double throughput_loss = 0.0;
  double delay_time_s = 0.0;
  int tasks_lost = 0;
  double late_wait_s = 0.0;

  int collisions_total() const { return collisions_node + collisions_edge + collisions_crossing; }
};

/// How a trial field is stored and what values it may take.
enum class FieldType {
  kText,         ///< a non-empty string
  kCount,        ///< an integer >= 0
  kSeed,         ///< an unsigned 64-bit integer
  kNumber,       ///< a finite number >= 0
  kRatio,        ///< a finite number >= 0, or NaN when undefined ("nan" in CSV, null in JSON)
  kSignedRatio,  ///< as kRatio, but may be negative (a loss that is a gain)
};

/// How summarize() combines a field over the trials of one (map, planner, fleet size).
enum class Aggregation {
  kKey,           ///< identifies the group or the trial (map, planner, robots, seed)
  kMeanCi,        ///< mean, sd, 95% CI, min, max, median (a Stat)
  kMean,          ///< mean over trials
  kSum,           ///< summed over trials
  kMax,           ///< worst (largest) trial
  kTrialsAbove0,  ///< number of trials whose value is > 0
};

/// One column of trials.csv and one key of the trial JSON. Exactly one of the member pointers is
/// set, the one that matches `type` (kText: text, kCount: count, kSeed: seed, else number).
struct TrialField {
  std::string_view name;
  FieldType type;
  Aggregation aggregation;
  std::string_view description;  ///< meaning and unit, for people
  std::string_view group_name;   ///< its key in summary.json groups (usually `name`)
  std::string_view column;       ///< summary.md per-group column; equal ones share a cell
  int decimals;                  ///< summary.md decimals for non-integer aggregates
  std::string TrialResult::*text = nullptr;
  int TrialResult::*count = nullptr;
  std::uint64_t TrialResult::*seed = nullptr;
  double TrialResult::*number = nullptr;

  /// The value as a double (NaN for text).
  double value(const TrialResult& t) const;
  /// Whether summarize()'s value of this field is an integer.
  bool integer_aggregate() const;
};

namespace detail {
constexpr TrialField field(std::string_view name, std::string TrialResult::*m,
                           std::string_view description) {
  return {name, FieldType::kText, Aggregation::kKey, description, name, {}, 0, m};
}
constexpr TrialField field(std::string_view name, std::uint64_t TrialResult::*m,
                           std::string_view description) {
  return {name, FieldType::kSeed, Aggregation::kKey, description, name, {}, 0, nullptr, nullptr, m};
}
constexpr TrialField field(std::string_view name, int TrialResult::*m, Aggregation how,
                           std::string_view description, std::string_view column,
                           std::string_view group_name = {}, int decimals = 1) {
  return {
      name,     FieldType::kCount, how, description, group_name.empty() ? name : group_name, column,
      decimals, nullptr,           m};
}
constexpr TrialField field(std::string_view name, double TrialResult::*m, FieldType type,
                           Aggregation how, std::string_view description, std::string_view column,
                           int decimals) {
  return {name, type, how, description, name, column, decimals, nullptr, nullptr, nullptr, m};
}
}  // namespace detail

/// The trial record, in trials.csv column order. docs/experiments.md lists the same table.
inline constexpr std::array<TrialField, 28> kTrialFields{{
    detail::field("map", &TrialResult::map, "map name (or file stem)"),
    detail::field("planner", &TrialResult::planner,
                  "planner registry name, e.g. fragment-space-time"),
    detail::field("robots", &TrialResult::robots, Aggregation::kKey, "fleet size (>= 1)", {}),
    detail::field("seed", &TrialResult::seed, "random seed of starts and tasks"),
    detail::field("duration_s", &TrialResult::duration_s, FieldType::kNumber, Aggregation::kMean,
                  "simulated trial length, s (> 0)", {}, 0),
    detail::field("throughput", &TrialResult::throughput, Aggregation::kMeanCi,
                  "tasks completed within duration_s", "Throughput"),
    detail::field("poe_task", &TrialResult::poe_task, FieldType::kRatio, Aggregation::kMeanCi,
                  "mean over tasks of executed / optimal distance (paper eq. 1)", "POE_task", 3),
    detail::field("poe_avg", &TrialResult::poe_avg, FieldType::kRatio, Aggregation::kMeanCi,
                  "sum executed / sum optimal distance over tasks (paper eq. 2)", "POE_avg", 3),
    detail::field("collisions_node", &TrialResult::collisions_node, Aggregation::kSum,
                  "two robots on one node at once", "Collisions n/e/c"),
    detail::field("collisions_edge", &TrialResult::collisions_edge, Aggregation::kSum,
                  "two robots on one edge (either direction) at once", "Collisions n/e/c"),
    detail::field("collisions_crossing", &TrialResult::collisions_crossing, Aggregation::kSum,
                  "two robots on crossing edges at once", "Collisions n/e/c"),
    detail::field("deadlocks_detected", &TrialResult::deadlocks_detected, Aggregation::kSum,
                  "deadlocks the planner reported", "Deadlocks det/res"),
    detail::field("deadlocks_resolved", &TrialResult::deadlocks_resolved, Aggregation::kSum,
                  "reported deadlocks after which every robot in them got closer to its goal",
                  "Deadlocks det/res"),
    detail::field("longest_stuck_s", &TrialResult::longest_stuck_s, FieldType::kNumber,
                  Aggregation::kMax,
                  "longest time a robot had a goal and got no closer to it (remaining route "
                  "distance not improved), s",
                  "Longest stuck (s)", 1),
    detail::field("robots_stuck_at_end", &TrialResult::robots_stuck_at_end,
                  Aggregation::kTrialsAbove0,
                  "robots no closer to their goal for over 300 s when the trial ended",
                  "Runs stuck at end", "runs_stuck_at_end"),
    detail::field("longest_task_s", &TrialResult::longest_task_s, FieldType::kNumber,
                  Aggregation::kMax, "longest completed task, from given to completed, s",
                  "Longest task (s)", 0),
    detail::field("longest_task_x_optimal", &TrialResult::longest_task_x_optimal,
                  FieldType::kNumber, Aggregation::kMax,
                  "that task's duration / its optimal time (fastest route time over the robot's "
                  "own edges from where it was given)",
                  "× optimal", 1),
    detail::field("oldest_open_task_s", &TrialResult::oldest_open_task_s, FieldType::kNumber,
                  Aggregation::kMax, "age of the oldest task still open when the trial ended, s",
                  "Oldest open (s)", 0),
    detail::field("tasks_open_over_600s", &TrialResult::tasks_open_over_600s, Aggregation::kMax,
                  "tasks open for over 600 s when the trial ended", "Open > 600 s"),
    detail::field("task_p95_s", &TrialResult::task_p95_s, FieldType::kNumber, Aggregation::kMean,
                  "95th percentile (nearest rank) of completed task durations, s", "Task p95 (s)",
                  0),
    detail::field("plan_us_p50", &TrialResult::plan_us_p50, FieldType::kNumber, Aggregation::kMean,
                  "median planner call time, µs (wall clock)", "Plan p50 / max p95 (µs)", 0),
    detail::field("plan_us_p95", &TrialResult::plan_us_p95, FieldType::kNumber, Aggregation::kMax,
                  "95th percentile planner call time, µs (wall clock)", "Plan p50 / max p95 (µs)",
                  0),
    detail::field("wall_s", &TrialResult::wall_s, FieldType::kNumber, Aggregation::kSum,
                  "wall-clock time the trial took to simulate, s", "Wall (s)", 1),
    // Execution noise (docs/noise.md). Last, so that a trials.csv written before them is the
    // prefix of the header and still reads (as trials without noise).
    detail::field("throughput_without_noise", &TrialResult::throughput_without_noise,
                  Aggregation::kSum,
                  "tasks completed by the same map, planner, fleet and seed with noise off "
                  "(= throughput for a trial without noise)",
                  {}),
    detail::field("throughput_loss", &TrialResult::throughput_loss, FieldType::kSignedRatio,
                  Aggregation::kMean,
                  "1 - throughput / throughput_without_noise (negative: a gain; nan when the "
                  "run without noise completed no task)",
                  {}, 3),
    detail::field("delay_time_s", &TrialResult::delay_time_s, FieldType::kNumber, Aggregation::kSum,
                  "robot-time lost to delays and speed noise: actual - nominal traversal time, "
                  "summed over robots, s",
                  {}, 0),
    detail::field("tasks_lost", &TrialResult::tasks_lost, Aggregation::kSum,
                  "open tasks of robots that broke down", {}),
    detail::field("late_wait_s", &TrialResult::late_wait_s, FieldType::kNumber, Aggregation::kSum,
                  "robot-time with a goal spent waiting because a late robot (overdue on an edge, "
                  "dwelling or broken) held the way, s",
                  {}, 0),
}};

/// How many leading fields a trial record had before the noise fields: a trials.csv with just
/// those columns, or a version-2 trial JSON, reads as trials without noise.
inline constexpr std::size_t kTrialFieldsBeforeNoise = 23;

/// The trials.csv header, in column order. Also the keys of the per-trial JSON object.
inline constexpr std::array<std::string_view, kTrialFields.size()> kTrialColumns = [] {
  std::array<std::string_view, kTrialFields.size()> names{};
  for (std::size_t i = 0; i < kTrialFields.size(); ++i) names[i] = kTrialFields[i].name;
  return names;
}();

/// The field named `name`, or null.
const TrialField* find_trial_field(std::string_view name);

/// Value of the "format" key that marks a JSON file as one trial.
inline constexpr std::string_view kTrialJsonFormat = "mrpp-trial";
inline constexpr int kTrialJsonVersion = 3;  ///< 2: the task-age fields; 3: the noise fields

/// Writes the header row and one row per trial ("\n" line ends; doubles in shortest round-trip
/// form). Throws mrpp::Error for a map or planner name holding a line break.
void write_trials_csv(std::ostream& out, const std::vector<TrialResult>& trials);

/// Reads what write_trials_csv writes. Strict: the header must be exactly kTrialColumns, every
/// row must have one field per column, numbers must parse completely and be in range (robots >= 1,
/// counts
/// >= 0, times >= 0); blank lines are skipped, "\r\n" is accepted. Errors are
/// mrpp::Error("<source>: line N: ...").
std::vector<TrialResult> read_trials_csv(std::istream& in, const std::string& source);

/// Checks the value ranges read_trials_csv checks; throws mrpp::Error("<where>: ...").
void validate_trial(const TrialResult& t, const std::string& where);

/// The per-trial JSON object, including "format" and "version".
void to_json(nlohmann::json& j, const TrialResult& t);
/// Inverse of to_json; throws mrpp::Error naming the bad key. Keys other than the ones to_json
/// writes are ignored (a runner may add its own).
void from_json(const nlohmann::json& j, TrialResult& t);
/// As from_json, with errors prefixed by `source` (a file path).
TrialResult trial_from_json(const nlohmann::json& j, const std::string& source);

/// A trial together with where it was read from ("runs/a.json", "x/trials.csv line 7").
struct SourcedTrial {
  TrialResult trial;
  std::string origin;
};

/// What collect_trials read and skipped.
struct CollectReport {
  std::vector<std::filesystem::path> files_read;     ///< trial JSON files and trials.csv files
  std::vector<std::filesystem::path> files_ignored;  ///< *.json files that are not trial files
};

/// Gathers trials from `inputs`. A directory is searched recursively (hidden entries skipped)
/// for files named "trials.csv" and for "*.json" files whose "format" is "mrpp-trial"; other
/// JSON files are listed in `report->files_ignored`. A file argument is read as CSV when it ends
/// in ".csv" and as trial JSON otherwise. Paths in `skip` (compared after weakly_canonical) are
/// never read: the caller's own output files. Trials come back in a deterministic order (files
/// sorted by path). Two trials with equal (map, planner, robots, seed) throw mrpp::Error naming
/// both origins; so do unreadable files and malformed contents.
std::vector<SourcedTrial> collect_trials(const std::vector<std::filesystem::path>& inputs,
                                         const std::vector<std::filesystem::path>& skip = {},
                                         CollectReport* report = nullptr);

}  // namespace mrpp::experiment
