// Execution noise (docs/noise.md): delays, speed noise, dwell and breakdowns must never cost
// safety (every planner but Naive stays collision-free, checked by the independent trace
// validator), must not cost liveness where a way around a broken robot exists, must be
// deterministic, and must leave the traces of runs without noise exactly as they were.

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mrpp/io/map_file.hpp"
#include "mrpp/map/default_map.hpp"
#include "mrpp/planners/registry.hpp"
#include "mrpp/planning/planner.hpp"
#include "mrpp/sim/simulator.hpp"
#include "support/ascii_map.hpp"
#include "support/trace_validator.hpp"
#include "support/traced_run.hpp"

namespace {

using mrpp::map::Map;
using mrpp::sim::NoiseConfig;

std::shared_ptr<const Map> default_map() {
  return mrpp::map::default_map();
}

std::shared_ptr<const Map> clockhouse() {
  static const auto m = std::make_shared<const Map>(mrpp::io::read_map(
      std::filesystem::path(MRPP_DATA_DIR) / "maps" / "clockhouse_transportation_rowtagged.tmap2"));
  return m;
}

// A headland loop with a dead-end row off it (the conformance suite's map).
const char* const kDeadEndRow = R"(
h1-----h2-----h3-----h4-----h5
|                           |
h6-----h7-----h8-----h9-----h10
              |
              d1
              |
              d2
              |
              d3
)";

std::shared_ptr<const Map> dead_end() {
  static const auto m = std::make_shared<const Map>(mrpp::test::ascii_map("dead_end", kDeadEndRow));
  return m;
}

using NoisyRun = mrpp::test::TracedRun;

NoisyRun simulate(const std::string& planner, std::shared_ptr<const Map> map, int robots,
                  double duration, std::uint64_t seed, const NoiseConfig& noise,
                  std::vector<mrpp::sim::RobotSpec> fleet = {}) {
  mrpp::sim::SimulationConfig c;
  c.map = std::move(map);
  c.fleet = fleet.empty() ? mrpp::sim::uniform_fleet(robots, 0.8) : std::move(fleet);
  c.planner = planner;
  c.duration = duration;
  c.seed = seed;
  c.noise = noise;
  return mrpp::test::run_traced(c);
}

std::vector<std::string> planners_but_naive() {
  std::vector<std::string> out;
  for (const auto& p : mrpp::planners::planner_registry()) {
    if (!mrpp::planners::make_planner(p.name)->allows_collisions()) out.push_back(p.name);
  }
  return out;
}

// SplitMix64, to draw the property test's cases from one fixed seed.
struct Draw {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  double uniform(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(next() >> 11) * 0x1.0p-53;
  }
};

std::size_t count_type(const std::string& trace, const std::string& type) {
  const std::string needle = "{\"type\":\"" + type + "\"";
  std::size_t n = 0;
  for (std::size_t at = trace.find(needle); at != std::string::npos;
       at = trace.find(needle, at + 1))
    ++n;
  return n;
}

// ---- safety under noise: a property over random seeds and settings -------------------------

class NoiseSafety : public ::testing::TestWithParam<std::string> {};

