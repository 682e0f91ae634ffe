// The experiment runner: the grid, parallel runs, emit-jobs + aggregate, bad specs.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "mrpp/core/error.hpp"
#include "mrpp/core/number_list.hpp"
#include "mrpp/experiment/aggregate.hpp"
#include "mrpp/experiment/runner.hpp"
#include "mrpp/map/default_map.hpp"
#include "mrpp/sim/simulator.hpp"
#include "support/temp_files.hpp"

namespace fs = std::filesystem;
using mrpp::experiment::ExperimentSpec;

namespace {

std::shared_ptr<const mrpp::map::Map> default_map_ptr() {
  return mrpp::map::default_map();
}

ExperimentSpec tiny_spec() {
  ExperimentSpec s;
  s.map = default_map_ptr();
  s.planners = {"naive", "pp-name", "fragment-space-time"};
  s.robots = {3, 5};
  s.seeds = {1, 2};
  s.duration_s = 300.0;
  s.jobs = 2;
  return s;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("mrpp-test-runner-" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

int run(const std::string& cmd) {
  return std::system(cmd.c_str());
}

}  // namespace

TEST(Runner, ExpandsTheGridInPlannerRobotSeedOrder) {
  const auto trials = mrpp::experiment::expand_trials(tiny_spec());
  ASSERT_EQ(trials.size(), 3u * 2u * 2u);
  EXPECT_EQ(trials[0].planner, "naive");
  EXPECT_EQ(trials[0].robots, 3);
  EXPECT_EQ(trials[0].seed, 1u);
  EXPECT_EQ(trials[1].seed, 2u);
  EXPECT_EQ(trials[2].robots, 5);
  EXPECT_EQ(trials.back().planner, "fragment-space-time");
}

TEST(Runner, ParallelRunGivesTheSameResultsAsASerialOne) {
  ExperimentSpec serial = tiny_spec();
  serial.jobs = 1;
  const auto a = mrpp::experiment::run_experiment(serial);
  const auto b = mrpp::experiment::run_experiment(tiny_spec());
  ASSERT_EQ(a.size(), b.size());
  std::size_t progress_calls = 0;
  (void)mrpp::experiment::run_experiment(tiny_spec(),
                                         [&](std::size_t, std::size_t) { ++progress_calls; });
  EXPECT_EQ(progress_calls, a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].planner, b[i].planner);
    EXPECT_EQ(a[i].seed, b[i].seed);
    EXPECT_EQ(a[i].throughput, b[i].throughput) << a[i].planner << " " << a[i].robots;
    EXPECT_EQ(a[i].poe_avg, b[i].poe_avg);
    if (a[i].planner != "naive") {
      EXPECT_EQ(a[i].collisions_total(), 0);
    }
    EXPECT_GT(a[i].throughput, 0);
  }
}

TEST(Runner, TrialCarriesTheSimulatorsStuckMetrics) {
  // PP (name) with 20 robots on the default farm leaves robots stuck at the end of an hour; the
  // trial record must carry the simulator's counts as they are.
  ExperimentSpec spec = tiny_spec();
  spec.duration_s = 3600.0;
  int stuck_trials = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const mrpp::experiment::TrialSpec trial{"pp-name", 20, seed};
    const auto t = mrpp::experiment::run_trial(spec, trial);
    mrpp::sim::SimulationConfig c;
    c.map = spec.map;
    c.fleet = mrpp::sim::uniform_fleet(trial.robots, spec.speed);
    c.planner = trial.planner;
    c.duration = spec.duration_s;
    c.seed = seed;
    const auto m = mrpp::sim::run_simulation(c).metrics;
    EXPECT_EQ(t.robots_stuck_at_end, m.robots_stuck_at_end) << "seed " << seed;
    EXPECT_EQ(t.longest_stuck_s, m.longest_stuck_s) << "seed " << seed;
    if (t.robots_stuck_at_end > 0) ++stuck_trials;
  }
  EXPECT_GT(stuck_trials, 0) << "no trial ended with a robot stuck: pick a configuration that does";
}

