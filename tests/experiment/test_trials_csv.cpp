// Tests for the trial record's file forms: trials.csv (round trip, strict errors), the per-trial
// JSON object, and collecting trials from directories.

#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mrpp/core/error.hpp"
#include "mrpp/experiment/trials.hpp"
#include "support/temp_files.hpp"

namespace mrpp::experiment {
using mrpp::test::read_text;
using mrpp::test::TempDir;

namespace {

namespace fs = std::filesystem;

TrialResult sample_trial() {
  TrialResult t;
  t.map = "kent-farm";
  t.planner = "fragment-space-time";
  t.robots = 7;
  t.seed = 42;
  t.duration_s = 3600;
  t.throughput = 118;
  t.poe_task = 1.1734;
  t.poe_avg = 1.1523;
  t.collisions_node = 1;
  t.collisions_edge = 2;
  t.collisions_crossing = 3;
  t.deadlocks_detected = 4;
  t.deadlocks_resolved = 3;
  t.longest_stuck_s = 87.25;
  t.robots_stuck_at_end = 5;
  t.longest_task_s = 1500.5;
  t.longest_task_x_optimal = 6.25;
  t.oldest_open_task_s = 700.125;
  t.tasks_open_over_600s = 2;
  t.task_p95_s = 900.75;
  t.plan_us_p50 = 212.5;
  t.plan_us_p95 = 1833.0;
  t.wall_s = 12.75;
  t.throughput_without_noise = 125;
  t.throughput_loss = 0.056;
  t.delay_time_s = 310.5;
  t.tasks_lost = 3;
  t.late_wait_s = 12.25;
  return t;
}

void expect_same_double(double a, double b) {
  if (std::isnan(a)) {
    EXPECT_TRUE(std::isnan(b));
  } else {
    EXPECT_EQ(a, b);
  }
}

// Every field of the table, so a new field is compared without touching this test.
void expect_equal(const TrialResult& a, const TrialResult& b) {
  for (const TrialField& f : kTrialFields) {
    SCOPED_TRACE(std::string(f.name));
    if (f.type == FieldType::kText) {
      EXPECT_EQ(a.*f.text, b.*f.text);
    } else if (f.type == FieldType::kSeed) {
      EXPECT_EQ(a.*f.seed, b.*f.seed);
    } else {
      expect_same_double(f.value(a), f.value(b));
    }
  }
}

const std::string kHeader =
    "map,planner,robots,seed,duration_s,throughput,poe_task,poe_avg,collisions_node,"
    "collisions_edge,collisions_crossing,deadlocks_detected,deadlocks_resolved,longest_stuck_s,"
    "robots_stuck_at_end,longest_task_s,longest_task_x_optimal,oldest_open_task_s,"
    "tasks_open_over_600s,task_p95_s,plan_us_p50,plan_us_p95,wall_s,throughput_without_noise,"
    "throughput_loss,delay_time_s,tasks_lost,late_wait_s";
const std::string kGoodRow =
    "m,pbs,5,1,3600,50,1.2,1.1,0,0,0,1,1,10.5,2,400,2.5,300,1,350.5,200,900,3.5,50,0,0,0,0";
// The header and a row of a trials.csv written before the noise fields.
const std::string kHeaderBeforeNoise = kHeader.substr(0, kHeader.find(",throughput_without"));
const std::string kRowBeforeNoise = kGoodRow.substr(0, kGoodRow.find(",50,0,0,0,0"));

std::string csv_error(const std::string& text) {
  std::istringstream in(text);
  try {
    read_trials_csv(in, "t.csv");
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

void write_file(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

std::string trial_json_text(const TrialResult& t) {
  nlohmann::json j = t;
  return j.dump(2);
}

// ---- CSV -----------------------------------------------------------------------------------

TEST(TrialsCsv, HeaderIsTheDocumentedColumnsInOrder) {
  std::ostringstream out;
  write_trials_csv(out, {});
  EXPECT_EQ(out.str(), kHeader + "\n");
  EXPECT_EQ(kTrialColumns.size(), 28u);
}

TEST(TrialsCsv, RoundTripKeepsEveryFieldExactly) {
  TrialResult odd = sample_trial();
  odd.map = "farm, \"north\" block";  // needs quoting
  odd.planner = " spaced ";
  odd.seed = std::numeric_limits<std::uint64_t>::max();
  odd.poe_task = std::numeric_limits<double>::quiet_NaN();  // no task completed
  odd.poe_avg = std::numeric_limits<double>::quiet_NaN();
  odd.throughput = 0;
  odd.duration_s = 0.1;
  odd.plan_us_p50 = 1e-7;
  odd.wall_s = 123456.789012345;
  const std::vector<TrialResult> trials{sample_trial(), odd};

  std::ostringstream out;
  write_trials_csv(out, trials);
  std::istringstream in(out.str());
  const auto back = read_trials_csv(in, "mem");
  ASSERT_EQ(back.size(), 2u);
  expect_equal(back[0], trials[0]);
  expect_equal(back[1], trials[1]);
  EXPECT_NE(out.str().find("\"farm, \"\"north\"\" block\""), std::string::npos);
  EXPECT_NE(out.str().find(",nan,nan,"), std::string::npos);
  // robots_stuck_at_end and tasks_open_over_600s are written as integers.
  EXPECT_NE(out.str().find(",87.25,5,1500.5,6.25,700.125,2,900.75,212.5,"), std::string::npos)
      << out.str();
}

TEST(TrialsCsv, AFileFromBeforeTheNoiseFieldsReadsAsTrialsWithoutNoise) {
  std::istringstream in(kHeaderBeforeNoise + "\n" + kRowBeforeNoise + "\n");
  const auto trials = read_trials_csv(in, "old.csv");
  ASSERT_EQ(trials.size(), 1u);
  EXPECT_EQ(trials[0].wall_s, 3.5);
  EXPECT_EQ(trials[0].throughput_without_noise, 50);
  EXPECT_EQ(trials[0].throughput_loss, 0.0);
  EXPECT_EQ(trials[0].tasks_lost, 0);
  // Old and new rows do not mix: the header fixes the column count.
  EXPECT_EQ(csv_error(kHeaderBeforeNoise + "\n" + kGoodRow + "\n"),
            "t.csv: line 2: expected 23 columns, found 28");
  EXPECT_EQ(csv_error(kHeader + "\n" + kRowBeforeNoise + "\n"),
            "t.csv: line 2: expected 28 columns, found 23");
}

TEST(TrialsCsv, ThroughputLossMayBeNegativeButNotInfinite) {
  TrialResult gain = sample_trial();
  gain.throughput_loss = -0.25;  // noise helped this run
  std::ostringstream out;
  write_trials_csv(out, {gain});
  std::istringstream in(out.str());
  EXPECT_EQ(read_trials_csv(in, "mem").at(0).throughput_loss, -0.25);
  EXPECT_NE(
      csv_error(kHeader + "\n" +
                "m,pbs,5,1,3600,50,1.2,1.1,0,0,0,1,1,10.5,2,400,2.5,300,1,350.5,200,900,3.5,50,"
                "inf,0,0,0\n")
          .find("throughput_loss"),
      std::string::npos);
  EXPECT_NE(
      csv_error(kHeader + "\n" +
                "m,pbs,5,1,3600,50,1.2,1.1,0,0,0,1,1,10.5,2,400,2.5,300,1,350.5,200,900,3.5,50,"
                "0,-1,0,0\n")
          .find("delay_time_s"),
      std::string::npos);
}

TEST(TrialsCsv, AcceptsCrLfBlankLinesAndByteOrderMark) {
  const std::string text =
      "\xEF\xBB\xBF" + kHeader + "\r\n" + kGoodRow + "\r\n\r\n" + kGoodRow + "\r\n";
  std::istringstream in(text);
  const auto trials = read_trials_csv(in, "t.csv");
  ASSERT_EQ(trials.size(), 2u);
  EXPECT_EQ(trials[1].planner, "pbs");
  EXPECT_EQ(trials[1].plan_us_p95, 900.0);
  EXPECT_EQ(trials[1].longest_stuck_s, 10.5);
  EXPECT_EQ(trials[1].robots_stuck_at_end, 2);
}

TEST(TrialsCsv, WrongHeaderNamesLineOne) {
  EXPECT_EQ(csv_error("map,planner\n"), "t.csv: line 1: header must be exactly '" + kHeader + "'");
  std::string swapped = kHeader;
  swapped.replace(swapped.find("robots,seed"), 11, "seed,robots");
  EXPECT_NE(csv_error(swapped + "\n" + kGoodRow + "\n").find("t.csv: line 1: header"),
            std::string::npos);
}

TEST(TrialsCsv, EmptyFileIsAnError) {
  EXPECT_EQ(csv_error(""), "t.csv: empty file (no header row)");
}

TEST(TrialsCsv, WrongColumnCountNamesTheLine) {
  EXPECT_EQ(csv_error(kHeader + "\n" + kGoodRow + "\nm,pbs,5,1\n"),
            "t.csv: line 3: expected 28 columns, found 4");
  EXPECT_EQ(csv_error(kHeader + "\n" + kGoodRow + ",extra\n"),
            "t.csv: line 2: expected 28 columns, found 29");
}

TEST(TrialsCsv, NonNumbersNameLineAndColumn) {
  auto with = [](const std::string& row) { return kHeader + "\n" + row + "\n"; };
  EXPECT_EQ(csv_error(with("m,pbs,5,1,3600,abc,1.2,1.1,0,0,0,1,1,10.5,2,400,2.5,300,1,350.5,200,"
                           "900,3.5,50,0,0,0,0")),
            "t.csv: line 2: column 'throughput': 'abc' is not an integer");
  EXPECT_EQ(csv_error(with("m,pbs,5.5,1,3600,50,1.2,1.1,0,0,0,1,1,10.5,2,400,2.5,300,1,350.5,200,"
                           "900,3.5,50,0,0,0,0")),
            "t.csv: line 2: column 'robots': '5.5' is not an integer");
  EXPECT_EQ(csv_error(with("m,pbs,5,-1,3600,50,1.2,1.1,0,0,0,1,1,10.5,2,400,2.5,300,1,350.5,200,"
                           "900,3.5,50,0,0,0,0")),
            "t.csv: line 2: column 'seed': '-1' is not an unsigned integer");
  EXPECT_EQ(csv_error(with("m,pbs,5,1,3600,50,1.2x,1.1,0,0,0,1,1,10.5,2,400,2.5,300,1,350.5,200,"
                           "900,3.5,50,0,0,0,0")),
            "t.csv: line 2: column 'poe_task': '1.2x' is not a number");
  EXPECT_EQ(
      csv_error(with("m,pbs,5,1,3600,50,1.2,1.1,0,0,0,1,1,10.5,2,400,2.5,300,1,350.5,200,900,,50,"
                     "0,0,0,0")),
      "t.csv: line 2: column 'wall_s': '' is not a number");
  EXPECT_EQ(csv_error(with(
                "m,pbs,5,1, "
                "3600,50,1.2,1.1,0,0,0,1,1,10.5,2,400,2.5,300,1,350.5,200,900,3.5,50,0,0,0,0")),
            "t.csv: line 2: column 'duration_s': ' 3600' is not a number");
  EXPECT_EQ(csv_error(with("m,pbs,5,1,3600,50,1.2,1.1,0,0,0,1,1,10.5,1.5,400,2.5,300,1,350.5,200,"
                           "900,3.5,50,0,0,0,0")),
            "t.csv: line 2: column 'robots_stuck_at_end': '1.5' is not an integer");
  EXPECT_EQ(
      csv_error(with(
          "m,pbs,5,1,3600,50,1.2,1.1,0,0,0,1,1,10.5,,400,2.5,300,1,350.5,200,900,3.5,50,0,0,0,0")),
      "t.csv: line 2: column 'robots_stuck_at_end': '' is not an integer");
}

TEST(TrialsCsv, OutOfRangeValuesAreErrors) {
  auto with = [](const std::string& row) { return kHeader + "\n" + row + "\n"; };
  EXPECT_EQ(
      csv_error(with(
          "m,pbs,0,1,3600,50,1.2,1.1,0,0,0,1,1,10.5,2,400,2.5,300,1,350.5,200,900,3.5,50,0,0,0,0")),
      "t.csv: line 2: robots must be >= 1, got 0");
  EXPECT_EQ(csv_error(with("m,pbs,5,1,3600,50,1.2,1.1,0,-2,0,1,1,10.5,2,400,2.5,300,1,350.5,200,"
                           "900,3.5,50,0,0,0,0")),
            "t.csv: line 2: collisions_edge must be >= 0, got -2");
  EXPECT_EQ(csv_error(with("m,pbs,5,1,3600,50,1.2,1.1,0,0,0,1,1,10.5,-1,400,2.5,300,1,350.5,200,"
                           "900,3.5,50,0,0,0,0")),
            "t.csv: line 2: robots_stuck_at_end must be >= 0, got -1");
  EXPECT_NE(csv_error(with("m,pbs,5,1,inf,50,1.2,1.1,0,0,0,1,1,10.5,2,400,2.5,300,1,350.5,200,900,"
                           "3.5,50,0,0,0,0"))
                .find("t.csv: line 2: duration_s must be a positive number"),
            std::string::npos);
  EXPECT_EQ(
      csv_error(with(",pbs,5,1,3600,50,1.2,1.1,0,0,0,1,1,10.5,2,400,2.5,300,1,350.5,200,900,3.5,"
                     "50,0,0,0,0")),
      "t.csv: line 2: map must not be empty");
}

TEST(TrialsCsv, BadQuotingIsAnError) {
  EXPECT_EQ(csv_error(kHeader + "\n\"m,pbs,5\n"), "t.csv: line 2: unterminated quoted field");
  EXPECT_EQ(csv_error(kHeader + "\nm\"x,pbs\n"), "t.csv: line 2: quote inside an unquoted field");
  EXPECT_EQ(csv_error(kHeader + "\n\"m\"x,pbs\n"), "t.csv: line 2: text after a closing quote");
}

TEST(TrialsCsv, NamesWithLineBreaksCannotBeWritten) {
  TrialResult t = sample_trial();
  t.map = "two\nlines";
  std::ostringstream out;
  EXPECT_THROW(write_trials_csv(out, {t}), Error);
}

// ---- JSON ----------------------------------------------------------------------------------

TEST(TrialJson, KeysAreFormatVersionAndTheCsvColumns) {
  const nlohmann::json j = sample_trial();
  std::set<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.insert(k);
  std::set<std::string> expected{"format", "version"};
  for (auto c : kTrialColumns) expected.insert(std::string(c));
  EXPECT_EQ(keys, expected);
  EXPECT_EQ(j["format"], "mrpp-trial");
  EXPECT_EQ(j["version"], 3);
  EXPECT_TRUE(j["robots"].is_number_integer());
  EXPECT_TRUE(j["seed"].is_number_unsigned());
  EXPECT_EQ(j["poe_avg"], 1.1523);
  EXPECT_TRUE(j["robots_stuck_at_end"].is_number_integer());
  EXPECT_EQ(j["robots_stuck_at_end"], 5);
}

TEST(TrialJson, RoundTripIncludingNanPoeAsNull) {
  TrialResult t = sample_trial();
  t.poe_avg = std::numeric_limits<double>::quiet_NaN();
  t.seed = std::numeric_limits<std::uint64_t>::max();
  const nlohmann::json j = t;
  EXPECT_TRUE(j["poe_avg"].is_null());
  const auto back = nlohmann::json::parse(j.dump()).get<TrialResult>();
  expect_equal(back, t);
}

TEST(TrialJson, ExtraKeysAreIgnoredAndIntegersReadAsDoubles) {
  nlohmann::json j = sample_trial();
  j["runner"] = {{"git", "abc123"}};
  j["duration_s"] = 3600;  // integer in JSON, double in the record
  EXPECT_EQ(trial_from_json(j, "x.json").duration_s, 3600.0);
}

TEST(TrialJson, VersionTwoHasNoNoiseKeysAndReadsAsATrialWithoutNoise) {
  nlohmann::json j = sample_trial();
  for (const char* k :
       {"throughput_without_noise", "throughput_loss", "delay_time_s", "tasks_lost", "late_wait_s"})
    j.erase(k);
  j["version"] = 2;
  const TrialResult t = trial_from_json(j, "old.json");
  EXPECT_EQ(t.throughput_without_noise, t.throughput);
  EXPECT_EQ(t.throughput_loss, 0.0);
  EXPECT_EQ(t.late_wait_s, 0.0);
  // Version 3 must have them.
  j["version"] = 3;
  EXPECT_THROW(trial_from_json(j, "new.json"), Error);
  // A loss of a run without tasks without noise is undefined: null.
  TrialResult u = sample_trial();
  u.throughput_without_noise = 0;
  u.throughput_loss = std::numeric_limits<double>::quiet_NaN();
  const nlohmann::json ju = u;
  EXPECT_TRUE(ju["throughput_loss"].is_null());
  expect_equal(trial_from_json(ju, "u.json"), u);
}

TEST(TrialJson, StrictErrorsNameSourceAndKey) {
  auto error = [](const nlohmann::json& j) {
    try {
      trial_from_json(j, "runs/t1.json");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  nlohmann::json j = sample_trial();
  j.erase("throughput");
  EXPECT_EQ(error(j), "runs/t1.json: missing key \"throughput\"");
  j = sample_trial();
  j["robots"] = "seven";
  EXPECT_EQ(error(j), "runs/t1.json: key \"robots\" must be an integer");
  j = sample_trial();
  j["robots"] = 7.5;
  EXPECT_EQ(error(j), "runs/t1.json: key \"robots\" must be an integer");
  j = sample_trial();
  j["seed"] = -3;
  EXPECT_EQ(error(j), "runs/t1.json: key \"seed\" must be an unsigned integer");
  j = sample_trial();
  j["wall_s"] = nullptr;
  EXPECT_EQ(error(j), "runs/t1.json: key \"wall_s\" must be a number");
  j = sample_trial();
  j["format"] = "something-else";
  EXPECT_EQ(error(j), "runs/t1.json: key \"format\" must be \"mrpp-trial\"");
  j = sample_trial();
  j["version"] = 1;
  EXPECT_EQ(error(j), "runs/t1.json: unsupported version 1 (this mrpp reads versions 2 and 3)");
  j = sample_trial();
  j["throughput"] = -1;
  EXPECT_EQ(error(j), "runs/t1.json: throughput must be >= 0, got -1");
  j = sample_trial();
  j.erase("robots_stuck_at_end");
  EXPECT_EQ(error(j), "runs/t1.json: missing key \"robots_stuck_at_end\"");
  j = sample_trial();
  j["robots_stuck_at_end"] = 0.5;
  EXPECT_EQ(error(j), "runs/t1.json: key \"robots_stuck_at_end\" must be an integer");
  j = sample_trial();
  j["robots_stuck_at_end"] = -2;
  EXPECT_EQ(error(j), "runs/t1.json: robots_stuck_at_end must be >= 0, got -2");
  EXPECT_EQ(error(nlohmann::json::array()), "runs/t1.json: a trial must be a JSON object");
  EXPECT_THROW(nlohmann::json::object().get<TrialResult>(), Error);
}

// ---- collect_trials ------------------------------------------------------------------------

TEST(CollectTrials, FindsJsonAndCsvRecursivelySkippingHiddenAndOtherJson) {
  TempDir dir("trials", "collect");
  TrialResult a = sample_trial();
  TrialResult b = sample_trial();
  b.seed = 43;
  TrialResult c = sample_trial();
  c.robots = 8;
  write_file(dir.path() / "jobs" / "a.json", trial_json_text(a));
  write_file(dir.path() / "jobs" / "deeper" / "b.json", trial_json_text(b));
  {
    std::ostringstream csv;
    write_trials_csv(csv, {c});
    write_file(dir.path() / "machine2" / "trials.csv", csv.str());
  }
  write_file(dir.path() / "jobs" / "job-spec.json", R"({"planner": "pbs", "robots": 5})");
  write_file(dir.path() / "notes.csv", "not,a,trials,file\n");
  write_file(dir.path() / ".staging" / "hidden.json", "{ broken");

  CollectReport report;
  const auto trials = collect_trials({dir.path()}, {}, &report);
  ASSERT_EQ(trials.size(), 3u);
  EXPECT_EQ(report.files_read.size(), 3u);
  ASSERT_EQ(report.files_ignored.size(), 1u);
  EXPECT_EQ(report.files_ignored[0].filename(), "job-spec.json");
  // Files in path order: jobs/a.json, jobs/deeper/b.json, machine2/trials.csv.
  EXPECT_EQ(trials[0].trial.seed, 42u);
  EXPECT_EQ(trials[1].trial.seed, 43u);
  EXPECT_EQ(trials[2].trial.robots, 8);
  EXPECT_EQ(trials[2].origin, (dir.path() / "machine2" / "trials.csv").string() + " line 2");

  // A skipped path is never read.
  const auto without_csv = collect_trials({dir.path()}, {dir.path() / "machine2" / "trials.csv"});
  EXPECT_EQ(without_csv.size(), 2u);
}

TEST(CollectTrials, DuplicateTrialNamesBothFiles) {
  TempDir dir("trials", "dup");
  const TrialResult a = sample_trial();
  write_file(dir.path() / "a.json", trial_json_text(a));
  std::ostringstream csv;
  write_trials_csv(csv, {sample_trial(), a});
  write_file(dir.path() / "b" / "trials.csv", csv.str());
  try {
    collect_trials({dir.path()});
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("duplicate trial (map kent-farm, planner fragment-space-time, robots 7, "
                       "seed 42)"),
              std::string::npos)
        << msg;
    EXPECT_NE(msg.find((dir.path() / "a.json").string()), std::string::npos) << msg;
    EXPECT_NE(msg.find((dir.path() / "b" / "trials.csv").string() + " line 2"), std::string::npos)
        << msg;
  }
}

TEST(CollectTrials, BrokenFilesAndMissingInputsAreErrors) {
  TempDir dir("trials", "broken");
  write_file(dir.path() / "t.json", "{ \"format\": ");
  try {
    collect_trials({dir.path()});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind((dir.path() / "t.json").string() + ": not valid JSON", 0),
              0u)
        << e.what();
  }
  EXPECT_THROW(collect_trials({dir.path() / "nope"}), Error);
  // A file named on the command line must be a trial file.
  write_file(dir.path() / "spec.json", "{}");
  EXPECT_THROW(collect_trials({dir.path() / "spec.json"}), Error);
}

// ---- the field table -----------------------------------------------------------------------

TEST(TrialFields, EachFieldHasOneMemberOfItsTypeAndAUniqueName) {
  std::set<std::string_view> names, group_names;
  for (const TrialField& f : kTrialFields) {
    SCOPED_TRACE(std::string(f.name));
    EXPECT_TRUE(names.insert(f.name).second);
    EXPECT_TRUE(group_names.insert(f.group_name).second);
    EXPECT_FALSE(f.description.empty());
    const int set =
        (f.text != nullptr) + (f.count != nullptr) + (f.seed != nullptr) + (f.number != nullptr);
    EXPECT_EQ(set, 1);
    EXPECT_EQ(f.text != nullptr, f.type == FieldType::kText);
    EXPECT_EQ(f.count != nullptr, f.type == FieldType::kCount);
    EXPECT_EQ(f.seed != nullptr, f.type == FieldType::kSeed);
    EXPECT_EQ(find_trial_field(f.name), &f);
  }
  EXPECT_EQ(find_trial_field("no_such_field"), nullptr);
}

TEST(TrialFields, TaskAgeFieldsAreCheckedLikeTheOthers) {
  TrialResult t = sample_trial();
  t.tasks_open_over_600s = -1;
  EXPECT_THROW(validate_trial(t, "x"), Error);
  t = sample_trial();
  t.oldest_open_task_s = std::numeric_limits<double>::infinity();
  try {
    validate_trial(t, "x");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "x: oldest_open_task_s must be a non-negative number, got inf");
  }
}

}  // namespace
}  // namespace mrpp::experiment