TEST_P(NoiseSafety, NoCollisionAtAnyDelayProbabilityWithDwellAndBreakdowns) {
  const std::string planner = GetParam();
  Draw draw{0xC0FFEEULL};
  struct Case {
    const char* map;
    std::shared_ptr<const Map> m;
    int robots;
    double duration;
  };
  const std::vector<Case> cases = {{"default", default_map(), 10, 900.0},
                                   {"clockhouse", clockhouse(), 8, 600.0},
                                   {"dead_end", dead_end(), 3, 900.0}};
  int delays = 0, breakdowns = 0, dwells = 0;
  for (double p : {0.0, 0.001, 0.01, 0.05, 0.2}) {
    for (const Case& k : cases) {
      NoiseConfig n;
      n.delay_p = p;
      if (draw.next() % 2) {
        n.delay_factor = draw.uniform(1.5, 6.0);
      } else {
        n.delay_pause_s = draw.uniform(1.0, 30.0);
      }
      n.speed_noise = draw.uniform(0.0, 0.3);
      n.dwell_s = draw.uniform(0.0, 15.0);
      n.dwell_random_s = draw.uniform(0.0, 15.0);
      n.breakdown_rate = draw.uniform(0.5, 4.0);
      n.repair_mean_s = draw.uniform(20.0, 200.0);
      n.permanent_share = draw.uniform(0.0, 0.3);
      const std::uint64_t seed = draw.next() % 1000;
      SCOPED_TRACE(std::string(k.map) + " seed " + std::to_string(seed) + " noise " + n.label());
      const NoisyRun r = simulate(planner, k.m, k.robots, k.duration, seed, n);
      const auto report = mrpp::trace_check::validate_trace(r.trace);
      EXPECT_TRUE(report.valid()) << report.describe();
      EXPECT_EQ(r.result.metrics.collisions(), 0);
      EXPECT_EQ(report.metrics.collisions(), 0);
      EXPECT_EQ(r.result.metrics.throughput, report.metrics.throughput);
      // The trace records every noise event the run counted.
      EXPECT_EQ(count_type(r.trace, "breakdown"),
                static_cast<std::size_t>(r.result.noise.breakdowns));
      EXPECT_EQ(count_type(r.trace, "delay"), static_cast<std::size_t>(r.result.noise.delays));
      EXPECT_EQ(count_type(r.trace, "dwell"), static_cast<std::size_t>(r.result.noise.dwells));
      delays += r.result.noise.delays;
      breakdowns += r.result.noise.breakdowns;
      dwells += r.result.noise.dwells;
    }
  }
  // The property was exercised: every kind of noise happened.
  EXPECT_GT(delays, 0);
  EXPECT_GT(breakdowns, 0);
  EXPECT_GT(dwells, 0);
}

INSTANTIATE_TEST_SUITE_P(Registry, NoiseSafety, ::testing::ValuesIn(planners_but_naive()),
                         [](const auto& info) {
                           std::string s = info.param;
                           for (char& c : s)
                             if (c == '-') c = '_';
                           return s;
                         });

// ---- liveness: a robot broken for good on a loop is routed around ---------------------------

// Three headlands joined by five rows, a grid; r0 stands at b3 in the middle and fails for good
// at once. Every other node stays reachable from every other along two disjoint ways, so nobody
// may wait for it forever: the three others keep completing tasks and none stands stuck at the
// end. (On a single loop the others could not pass each other around the broken robot: no way
// around exists there, and the test would ask the impossible.)
const char* const kGrid = R"(
a1-----a2-----a3-----a4-----a5
|      |      |      |      |
b1-----b2-----b3-----b4-----b5
|      |      |      |      |
c1-----c2-----c3-----c4-----c5
)";

class BrokenRobot : public ::testing::TestWithParam<std::string> {};

TEST_P(BrokenRobot, NeverMakesAnotherWaitForeverWhereAWayAroundExists) {
  const auto map = std::make_shared<const Map>(mrpp::test::ascii_map("grid", kGrid));
  std::vector<mrpp::sim::RobotSpec> fleet = mrpp::sim::uniform_fleet(4, 0.8);
  fleet[0].start = "b3";
  fleet[1].start = "a1";
  fleet[2].start = "c5";
  fleet[3].start = "a4";
  NoiseConfig n;
  n.fail_at["r0"] = 0.0;
  const NoisyRun r = simulate(GetParam(), map, 4, 1800.0, 4, n, fleet);
  const auto report = mrpp::trace_check::validate_trace(r.trace);
  EXPECT_TRUE(report.valid()) << report.describe();
  EXPECT_EQ(r.result.noise.permanent_failures, 1);
  EXPECT_NE(r.trace.find(R"({"type":"breakdown","t":0,"robot":"r0","node":"b3","permanent":true)"),
            std::string::npos);
  const auto& m = r.result.metrics;
  ASSERT_EQ(m.tasks_per_robot.size(), 4u);
  EXPECT_EQ(m.tasks_per_robot[0], 0);
  // On this grid at 0.8 m/s a task takes well under a minute; 1800 s give dozens.
  for (std::size_t i = 1; i < 4; ++i) EXPECT_GE(m.tasks_per_robot[i], 10) << "r" << i;
  EXPECT_EQ(m.robots_stuck_at_end, 0);
  EXPECT_LT(m.longest_stuck_s, 300.0);
}