TEST(Runner, NoisyTrialsArePairedWithTheSameSeedWithoutNoise) {
  const auto quiet = mrpp::experiment::run_experiment(tiny_spec());
  for (const auto& t : quiet) {  // without noise the noise fields say so
    EXPECT_EQ(t.throughput_without_noise, t.throughput);
    EXPECT_EQ(t.throughput_loss, 0.0);
    EXPECT_EQ(t.delay_time_s, 0.0);
    EXPECT_EQ(t.tasks_lost, 0);
    EXPECT_EQ(t.late_wait_s, 0.0);
  }
  // A grid with a noise-off level pairs with it; one without runs the pairs itself. Both must
  // give the throughput of the grid without noise.
  mrpp::sim::NoiseConfig rough;
  rough.delay_p = 0.2;
  rough.breakdown_rate = 20.0;
  rough.repair_mean_s = 60.0;
  mrpp::sim::NoiseConfig dwell;
  dwell.dwell_s = 10.0;
  ExperimentSpec with_off = tiny_spec();
  with_off.noise = {rough, mrpp::sim::NoiseConfig{}};
  ExperimentSpec without_off = tiny_spec();
  without_off.noise = {dwell};
  std::vector<mrpp::sim::NoiseMetrics> metrics;
  const auto a = mrpp::experiment::run_experiment(with_off, {}, &metrics);
  const auto b = mrpp::experiment::run_experiment(without_off);
  ASSERT_EQ(a.size(), 2 * quiet.size());
  ASSERT_EQ(b.size(), quiet.size());
  int tasks_lost = 0;
  double delay_time = 0.0;
  int changed = 0;
  for (std::size_t i = 0; i < quiet.size(); ++i) {
    for (const auto* t : {&a[i], &b[i]}) {
      EXPECT_EQ(t->throughput_without_noise, quiet[i].throughput) << t->map << " " << i;
      EXPECT_DOUBLE_EQ(t->throughput_loss,
                       1.0 - static_cast<double>(t->throughput) / quiet[i].throughput);
      if (t->throughput != quiet[i].throughput) ++changed;
    }
    EXPECT_EQ(a[i].tasks_lost, metrics[i].tasks_lost);
    EXPECT_EQ(a[i].delay_time_s, metrics[i].delay_time_s);
    EXPECT_EQ(a[i].late_wait_s, metrics[i].late_wait_s);
    tasks_lost += a[i].tasks_lost;
    delay_time += a[i].delay_time_s;
    EXPECT_EQ(b[i].delay_time_s, 0.0);  // dwell is no delay
    // The noise-off level of the same grid is the run without noise.
    EXPECT_EQ(a[quiet.size() + i].throughput, quiet[i].throughput);
  }
  EXPECT_GT(tasks_lost, 0);
  EXPECT_GT(delay_time, 0.0);
  EXPECT_GT(changed, 0) << "noise changed no throughput: the pairing is not tested";
  // One trial on its own (mrpp trial) pairs itself the same way.
  const auto one = mrpp::experiment::run_trial(without_off, {"pp-name", 5, 2, 0});
  const auto& same = b[1 * 4 + 1 * 2 + 1];  // planners x robots x seeds order
  ASSERT_EQ(same.planner, "pp-name");
  ASSERT_EQ(same.robots, 5);
  ASSERT_EQ(same.seed, 2u);
  EXPECT_EQ(one.throughput, same.throughput);
  EXPECT_EQ(one.throughput_without_noise, same.throughput_without_noise);
}

TEST(Runner, RejectsBadSpecsBeforeRunning) {
  ExperimentSpec s = tiny_spec();
  s.planners = {"no-such-planner"};
  EXPECT_THROW(mrpp::experiment::validate_spec(s), mrpp::UnknownNameError);
  s = tiny_spec();
  s.robots = {300};  // 414 nodes cannot hold 300 robots and their goals
  EXPECT_THROW(mrpp::experiment::validate_spec(s), mrpp::ConfigError);
  s = tiny_spec();
  s.seeds.clear();
  EXPECT_THROW(mrpp::experiment::validate_spec(s), mrpp::ConfigError);
}

