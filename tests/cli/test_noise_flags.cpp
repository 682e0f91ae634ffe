// The execution-noise options of `simulate`, `trial` and `experiment`: bounded, refused with
// exit 2 and one line; an experiment's --delay-p list is a grid axis with its own noise.csv.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>

#include "mrpp/experiment/trials.hpp"
#include "mrpp/io/files.hpp"
#include "support/mrpp_cli.hpp"
#include "support/temp_files.hpp"

namespace {

using mrpp::test::fails_cleanly;
using mrpp::test::run_mrpp;

TEST(NoiseFlags, OutOfRangeValuesAreRefusedInOneLine) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"simulate", "--delay-p", "1.5"}, "--delay-p"},
      {{"simulate", "--delay-p", "nan"}, "--delay-p"},
      {{"simulate", "--delay-factor", "0.5"}, "--delay-factor"},
      {{"simulate", "--delay-pause", "-1"}, "--delay-pause"},
      {{"simulate", "--speed-noise", "2"}, "--speed-noise"},
      {{"simulate", "--dwell", "1e9"}, "--dwell"},
      {{"simulate", "--dwell-random", "x"}, "--dwell-random"},
      {{"simulate", "--breakdown-rate", "101"}, "--breakdown-rate"},
      {{"simulate", "--repair-time", "0"}, "--repair-time"},
      {{"simulate", "--permanent-share", "1.01"}, "--permanent-share"},
      {{"trial", "--planner", "pbs", "--robots", "3", "--seed", "1", "--out", "x.json", "--delay-p",
        "-0.1"},
       "--delay-p"},
      {{"experiment", "--delay-p", "0,0.01,2"}, "--delay-p"},
      {{"experiment", "--delay-p", "0,0.01,0.01"}, "given twice"},
      {{"experiment", "--delay-p", "0,,0.1"}, "--delay-p"},
  };
  for (const auto& [args, needle] : cases) {
    EXPECT_TRUE(fails_cleanly(run_mrpp(args), needle)) << args[0] << " " << args[1];
  }
}

TEST(NoiseFlags, ExperimentWithADelayAxisWritesNoiseCsv) {
  mrpp::test::TempDir dir("cli", "noise_flags");
  const auto out = dir.path() / "exp";
  const auto r = run_mrpp({"experiment", "--planners", "pbs,fragment-space-time", "--robots", "4",
                           "--seeds", "1", "--duration", "300", "--delay-p", "0,0.2", "--dwell",
                           "3", "--jobs", "2", "--no-plots", "--out", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = mrpp::test::read_text(out / "noise.csv");
  // Header and 2 levels x 2 planners x 1 size x 1 seed.
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5) << csv;
  EXPECT_NE(csv.find(",0.2,pbs,4,1,300,"), std::string::npos) << csv;
  const std::string trials = mrpp::test::read_text(out / "trials.csv");
  EXPECT_NE(trials.find("@delay-p=0.2"), std::string::npos) << trials;
  // noise.csv is one of the committed set: the manifest names it and its checksum holds.
  std::string why;
  EXPECT_TRUE(mrpp::files::outputs_complete(out, &why)) << why;
  EXPECT_NE(mrpp::test::read_text(out / mrpp::files::kManifestName).find("\"noise.csv\""),
            std::string::npos);
  // The trial record carries what the noise cost, paired with the same seed without noise
  // (both levels have dwell, so the pairs are extra runs).
  std::istringstream in(trials);
  const auto rows = mrpp::experiment::read_trials_csv(in, "trials.csv");
  ASSERT_EQ(rows.size(), 4u);
  double delay_time = 0.0;
  for (const auto& t : rows) {
    if (t.throughput_without_noise > 0) {
      EXPECT_EQ(t.throughput_loss,
                1.0 - static_cast<double>(t.throughput) / t.throughput_without_noise);
    } else {
      EXPECT_TRUE(std::isnan(t.throughput_loss));
    }
    delay_time += t.delay_time_s;
  }
  EXPECT_GT(delay_time, 0.0);
  // Rows come sorted by map label, so find the levels by name rather than by position.
  for (const auto& t : rows) {
    if (t.map.find("delay-p") == std::string::npos) {
      EXPECT_EQ(t.delay_time_s, 0.0) << t.map;  // the p = 0 level has dwell only
    }
    for (const auto& u : rows) {  // a planner's cell has one pair, whatever the noise level
      if (u.planner == t.planner) {
        EXPECT_EQ(u.throughput_without_noise, t.throughput_without_noise);
      }
    }
  }
}

}  // namespace