INSTANTIATE_TEST_SUITE_P(Registry, BrokenRobot, ::testing::ValuesIn(planners_but_naive()),
                         [](const auto& info) {
                           std::string s = info.param;
                           for (char& c : s)
                             if (c == '-') c = '_';
                           return s;
                         });

// ---- determinism -------------------------------------------------------------------------

NoiseConfig everything_on() {
  NoiseConfig n;
  n.delay_p = 0.05;
  n.speed_noise = 0.2;
  n.dwell_s = 5.0;
  n.dwell_random_s = 10.0;
  n.breakdown_rate = 2.0;
  n.repair_mean_s = 60.0;
  n.permanent_share = 0.2;
  return n;
}

TEST(NoiseDeterminism, SameSeedAndSettingsGiveTheSameBytes) {
  for (const std::string& planner : {std::string("fragment-space-time"), std::string("pbs")}) {
    const NoisyRun a = simulate(planner, default_map(), 8, 900.0, 3, everything_on());
    const NoisyRun b = simulate(planner, default_map(), 8, 900.0, 3, everything_on());
    EXPECT_TRUE(a.trace == b.trace) << planner;
    const NoisyRun other = simulate(planner, default_map(), 8, 900.0, 4, everything_on());
    EXPECT_FALSE(a.trace == other.trace) << planner;
    NoiseConfig less = everything_on();
    less.delay_p = 0.2;
    const NoisyRun c = simulate(planner, default_map(), 8, 900.0, 3, less);
    EXPECT_FALSE(a.trace == c.trace) << planner;
  }
}

// Noise draws from streams of its own: the robots' starts and their first tasks (drawn before
// any noise can act) are those of the run without noise.
TEST(NoiseDeterminism, TaskStreamIsThatOfTheRunWithoutNoise) {
  auto first_lines = [](const std::string& trace, std::size_t n) {
    std::istringstream in(trace);
    std::string line, out;
    for (std::size_t i = 0; i < n && std::getline(in, line); ++i) {
      if (i == 0) line = line.substr(0, line.find(",\"noise\""));  // header: settings added
      out += line + "\n";
    }
    return out;
  };
  const NoisyRun off = simulate("fragment-space-time", default_map(), 8, 300.0, 5, NoiseConfig{});
  const NoisyRun on = simulate("fragment-space-time", default_map(), 8, 300.0, 5, everything_on());
  std::string off_header = first_lines(off.trace, 1);
  std::string on_header = first_lines(on.trace, 1);
  off_header.pop_back();  // drop "\n" and the closing brace, which the noise object precedes
  off_header.pop_back();
  EXPECT_EQ(on_header.substr(0, off_header.size()), off_header);
  // Lines 2..9: the eight first tasks.
  EXPECT_EQ(first_lines(on.trace, 9).substr(first_lines(on.trace, 1).size()),
            first_lines(off.trace, 9).substr(first_lines(off.trace, 1).size()));
}

// ---- the validator catches broken noise rules -------------------------------------------

