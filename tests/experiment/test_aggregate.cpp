// Tests for the aggregation maths (t quantiles, CIs, % of naive paired and unpaired), the
// summary writers, the figure script and `mrpp aggregate` end to end.

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mrpp/core/error.hpp"
#include "mrpp/experiment/aggregate.hpp"
#include "mrpp/experiment/planner_names.hpp"
#include "mrpp/experiment/trials.hpp"
#include "support/temp_files.hpp"

namespace mrpp::experiment {
using mrpp::test::read_text;
using mrpp::test::TempDir;

namespace {

namespace fs = std::filesystem;

TrialResult trial(const std::string& planner, int robots, std::uint64_t seed, int throughput,
                  double poe_avg = 1.2) {
  TrialResult t;
  t.map = "farm";
  t.planner = planner;
  t.robots = robots;
  t.seed = seed;
  t.duration_s = 3600;
  t.throughput = throughput;
  t.poe_avg = poe_avg;
  t.poe_task = poe_avg + 0.01;
  t.plan_us_p50 = 100;
  t.plan_us_p95 = 400;
  t.wall_s = 2;
  return t;
}

const RelativeThroughput& cell(const Summary& s, const std::string& planner, int robots) {
  for (const auto& r : s.relative) {
    if (r.planner == planner && r.robots == robots) return r;
  }
  throw std::runtime_error("no cell " + planner);
}

void write_file(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

void write_trial_json(const fs::path& p, const TrialResult& t) {
  nlohmann::json j = t;
  write_file(p, j.dump(2));
}

struct RunResult {
  int code = -1;
  std::string output;  // stdout and stderr
};

RunResult run(const std::string& args) {
  const std::string cmd = std::string(MRPP_BINARY) + " aggregate " + args + " 2>&1";
  RunResult r;
  std::FILE* pipe = ::popen(cmd.c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buf{};
  std::size_t got = 0;
  while ((got = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.output.append(buf.data(), got);
  const int status = ::pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

bool python_has_matplotlib() {
  return std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") == 0;
}

void expect_figures(const fs::path& dir) {
  for (std::string_view f : kFigureFiles) {
    const fs::path p = dir / f;
    ASSERT_TRUE(fs::is_regular_file(p)) << p;
    const std::string text = read_text(p);
    ASSERT_GT(text.size(), 1000u) << p;
    if (p.extension() == ".png") {
      EXPECT_EQ(text.substr(0, 8), "\x89PNG\r\n\x1a\n") << p;
    } else {
      EXPECT_NE(text.find("<svg"), std::string::npos) << p;
      EXPECT_NE(text.find("</svg>"), std::string::npos) << p;
    }
  }
}

// ---- statistics ----------------------------------------------------------------------------

TEST(Statistics, StudentTQuantilesMatchTheTable) {
  EXPECT_NEAR(t_quantile_95(1), 12.706, 1e-3);
  EXPECT_NEAR(t_quantile_95(2), 4.303, 1e-3);
  EXPECT_NEAR(t_quantile_95(4), 2.776, 1e-3);
  EXPECT_NEAR(t_quantile_95(9), 2.262, 1e-3);
  EXPECT_NEAR(t_quantile_95(10), 2.228, 1e-3);
  EXPECT_NEAR(t_quantile_95(30), 2.042, 1e-3);
  EXPECT_NEAR(t_quantile_95(31), 1.960, 1e-3);
  EXPECT_NEAR(t_quantile_95(1000), 1.960, 1e-3);
  EXPECT_TRUE(std::isnan(t_quantile_95(0)));
  for (int df = 2; df <= 31; ++df) EXPECT_LT(t_quantile_95(df), t_quantile_95(df - 1));
}

TEST(Statistics, DescribeComputesMeanSdAndTInterval) {
  const std::vector<double> v{1.0, 2.0, 3.0};
  const Stat s = describe(v);
  EXPECT_EQ(s.n, 3);
  EXPECT_DOUBLE_EQ(s.mean, 2.0);
  EXPECT_DOUBLE_EQ(s.sd, 1.0);
  ASSERT_TRUE(s.ci95);
  EXPECT_NEAR(*s.ci95, 4.3026527 / std::sqrt(3.0), 1e-6);  // 2.48414
  EXPECT_DOUBLE_EQ(s.median, 2.0);
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 3.0);

  // 10 values: df = 9, t = 2.262.
  std::vector<double> ten;
  for (int i = 1; i <= 10; ++i) ten.push_back(i);
  const Stat t = describe(ten);
  EXPECT_DOUBLE_EQ(t.mean, 5.5);
  EXPECT_DOUBLE_EQ(t.median, 5.5);
  EXPECT_NEAR(t.sd, 3.0276504, 1e-6);
  EXPECT_NEAR(*t.ci95, 2.2621572 * 3.0276504 / std::sqrt(10.0), 1e-6);
}

TEST(Statistics, SingleValueHasNoIntervalAndNanIsSkipped) {
  const std::vector<double> one{5.0};
  const Stat s = describe(one);
  EXPECT_EQ(s.n, 1);
  EXPECT_DOUBLE_EQ(s.mean, 5.0);
  EXPECT_FALSE(s.ci95);
  EXPECT_TRUE(std::isnan(s.sd));

  const std::vector<double> with_nan{std::nan(""), 4.0, 6.0};
  const Stat w = describe(with_nan);
  EXPECT_EQ(w.n, 2);
  EXPECT_DOUBLE_EQ(w.mean, 5.0);

  const Stat none = describe(std::vector<double>{});
  EXPECT_EQ(none.n, 0);
  EXPECT_TRUE(std::isnan(none.mean));
}

// ---- % of naive ----------------------------------------------------------------------------

TEST(RelativeThroughput, PairedBySeed) {
  // naive: seed 1 -> 100, seed 2 -> 80; pbs: 50, 60 -> 50 %, 75 %.
  const Summary s = summarize({trial("naive", 5, 1, 100), trial("naive", 5, 2, 80),
                               trial("pbs", 5, 1, 50), trial("pbs", 5, 2, 60)});
  const auto& r = cell(s, "pbs", 5);
  EXPECT_EQ(r.method, RelativeMethod::kPaired);
  EXPECT_EQ(r.percent.n, 2);
  EXPECT_EQ(r.unpaired, 0);
  EXPECT_DOUBLE_EQ(r.percent.mean, 62.5);
  // sd of {50, 75} = 25 / sqrt 2; CI = t(1) * sd / sqrt 2 = 12.7062047 * 12.5.
  ASSERT_TRUE(r.percent.ci95);
  EXPECT_NEAR(*r.percent.ci95, 12.7062047 * 12.5, 1e-5);
  // The ratio of means would differ: 55 / 90 = 61.1 %.
  ASSERT_TRUE(r.paper);
  EXPECT_DOUBLE_EQ(*r.paper, 51.08);
}

TEST(RelativeThroughput, PairsOnlyMatchingSeedsAndCountsTheRest) {
  const Summary s =
      summarize({trial("naive", 6, 1, 100), trial("naive", 6, 2, 50), trial("naive", 6, 4, 0),
                 trial("pp-name", 6, 1, 90), trial("pp-name", 6, 2, 40), trial("pp-name", 6, 3, 70),
                 trial("pp-name", 6, 4, 0)});
  const auto& r = cell(s, "pp-name", 6);
  EXPECT_EQ(r.method, RelativeMethod::kPaired);
  EXPECT_EQ(r.percent.n, 2);  // 90 %, 80 %
  EXPECT_EQ(r.unpaired, 2);   // seed 3: no naive; seed 4: naive completed nothing
  EXPECT_DOUBLE_EQ(r.percent.mean, 85.0);
}

TEST(RelativeThroughput, FallsBackToRatioOfMeansWithoutPairs) {
  // naive seeds 1, 2 (100, 80: mean 90, sd sqrt 200); planner seeds 3, 4 (45, 45).
  const Summary s =
      summarize({trial("naive", 7, 1, 100), trial("naive", 7, 2, 80),
                 trial("fragment-space-time", 7, 3, 45), trial("fragment-space-time", 7, 4, 45)});
  const auto& r = cell(s, "fragment-space-time", 7);
  EXPECT_EQ(r.method, RelativeMethod::kRatioOfMeans);
  EXPECT_DOUBLE_EQ(r.percent.mean, 50.0);
  // Var = 0 / 90^2 + 0.5^2 * (200 / 2) / 90^2; CI = 100 * t(1) * sqrt(Var).
  ASSERT_TRUE(r.percent.ci95);
  EXPECT_NEAR(*r.percent.ci95, 100 * 12.7062047 * std::sqrt(0.25 * 100 / 8100), 1e-6);
  EXPECT_EQ(to_string(r.method), "ratio_of_means");
}

TEST(RelativeThroughput, UnavailableWithoutNaiveAndSingleSeedHasNoInterval) {
  const Summary s =
      summarize({trial("pbs", 8, 1, 40), trial("naive", 9, 1, 100), trial("pbs", 9, 1, 25)});
  EXPECT_EQ(cell(s, "pbs", 8).method, RelativeMethod::kUnavailable);
  EXPECT_TRUE(std::isnan(cell(s, "pbs", 8).percent.mean));
  const auto& one = cell(s, "pbs", 9);
  EXPECT_EQ(one.method, RelativeMethod::kPaired);
  EXPECT_DOUBLE_EQ(one.percent.mean, 25.0);
  EXPECT_FALSE(one.percent.ci95);
  const std::string md = render_summary_md(s);
  EXPECT_NE(md.find("25.0 ± —"), std::string::npos) << md;
  const auto j = summary_to_json(s);
  bool found = false;
  for (const auto& c : j["table2"]) {
    if (c["robots"] == 9) {
      found = true;
      EXPECT_TRUE(c["percent"]["ci95"].is_null());
      EXPECT_EQ(c["method"], "paired");
    }
    if (c["robots"] == 8) {
      EXPECT_TRUE(c["percent"]["mean"].is_null());
    }
  }
  EXPECT_TRUE(found);
}

TEST(RelativeThroughput, RangeIsMinMaxOfPerFleetMeans) {
  std::vector<TrialResult> t;
  const int naive[] = {100, 100, 100};
  const int fp[] = {87, 96, 90};
  for (int i = 0; i < 3; ++i) {
    t.push_back(trial("naive", 5 + i, 1, naive[i]));
    t.push_back(trial("fragment-space-time", 5 + i, 1, fp[i]));
  }
  const Summary s = summarize(t);
  ASSERT_EQ(s.ranges.size(), 1u);
  EXPECT_EQ(s.ranges[0].planner, "fragment-space-time");
  EXPECT_DOUBLE_EQ(s.ranges[0].min, 87.0);
  EXPECT_DOUBLE_EQ(s.ranges[0].max, 96.0);
  EXPECT_EQ(s.ranges[0].fleet_sizes, (std::vector<int>{5, 6, 7}));
  EXPECT_NE(render_summary_md(s).find("| 87–96 |"), std::string::npos);
}

TEST(PaperTable, HoldsThePaperNumbers) {
  EXPECT_EQ(paper_table2_percent("fragment-space-time", 10), 95.92);
  EXPECT_EQ(paper_table2_percent("fragment-space-time", 5), 95.7);
  EXPECT_EQ(paper_table2_percent("pbs", 9), 21.00);
  EXPECT_EQ(paper_table2_percent("pp-name", 5), 54.3);
  EXPECT_EQ(paper_table2_percent("fragment-space-only", 10), 77.89);
  EXPECT_FALSE(paper_table2_percent("naive", 5));
  EXPECT_FALSE(paper_table2_percent("pbs", 11));
  // Every registered planner but the baseline and the Corridor Planner (not in the paper) has a
  // row.
  for (const auto& p : mrpp::planners::planner_registry()) {
    if (p.name != kBaselinePlanner && p.name != "corridor") {
      EXPECT_TRUE(paper_table2_percent(p.name, 7)) << p.name;
    }
  }
}

// ---- groups and writers --------------------------------------------------------------------

TEST(Summary, GroupsInPaperOrderWithPoeStatistics) {
  const Summary s =
      summarize({trial("fragment-space-time", 5, 1, 90, 1.1),
                 trial("fragment-space-time", 5, 2, 92, 1.3), trial("naive", 5, 1, 100, 1.0),
                 trial("pbs", 5, 1, 50, 1.2), trial("my-new-planner", 5, 1, 10, 2.0)});
  ASSERT_EQ(s.groups.size(), 4u);
  EXPECT_EQ(s.groups[0].planner, "naive");
  EXPECT_EQ(s.groups[1].planner, "pbs");
  EXPECT_EQ(s.groups[2].planner, "fragment-space-time");
  EXPECT_EQ(s.groups[3].planner, "my-new-planner");  // unknown names last
  const auto& fp = s.groups[2];
  EXPECT_EQ(fp.seeds, (std::vector<std::uint64_t>{1, 2}));
  EXPECT_DOUBLE_EQ(fp.throughput.mean, 91.0);
  EXPECT_DOUBLE_EQ(fp.poe_avg.mean, 1.2);
  EXPECT_NEAR(*fp.poe_avg.ci95, 12.7062047 * 0.1, 1e-9);
  EXPECT_DOUBLE_EQ(fp.poe_task.mean, 1.21);
  ASSERT_EQ(s.poe.size(), 4u);
  EXPECT_EQ(s.poe[0].planner, "naive");
  EXPECT_EQ(s.totals.planners,
            (std::vector<std::string>{"naive", "pbs", "fragment-space-time", "my-new-planner"}));
  EXPECT_EQ(display_name("pp-task-start"), "PP (task start time)");
  EXPECT_EQ(display_name("my-new-planner"), "my-new-planner");
  EXPECT_EQ(display_name("corridor"), "Corridor");  // the registry's label
}

TEST(Summary, DuplicateTrialsAreRejected) {
  EXPECT_THROW(summarize({trial("pbs", 5, 1, 50), trial("pbs", 5, 1, 51)}), Error);
}

TEST(Summary, CollisionsOfNonNaivePlannersAreFlaggedLoudly) {
  TrialResult bad = trial("pp-name", 5, 3, 50);
  bad.collisions_edge = 2;
  TrialResult naive = trial("naive", 5, 3, 100);
  naive.collisions_node = 40;  // expected: naive ignores other robots
  TrialResult stuck = trial("pbs", 5, 3, 30);
  stuck.deadlocks_detected = 3;
  stuck.deadlocks_resolved = 1;
  const Summary s = summarize({bad, naive, stuck});
  EXPECT_EQ(s.totals.collisions_other, 2);
  EXPECT_EQ(s.totals.collisions_naive, 40);
  ASSERT_EQ(s.totals.collision_trials.size(), 1u);
  EXPECT_EQ(s.totals.collision_trials[0].planner, "pp-name");
  ASSERT_EQ(s.totals.unresolved_trials.size(), 1u);
  const std::string md = render_summary_md(s);
  EXPECT_NE(md.find("⚠ COLLISIONS"), std::string::npos) << md;
  EXPECT_NE(md.find("`pp-name` (PP (name)) on `farm`, 5 robots, seed 3: 0 node, 2 edge"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("unresolved deadlocks"), std::string::npos);

  const Summary clean = summarize({naive});
  EXPECT_EQ(render_summary_md(clean).find("COLLISIONS"), std::string::npos);
}

TEST(Summary, RunsStuckAtEndCountsTrialsWithAStuckRobot) {
  // pbs, 5 robots: seeds 1, 2, 3 end with 0, 1 and 4 robots stuck -> 2 of 3 trials (not the sum
  // 5, not the max 4). naive, 5 robots: no trial ends with a robot stuck -> 0.
  std::vector<TrialResult> t{trial("pbs", 5, 1, 50), trial("pbs", 5, 2, 40), trial("pbs", 5, 3, 45),
                             trial("naive", 5, 1, 100), trial("naive", 5, 2, 90)};
  t[0].robots_stuck_at_end = 0;
  t[1].robots_stuck_at_end = 1;
  t[2].robots_stuck_at_end = 4;
  t[0].longest_stuck_s = 12.5;
  t[1].longest_stuck_s = 320.0;
  t[2].longest_stuck_s = 700.3;
  const Summary s = summarize(t);
  ASSERT_EQ(s.groups.size(), 2u);
  EXPECT_EQ(s.groups[0].planner, "naive");
  EXPECT_EQ(s.groups[0].value("runs_stuck_at_end"), 0);
  EXPECT_EQ(s.groups[1].planner, "pbs");
  EXPECT_EQ(s.groups[1].value("runs_stuck_at_end"), 2);

  const auto j = summary_to_json(s);
  ASSERT_EQ(j["groups"].size(), 2u);
  EXPECT_TRUE(j["groups"][1]["runs_stuck_at_end"].is_number_integer());
  EXPECT_EQ(j["groups"][0]["runs_stuck_at_end"], 0);
  EXPECT_EQ(j["groups"][1]["runs_stuck_at_end"], 2);

  // summary.md: the column follows "Longest stuck (s)" in the per-group table.
  const std::string md = render_summary_md(s);
  EXPECT_NE(md.find("| Deadlocks det/res | Longest stuck (s) | Runs stuck at end | Longest task"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| 0/0 | 700.3 | 2 | 0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 0/0 | 0.0 | 0 | 0 |"), std::string::npos) << md;
}

TEST(Summary, TaskAgeFieldsAggregateAsTheTableSays) {
  // Three seeds of one group: worst trial for the ages and counts, mean for the p95.
  std::vector<TrialResult> t{trial("pbs", 5, 1, 50), trial("pbs", 5, 2, 40),
                             trial("pbs", 5, 3, 45)};
  const double oldest[] = {120.0, 1900.25, 640.0};
  const int open[] = {0, 3, 1};
  const double p95[] = {300.0, 600.0, 450.0};
  const double longest[] = {800.0, 700.0, 2400.0};
  const double ratio[] = {2.5, 9.5, 4.0};
  for (int i = 0; i < 3; ++i) {
    t[i].oldest_open_task_s = oldest[i];
    t[i].tasks_open_over_600s = open[i];
    t[i].task_p95_s = p95[i];
    t[i].longest_task_s = longest[i];
    t[i].longest_task_x_optimal = ratio[i];
  }
  const Summary s = summarize(t);
  ASSERT_EQ(s.groups.size(), 1u);
  const GroupSummary& g = s.groups[0];
  EXPECT_EQ(g.value("oldest_open_task_s"), 1900.25);
  EXPECT_EQ(g.value("tasks_open_over_600s"), 3.0);
  EXPECT_DOUBLE_EQ(g.value("task_p95_s"), 450.0);
  EXPECT_EQ(g.value("longest_task_s"), 2400.0);
  EXPECT_EQ(g.value("longest_task_x_optimal"), 9.5);
  EXPECT_THROW(g.value("throughput"), Error);  // a mean ± CI, not a single value
  EXPECT_THROW(g.value("no_such_field"), Error);

  const auto j = summary_to_json(s);
  EXPECT_TRUE(j["groups"][0]["tasks_open_over_600s"].is_number_integer());
  EXPECT_EQ(j["groups"][0]["oldest_open_task_s"], 1900.25);
  const std::string md = render_summary_md(s);
  EXPECT_NE(
      md.find("| Longest task (s) | × optimal | Oldest open (s) | Open > 600 s | Task p95 (s) |"),
      std::string::npos)
      << md;
  EXPECT_NE(md.find("| 2400 | 9.5 | 1900 | 3 | 450 |"), std::string::npos) << md;
}

TEST(Summary, MarkdownHasTableTwoInPaperOrderBesideThePaper) {
  std::vector<TrialResult> t;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    for (int robots : {5, 10}) {
      t.push_back(trial("naive", robots, seed, 100));
      t.push_back(trial("fragment-space-time", robots, seed, 94 + static_cast<int>(seed)));
      t.push_back(trial("pp-name", robots, seed, 50));
      t.push_back(trial("pbs", robots, seed, 30));
    }
  }
  const std::string md = render_summary_md(summarize(t));
  EXPECT_NE(md.find("| Planner | | 5 | 10 | Range |"), std::string::npos) << md;
  // 95, 96, 97 %: mean 96, sd 1, CI = 4.3026527 / sqrt 3 = 2.48.
  EXPECT_NE(md.find("| FP (space-time) | ours | 96.0 ± 2.5 | 96.0 ± 2.5 | 96–96 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| | paper | 95.70 | 95.92 | 96–96 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| PP (name) | ours | 50.0 ± 0.0 |"), std::string::npos) << md;
  const auto pp = md.find("| PP (name) | ours");
  const auto pbs = md.find("| PBS | ours");
  const auto fp = md.find("| FP (space-time) | ours");
  EXPECT_LT(pp, pbs);
  EXPECT_LT(pbs, fp);
  EXPECT_EQ(md.find("| Naive | ours"), std::string::npos);  // naive is the 100 % baseline
  EXPECT_NE(md.find("**Trials:** 24 · **seeds:** 3 (1, 2, 3)"), std::string::npos) << md;
  EXPECT_NE(md.find("**collisions, non-naive planners:** 0"), std::string::npos) << md;
}

TEST(Summary, JsonSchemaKeys) {
  const Summary s = summarize({trial("naive", 5, 1, 100), trial("naive", 5, 2, 90),
                               trial("pbs", 5, 1, 50), trial("pbs", 5, 2, 45)});
  const auto j = summary_to_json(s);
  auto keys = [](const nlohmann::json& o) {
    std::set<std::string> k;
    for (const auto& [key, v] : o.items()) k.insert(key);
    return k;
  };
  EXPECT_EQ(keys(j), (std::set<std::string>{"format", "version", "confidence", "totals", "groups",
                                            "planners", "table2", "ranges", "poe_by_planner",
                                            "fleet_size", "paper_table2"}));
  EXPECT_EQ(j["format"], "mrpp-summary");
  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(
      keys(j["totals"]),
      (std::set<std::string>{"trials", "maps", "planners", "fleet_sizes", "seeds", "durations_s",
                             "collisions_naive", "collisions_other", "deadlocks_detected",
                             "deadlocks_resolved", "collision_trials", "unresolved_trials"}));
  ASSERT_EQ(j["groups"].size(), 2u);
  EXPECT_EQ(keys(j["groups"][0]), (std::set<std::string>{"map",
                                                         "planner",
                                                         "label",
                                                         "robots",
                                                         "seeds",
                                                         "throughput",
                                                         "poe_avg",
                                                         "poe_task",
                                                         "duration_s",
                                                         "collisions_node",
                                                         "collisions_edge",
                                                         "collisions_crossing",
                                                         "deadlocks_detected",
                                                         "deadlocks_resolved",
                                                         "longest_stuck_s",
                                                         "runs_stuck_at_end",
                                                         "longest_task_s",
                                                         "longest_task_x_optimal",
                                                         "oldest_open_task_s",
                                                         "tasks_open_over_600s",
                                                         "task_p95_s",
                                                         "plan_us_p50",
                                                         "plan_us_p95",
                                                         "wall_s",
                                                         "throughput_without_noise",
                                                         "throughput_loss",
                                                         "delay_time_s",
                                                         "tasks_lost",
                                                         "late_wait_s"}));
  EXPECT_EQ(keys(j["groups"][0]["throughput"]),
            (std::set<std::string>{"n", "mean", "sd", "ci95", "min", "max", "median"}));
  ASSERT_EQ(j["table2"].size(), 1u);
  EXPECT_EQ(keys(j["table2"][0]),
            (std::set<std::string>{"map", "planner", "label", "robots", "method", "percent",
                                   "unpaired", "paper"}));
  EXPECT_EQ(j["table2"][0]["label"], "PBS");
  EXPECT_DOUBLE_EQ(j["table2"][0]["percent"]["mean"].get<double>(), 50.0);
  EXPECT_EQ(keys(j["ranges"][0]),
            (std::set<std::string>{"map", "planner", "label", "min", "max", "fleet_sizes"}));
  EXPECT_EQ(keys(j["poe_by_planner"][0]),
            (std::set<std::string>{"map", "planner", "label", "trials", "poe_avg", "poe_task"}));
  EXPECT_EQ(keys(j["fleet_size"][0]),
            (std::set<std::string>{"map", "planner", "label", "knee_robots", "knee_throughput",
                                   "best_robots", "best_throughput", "threshold",
                                   "threshold_throughput"}));
  EXPECT_EQ(j["paper_table2"]["fleet_sizes"], nlohmann::json({5, 6, 7, 8, 9, 10}));
  EXPECT_EQ(j["paper_table2"]["rows"].size(), 6u);
}

// ---- fleet-size knee ------------------------------------------------------------------------

/// Three seeds per fleet size whose mean is `mean[i]` tasks per trial at `robots[i]`.
std::vector<TrialResult> curve(const std::string& planner, const std::vector<int>& robots,
                               const std::vector<int>& mean, double duration_s = 3600) {
  std::vector<TrialResult> out;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    for (int d : {-1, 0, 1}) {
      TrialResult t = trial(planner, robots[i], static_cast<std::uint64_t>(d + 2), mean[i] + d);
      t.duration_s = duration_s;
      out.push_back(t);
    }
  }
  return out;
}

const nlohmann::json& knee_json(const nlohmann::json& j, const std::string& planner) {
  for (const auto& k : j["fleet_size"]) {
    if (k["planner"] == planner) return k;
  }
  throw std::runtime_error("no knee for " + planner);
}

TEST(FleetKnee, RisingThenFlatCurveHasItsKneeWhereItFlattens) {
  // 95 % of 100 is 95: 94 at 10 robots misses it, 96 at 15 makes it.
  const Summary s = summarize(curve("fragment-space-time", {5, 10, 15, 20}, {60, 94, 96, 100}));
  const auto j = summary_to_json(s);
  ASSERT_EQ(j["fleet_size"].size(), 1u);
  const auto& k = knee_json(j, "fragment-space-time");
  EXPECT_EQ(k["map"], "farm");
  EXPECT_EQ(k["label"], "FP (space-time)");
  EXPECT_EQ(k["knee_robots"], 15);
  EXPECT_DOUBLE_EQ(k["knee_throughput"].get<double>(), 96.0);
  EXPECT_EQ(k["best_robots"], 20);
  EXPECT_DOUBLE_EQ(k["best_throughput"].get<double>(), 100.0);
  EXPECT_DOUBLE_EQ(k["threshold"].get<double>(), 0.95);
  EXPECT_DOUBLE_EQ(k["threshold_throughput"].get<double>(), 95.0);
  const std::string md = render_summary_md(s);
  EXPECT_NE(md.find("### Fleet size (knee of the throughput curve)"), std::string::npos) << md;
  EXPECT_NE(md.find("| Planner | Knee (robots) | Throughput at knee | Best (robots) | Best "
                    "throughput |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| FP (space-time) | 15 | 96.0 | 20 | 100.0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("adding robots beyond the knee buys under 5 %"), std::string::npos) << md;
}

TEST(FleetKnee, FallingCurveHasItsKneeAtTheSmallestFleet) {
  const auto j = summary_to_json(summarize(curve("pbs", {5, 10, 20, 40}, {85, 59, 32, 11})));
  const auto& k = knee_json(j, "pbs");
  EXPECT_EQ(k["knee_robots"], 5);
  EXPECT_EQ(k["best_robots"], 5);
  EXPECT_DOUBLE_EQ(k["best_throughput"].get<double>(), 85.0);
  EXPECT_DOUBLE_EQ(k["knee_throughput"].get<double>(), 85.0);
}

TEST(FleetKnee, TiesGoToTheSmallerFleet) {
  // Best 80 at both 10 and 20: the best is the smaller fleet; 76 at 5 is exactly 95 % of 80.
  auto t = curve("pp-name", {5, 10, 20}, {76, 80, 80});
  const auto flat = curve("naive", {5, 10, 20}, {50, 50, 50});
  t.insert(t.end(), flat.begin(), flat.end());
  const Summary s = summarize(t);
  const auto j = summary_to_json(s);
  ASSERT_EQ(j["fleet_size"].size(), 2u);
  EXPECT_EQ(j["fleet_size"][0]["planner"], "naive");  // paper order
  const auto& pp = knee_json(j, "pp-name");
  EXPECT_EQ(pp["best_robots"], 10);
  EXPECT_EQ(pp["knee_robots"], 5);
  EXPECT_DOUBLE_EQ(pp["threshold_throughput"].get<double>(), 76.0);
  const auto& naive = knee_json(j, "naive");
  EXPECT_EQ(naive["best_robots"], 5);
  EXPECT_EQ(naive["knee_robots"], 5);
  const std::string md = render_summary_md(s);
  EXPECT_NE(md.find("| PP (name) | 5 | 76.0 | 10 | 80.0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| Naive | 5 | 50.0 | 5 | 50.0 |"), std::string::npos) << md;
}

TEST(FleetKnee, SingleFleetSizeIsItsOwnKneeAndThroughputIsPerHour) {
  // 30 tasks in half an hour is 60 tasks/h.
  const Summary s = summarize(curve("pbs", {8}, {30}, 1800));
  const auto j = summary_to_json(s);
  const auto& k = knee_json(j, "pbs");
  EXPECT_EQ(k["knee_robots"], 8);
  EXPECT_EQ(k["best_robots"], 8);
  EXPECT_DOUBLE_EQ(k["best_throughput"].get<double>(), 60.0);
  EXPECT_DOUBLE_EQ(k["threshold_throughput"].get<double>(), 57.0);
  EXPECT_NE(render_summary_md(s).find("| PBS | 8 | 60.0 | 8 | 60.0 |"), std::string::npos);
}

TEST(FleetKnee, EachMapHasItsOwnKnee) {
  auto t = curve("pbs", {5, 10}, {50, 100});
  auto other = curve("pbs", {5, 10}, {100, 50});
  for (auto& x : other) x.map = "other";
  t.insert(t.end(), other.begin(), other.end());
  const auto knees = fleet_knees(summarize(t).groups);
  ASSERT_EQ(knees.size(), 2u);
  EXPECT_EQ(knees[0].map, "farm");
  EXPECT_EQ(knees[0].knee_robots, 10);
  EXPECT_EQ(knees[1].map, "other");
  EXPECT_EQ(knees[1].knee_robots, 5);
}

// ---- figures -------------------------------------------------------------------------------

TEST(Figures, ScriptDrawsSixNonEmptyFiles) {
  if (!python_has_matplotlib()) {
    GTEST_SKIP() << "/usr/bin/python3 lacks matplotlib (apt-get install -y python3-matplotlib)";
  }
  TempDir dir("aggregate", "figures");
  std::vector<TrialResult> t;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    for (int robots = 5; robots <= 7; ++robots) {
      for (const auto& p : mrpp::planners::planner_registry()) {
        const int base = 18 * robots;
        const int thr = p.name == kBaselinePlanner ? base : base * 2 / 3 + static_cast<int>(seed);
        t.push_back(trial(std::string(p.name), robots, seed, thr,
                          p.name == kBaselinePlanner ? 1.0 : 1.1 + 0.02 * seed));
      }
    }
  }
  t.back().poe_avg = std::nan("");  // a trial without completed tasks is drawn without POE
  {
    std::ofstream out(dir.path() / "trials.csv");
    write_trials_csv(out, t);
    std::ofstream js(dir.path() / "summary.json");
    js << summary_to_json(summarize(t)).dump(2);
  }
  fs::create_directories(dir.path() / "fig");
  draw_figures(dir.path() / "summary.json", dir.path() / "trials.csv", dir.path() / "fig");
  expect_figures(dir.path() / "fig");
}

TEST(Figures, MissingPythonOrMatplotlibIsAClearError) {
  TempDir dir("aggregate", "nopython");
  try {
    draw_figures(dir.path() / "summary.json", dir.path() / "trials.csv", dir.path(),
                 "/nonexistent/python3");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/python3 not found"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("--no-plots"), std::string::npos);
  }
  // A "python" that behaves as plot_figures.py does without matplotlib (exit 3).
  const fs::path fake = dir.path() / "python3";
  write_file(fake, "#!/bin/sh\necho 'No module named matplotlib' >&2\nexit 3\n");
  fs::permissions(fake, fs::perms::owner_all);
  try {
    draw_figures(dir.path() / "summary.json", dir.path() / "trials.csv", dir.path(), fake);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("matplotlib is not installed"), std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(fs::is_regular_file(find_plot_script()));
}

TEST(Figures, ScriptReportsASummaryThatIsNotOne) {
  TempDir dir("aggregate", "badsummary");
  write_file(dir.path() / "trials.csv",
             "map,planner,robots,seed,duration_s,throughput,poe_avg\nm,pbs,5,1,3600,5,1.1\n");
  write_file(dir.path() / "summary.json", R"({"format": "something-else"})");
  try {
    draw_figures(dir.path() / "summary.json", dir.path() / "trials.csv", dir.path());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not an mrpp summary"), std::string::npos) << e.what();
  }
}

// The figures take their planners, labels and order from summary.json (the registry's), so
// the script keeps no planner table of its own.
TEST(Figures, SummaryCarriesThePlannersWithRegistryLabelsAndRanks) {
  const auto j =
      summary_to_json(summarize({trial("corridor", 5, 1, 10, 1.2), trial("naive", 5, 1, 20, 1.0),
                                 trial("zz-unregistered", 5, 1, 5, 1.5)}));
  ASSERT_EQ(j["planners"].size(), 3u);
  EXPECT_EQ(j["planners"][0]["name"], "naive");
  EXPECT_EQ(j["planners"][0]["label"], "Naive");
  EXPECT_EQ(j["planners"][0]["rank"], 0);
  EXPECT_EQ(j["planners"][1]["label"], mrpp::planners::planner_info("corridor").label);
  EXPECT_EQ(j["planners"][1]["rank"], mrpp::planners::planner_rank("corridor"));
  EXPECT_EQ(j["planners"][2]["label"], "zz-unregistered");
  EXPECT_EQ(j["planners"][2]["rank"], mrpp::planners::planner_registry().size());
}

TEST(Figures, ScriptReportsBadCsvWithItsLine) {
  TempDir dir("aggregate", "badcsv");
  write_file(dir.path() / "trials.csv",
             "map,planner,robots,seed,duration_s,throughput,poe_avg\nm,pbs,five,1,3600,5,1.1\n");
  write_file(dir.path() / "summary.json",
             summary_to_json(summarize({trial("pbs", 5, 1, 5, 1.1)})).dump());
  try {
    draw_figures(dir.path() / "summary.json", dir.path() / "trials.csv", dir.path());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos) << e.what();
  }
}

// ---- mrpp aggregate ------------------------------------------------------------------------

/// Hand-written per-trial files: naive and pbs at 5 robots, seeds 1 and 2, plus a job spec.
void write_runs(const fs::path& runs) {
  write_trial_json(runs / "naive-5-1.json", trial("naive", 5, 1, 100, 1.0));
  write_trial_json(runs / "naive-5-2.json", trial("naive", 5, 2, 80, 1.0));
  write_trial_json(runs / "sub" / "pbs-5-1.json", trial("pbs", 5, 1, 50, 1.2));
  write_trial_json(runs / "sub" / "pbs-5-2.json", trial("pbs", 5, 2, 60, 1.4));
  write_file(runs / "jobs.json", R"({"jobs": []})");
}

TEST(AggregateCommand, MergesTrialFilesIntoCsvAndSummaries) {
  TempDir dir("aggregate", "cli");
  write_runs(dir.path() / "runs");
  const fs::path out = dir.path() / "out";
  const RunResult r =
      run((dir.path() / "runs").string() + " --out " + out.string() + " --no-plots");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("aggregated 4 trials"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("jobs.json (not a trial file)"), std::string::npos) << r.output;

  std::ifstream csv(out / "trials.csv");
  const auto trials = read_trials_csv(csv, "trials.csv");
  ASSERT_EQ(trials.size(), 4u);
  EXPECT_EQ(trials[0].planner, "naive");  // paper order, then seed
  EXPECT_EQ(trials[3].planner, "pbs");
  EXPECT_EQ(trials[3].seed, 2u);

  const auto j = nlohmann::json::parse(read_text(out / "summary.json"));
  ASSERT_EQ(j["table2"].size(), 1u);
  EXPECT_DOUBLE_EQ(j["table2"][0]["percent"]["mean"].get<double>(), 62.5);
  EXPECT_NEAR(j["table2"][0]["percent"]["ci95"].get<double>(), 12.7062047 * 12.5, 1e-6);
  EXPECT_EQ(j["totals"]["trials"], 4);
  const std::string md = read_text(out / "summary.md");
  EXPECT_NE(md.find("| PBS | ours | 62.5 ± 158.8 |"), std::string::npos) << md;
  EXPECT_FALSE(fs::exists(out / "fig_throughput_vs_poe.png"));
  // No staging folder is left behind.
  for (const auto& e : fs::directory_iterator(out)) {
    EXPECT_NE(e.path().filename().string().front(), '.') << e.path();
  }
}

TEST(AggregateCommand, DefaultOutputIsTheFirstDirAndRerunsDoNotReadTheirOutput) {
  TempDir dir("aggregate", "rerun");
  write_runs(dir.path());
  ASSERT_EQ(run(dir.path().string() + " --no-plots").code, 0);
  ASSERT_TRUE(fs::exists(dir.path() / "trials.csv"));
  const RunResult again = run(dir.path().string() + " --no-plots");
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_NE(again.output.find("aggregated 4 trials"), std::string::npos) << again.output;
}

TEST(AggregateCommand, MergesCsvFromAnotherMachineWithJsonFiles) {
  TempDir dir("aggregate", "merge");
  write_runs(dir.path() / "a");
  {
    fs::create_directories(dir.path() / "b");
    std::ofstream out(dir.path() / "b" / "trials.csv");
    write_trials_csv(out, {trial("naive", 6, 1, 120), trial("pbs", 6, 1, 30)});
  }
  const fs::path out = dir.path() / "merged";
  const RunResult r = run((dir.path() / "a").string() + " " + (dir.path() / "b").string() +
                          " --out " + out.string() + " --no-plots");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto j = nlohmann::json::parse(read_text(out / "summary.json"));
  EXPECT_EQ(j["totals"]["trials"], 6);
  EXPECT_EQ(j["totals"]["fleet_sizes"], nlohmann::json({5, 6}));
}

TEST(AggregateCommand, DuplicateTrialIsAnErrorNamingBothFilesAndWritesNothing) {
  TempDir dir("aggregate", "dupcli");
  write_runs(dir.path() / "runs");
  write_trial_json(dir.path() / "runs" / "again.json", trial("pbs", 5, 2, 61, 1.4));
  const fs::path out = dir.path() / "out";
  fs::create_directories(out);
  write_file(out / "summary.md", "previous run\n");
  const RunResult r =
      run((dir.path() / "runs").string() + " --out " + out.string() + " --no-plots");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("duplicate trial"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("again.json"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("pbs-5-2.json"), std::string::npos) << r.output;
  EXPECT_EQ(read_text(out / "summary.md"), "previous run\n");
  EXPECT_FALSE(fs::exists(out / "trials.csv"));
}

TEST(AggregateCommand, NoTrialsIsAnError) {
  TempDir dir("aggregate", "empty");
  const RunResult r = run(dir.path().string() + " --no-plots");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("no trials found"), std::string::npos) << r.output;
}

TEST(AggregateCommand, WritesTheFiguresToo) {
  if (!python_has_matplotlib()) {
    GTEST_SKIP() << "/usr/bin/python3 lacks matplotlib (apt-get install -y python3-matplotlib)";
  }
  TempDir dir("aggregate", "cliplots");
  write_runs(dir.path() / "runs");
  const fs::path out = dir.path() / "out";
  const RunResult r = run((dir.path() / "runs").string() + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  expect_figures(out);
  EXPECT_TRUE(fs::exists(out / "summary.md"));
}

}  // namespace
}  // namespace mrpp::experiment
