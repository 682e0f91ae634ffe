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
struct TrialResult {
  std::string map;      ///< map name (or file stem)
  std::string planner;  ///< planner registry name, e.g. "fragment-space-time"
  int robots = 0;       ///< fleet size
  std::uint64_t seed = 0;
  double duration_s = 0.0;      ///< simulated trial length, seconds
  int throughput = 0;           ///< tasks completed within duration_s
  double poe_task = 0.0;        ///< mean over tasks of d_exec / d_opt (paper eq. 1), >= 1
  double poe_avg = 0.0;         ///< sum d_exec / sum d_opt over tasks (paper eq. 2), >= 1
  int collisions_node = 0;      ///< two robots on one node at once
  int collisions_edge = 0;      ///< two robots on one edge (either direction) at once
  int collisions_crossing = 0;  ///< two robots on crossing edges at once
  int deadlocks_detected = 0;
  int deadlocks_resolved = 0;
  double longest_stuck_s = 0.0;  ///< longest time any robot waited without moving, seconds
  int robots_stuck_at_end = 0;   ///< robots idle with a goal for over 300 s when the run ended
  double plan_us_p50 = 0.0;      ///< median planner call time, microseconds (wall clock)
  double plan_us_p95 = 0.0;      ///< 95th percentile planner call time, microseconds
  double wall_s = 0.0;           ///< wall-clock time the whole trial took to simulate, seconds

  int collisions_total() const { return collisions_node + collisions_edge + collisions_crossing; }
};

/// The trials.csv header, in column order. Also the keys of the per-trial JSON object.
inline constexpr std::array<std::string_view, 18> kTrialColumns{
    "map",
    "planner",
    "robots",
    "seed",
    "duration_s",
    "throughput",
    "poe_task",
    "poe_avg",
    "collisions_node",
    "collisions_edge",
    "collisions_crossing",
    "deadlocks_detected",
    "deadlocks_resolved",
    "longest_stuck_s",
    "robots_stuck_at_end",
    "plan_us_p50",
    "plan_us_p95",
    "wall_s",
};

/// Value of the "format" key that marks a JSON file as one trial.
inline constexpr std::string_view kTrialJsonFormat = "mrpp-trial";
inline constexpr int kTrialJsonVersion = 1;

/// Writes the header row and one row per trial ("\n" line ends; doubles in shortest round-trip
/// form). Throws mrpp::Error for a map or planner name holding a line break.
void write_trials_csv(std::ostream& out, const std::vector<TrialResult>& trials);

/// Reads what write_trials_csv writes. Strict: the header must be exactly kTrialColumns, every
/// row must have 18 fields, numbers must parse completely and be in range (robots >= 1, counts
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