// A noisy trace, changed one line at a time: each change must be caught.
TEST(NoiseValidator, CatchesEachBrokenNoiseRule) {
  NoiseConfig n = everything_on();
  n.permanent_share = 0.0;  // repairs to drop
  n.breakdown_rate = 6.0;
  const NoisyRun r = simulate("fragment-space-time", default_map(), 6, 1800.0, 2, n);
  ASSERT_TRUE(mrpp::trace_check::validate_trace(r.trace).valid());
  std::vector<std::string> lines;
  {
    std::istringstream in(r.trace);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
  }
  auto joined = [](const std::vector<std::string>& ls) {
    std::string t;
    for (const auto& l : ls) t += l + "\n";
    return t;
  };
  auto first = [&](const std::string& type, auto&& pred) -> std::size_t {
    for (std::size_t i = 0; i < lines.size(); ++i) {
      if (lines[i].rfind("{\"type\":\"" + type + "\"", 0) != 0) continue;
      if (pred(nlohmann::json::parse(lines[i]))) return i;
    }
    return lines.size();
  };
  auto any = [](const nlohmann::json&) { return true; };

  // A delay whose actual time is not above nominal.
  const std::size_t d = first("delay", any);
  ASSERT_LT(d, lines.size());
  {
    auto ls = lines;
    auto j = nlohmann::json::parse(ls[d]);
    j["actual"] = j["nominal"];
    ls[d] = j.dump();
    EXPECT_TRUE(mrpp::trace_check::validate_trace(joined(ls)).mentions("not above nominal"));
  }
  // A breakdown that loses a task the robot does not have.
  const std::size_t b =
      first("breakdown", [](const nlohmann::json& j) { return j["task_lost"].is_string(); });
  ASSERT_LT(b, lines.size());
  {
    auto ls = lines;
    auto j = nlohmann::json::parse(ls[b]);
    j["task_lost"] = j["node"];
    ls[b] = j.dump();
    EXPECT_TRUE(
        mrpp::trace_check::validate_trace(joined(ls)).mentions("loses a task it does not have"));
  }
  // A repair left out: the robot then gets a task (or departs) while broken.
  const std::size_t k = first("repair", any);
  ASSERT_LT(k, lines.size());
  {
    auto ls = lines;
    ls.erase(ls.begin() + static_cast<std::ptrdiff_t>(k));
    EXPECT_TRUE(mrpp::trace_check::validate_trace(joined(ls)).mentions("while broken"));
  }
  // A dwell that ends before it starts.
  const std::size_t w = first("dwell", any);
  ASSERT_LT(w, lines.size());
  {
    auto ls = lines;
    auto j = nlohmann::json::parse(ls[w]);
    j["until"] = j["t"];
    ls[w] = j.dump();
    EXPECT_TRUE(mrpp::trace_check::validate_trace(joined(ls)).mentions("dwell ends before"));
  }
}

// ---- noise off: the traces of before, byte for byte ---------------------------------------

// FNV-1a (64 bit) of a trace without its summary line: scripts/noise_off_golden.py computes
// the same over the output of the mrpp binary of before the noise model (the commit is named in
// the golden file), so any change to a noise-free run shows here. The summary is left out so that
// new summary fields do not count as a change of the run.
std::uint64_t fnv1a_without_summary(const std::string& trace) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  std::istringstream in(trace);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("{\"type\":\"summary\"", 0) == 0) continue;
    for (char c : line + "\n") {
      h ^= static_cast<unsigned char>(c);
      h *= 0x100000001b3ULL;
    }
  }
  return h;
}

std::string fmt_hash(std::uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

TEST(NoiseOff, TracesAreByteIdenticalToThoseBeforeTheNoiseModel) {
  std::ifstream in(std::filesystem::path(MRPP_DATA_DIR).parent_path() / "tests" / "sim" /
                   "noise_off_golden.txt");
  ASSERT_TRUE(in) << "tests/sim/noise_off_golden.txt is missing";
  int checked = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream row(line);
    std::string planner, map_name;
    int robots = 0;
    double duration = 0.0;
    std::uint64_t seed = 0;
    std::string hash;
    row >> planner >> map_name >> robots >> duration >> seed >> hash;
    ASSERT_FALSE(row.fail()) << line;
    const auto map = map_name == "default" ? default_map() : clockhouse();
    const NoisyRun r = simulate(planner, map, robots, duration, seed, NoiseConfig{});
    EXPECT_EQ(fmt_hash(fnv1a_without_summary(r.trace)), hash) << line;
    ++checked;
  }
  EXPECT_GE(checked, 14);
}

}  // namespace