TEST(NumberList, ParsesRangesAndCommaLists) {
  using mrpp::text::parse_number_list;
  EXPECT_EQ(parse_number_list("5-8", "x"), (std::vector<std::int64_t>{5, 6, 7, 8}));
  EXPECT_EQ(parse_number_list("1,3,10-11", "x"), (std::vector<std::int64_t>{1, 3, 10, 11}));
  EXPECT_THROW(parse_number_list("", "x"), mrpp::ConfigError);
  EXPECT_THROW(parse_number_list("5-", "x"), mrpp::ConfigError);
  EXPECT_THROW(parse_number_list("9-5", "x"), mrpp::ConfigError);
  EXPECT_THROW(parse_number_list("a", "x"), mrpp::ConfigError);
}

// A tiny experiment end to end through the CLI, then the same grid as emitted jobs run by GNU
// parallel and merged by `mrpp aggregate`: both must give the same summary.
TEST(RunnerCli, EmitJobsThenAggregateMatchesADirectRun) {
  const fs::path dir = fresh_dir("emit");
  const std::string bin = MRPP_BINARY;
  const std::string grid =
      " --planners naive,fragment-space-time --robots 3,4 --seeds 1-2 --duration 300";
  ASSERT_EQ(run(bin + " experiment" + grid + " --jobs 2 --no-plots --out " +
                (dir / "direct").string() + " >/dev/null 2>&1"),
            0);
  ASSERT_TRUE(fs::exists(dir / "direct" / "trials.csv"));
  ASSERT_TRUE(fs::exists(dir / "direct" / "summary.md"));

  const fs::path jobs = dir / "jobs.txt";
  ASSERT_EQ(run(bin + " experiment" + grid + " --emit-jobs " + jobs.string() + " --out " +
                (dir / "emitted").string() + " >/dev/null"),
            0);
  const std::string lines = mrpp::test::read_text(jobs);
  EXPECT_EQ(std::count(lines.begin(), lines.end(), '\n'), 8);
  // GNU parallel if the machine has it (the set-up script installs it), else the shell.
  const bool have_parallel = run("command -v parallel >/dev/null 2>&1") == 0;
  const std::string runner = have_parallel ? "parallel --will-cite -j 2 < " : "bash ";
  ASSERT_EQ(run(runner + jobs.string() + " >/dev/null 2>&1"), 0);
  ASSERT_EQ(run(bin + " aggregate " + (dir / "emitted" / "trials").string() + " --no-plots --out " +
                (dir / "merged").string() + " >/dev/null 2>&1"),
            0);

  std::ifstream a(dir / "direct" / "trials.csv"), b(dir / "merged" / "trials.csv");
  auto direct = mrpp::experiment::read_trials_csv(a, "direct");
  auto merged = mrpp::experiment::read_trials_csv(b, "merged");
  ASSERT_EQ(direct.size(), 8u);
  ASSERT_EQ(merged.size(), direct.size());
  for (std::size_t i = 0; i < direct.size(); ++i) {
    EXPECT_EQ(direct[i].planner, merged[i].planner);
    EXPECT_EQ(direct[i].robots, merged[i].robots);
    EXPECT_EQ(direct[i].seed, merged[i].seed);
    EXPECT_EQ(direct[i].throughput, merged[i].throughput);
    EXPECT_EQ(direct[i].poe_avg, merged[i].poe_avg);
  }
  // The summaries agree on every number but wall-clock fields: compare Table II.
  const auto sa = mrpp::experiment::summarize(direct);
  const auto sb = mrpp::experiment::summarize(merged);
  ASSERT_EQ(sa.relative.size(), sb.relative.size());
  for (std::size_t i = 0; i < sa.relative.size(); ++i)
    EXPECT_EQ(sa.relative[i].percent.mean, sb.relative[i].percent.mean);
  fs::remove_all(dir);
}

TEST(RunnerCli, BadGridGivesOneLineAndExitTwo) {
  const fs::path dir = fresh_dir("bad");
  const std::string out = (dir / "err.txt").string();
  const int rc = run(std::string(MRPP_BINARY) + " experiment --robots 5-x --out " +
                     (dir / "o").string() + " 2>" + out + " >/dev/null");
  EXPECT_EQ(WEXITSTATUS(rc), 2);
  const std::string err = mrpp::test::read_text(out);
  EXPECT_NE(err.find("--robots"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_FALSE(fs::exists(dir / "o"));
  fs::remove_all(dir);
}
