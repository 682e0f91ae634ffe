// Hostile input through the command line: every case gets exit status 2 and one printable line
// naming the file and the thing at fault (never exit 3, a crash, a hang or a wall of text), and
// numbers out of their documented ranges are refused rather than wrapped.

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "mrpp/core/text.hpp"
#include "support/hostile_maps.hpp"
#include "support/mrpp_cli.hpp"
#include "support/temp_files.hpp"

namespace {

namespace fs = std::filesystem;
using mrpp::test::CliResult;
using mrpp::test::fails_cleanly;
using mrpp::test::read_text;
using mrpp::test::run_mrpp;

class CliHostile : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::make_unique<mrpp::test::TempDir>("cli", info->name());
  }
  std::string file(const std::string& name, const std::string& text) const {
    const fs::path p = dir_->path() / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  std::string p(const std::string& name) const { return (dir_->path() / name).string(); }
  std::unique_ptr<mrpp::test::TempDir> dir_;
};

std::vector<std::string> sim(std::vector<std::string> extra) {
  std::vector<std::string> args{"simulate", "--planner",  "naive", "--robots",
                                "2",        "--duration", "5"};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

TEST_F(CliHostile, NumbersOutOfRangeAreRefused) {
  struct Case {
    std::vector<std::string> args;
    std::string needle;
  };
  const Case cases[] = {
      {{"simulate", "--robots", "4294967301"},
       "--robots: must be a whole number from 1 to 10000, got '4294967301'"},
      {{"simulate", "--robots", "2000000000"}, "--robots: must be a whole number from 1 to 10000"},
      {{"simulate", "--robots", "0"}, "--robots: must be a whole number"},
      {{"simulate", "--robots", "-3"}, "--robots: must be a whole number"},
      {{"simulate", "--robots", "2.5"}, "--robots: must be a whole number"},
      {{"simulate", "--seed", "-1"},
       "--seed: must be a whole number from 0 to 18446744073709551615, got '-1'"},
      {{"simulate", "--seed", "18446744073709551616"}, "--seed: must be a whole number"},
      {{"simulate", "--seed", "1e3"}, "--seed: must be a whole number"},
      {{"simulate", "--replan-interval", "1e-300"},
       "--replan-interval: must be a number at least 0.01 and at most 3600"},
      {{"simulate", "--replan-interval", "0"}, "--replan-interval: must be a number"},
      {{"simulate", "--replan-interval", "7200"}, "--replan-interval: must be a number"},
      {{"simulate", "--duration", "1e300"},
       "--duration: must be a number above 0 and at most 1000000"},
      {{"simulate", "--duration", "0"}, "--duration: must be a number above 0"},
      {{"simulate", "--duration", "nan"}, "--duration: must be a number above 0"},
      {{"trial", "--planner", "naive", "--robots", "4294967301", "--seed", "1", "--out", "x.json"},
       "--robots: must be a whole number"},
      {{"trial", "--planner", "naive", "--robots", "2", "--seed", "-1", "--out", "x.json"},
       "--seed: must be a whole number"},
      {{"experiment", "--duration", "1e300"}, "--duration: must be a number above 0"},
      {{"experiment", "--jobs", "4294967297"}, "--jobs: must be a whole number from 1 to 256"},
      {{"experiment", "--seeds", "1-9223372036854775807"},
       "--seeds '1-9223372036854775807': more than 100000 numbers"},
      {{"experiment", "--seeds", "1-99999999999999999999"},
       "is out of range (from 0 to 9223372036854775807)"},
      {{"experiment", "--seeds", "-1"}, "--seeds '-1': '-1' is out of range"},
      {{"experiment", "--robots", "0-3"}, "--robots '0-3': '0' is out of range (from 1 to 10000)"},
      {{"experiment", "--robots", "4294967301"},
       "--robots '4294967301': '4294967301' is out of range"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(fmt::format("{}", fmt::join(c.args, " ")));
    const CliResult r = run_mrpp(c.args, 60);
    EXPECT_TRUE(fails_cleanly(r, c.needle));
    EXPECT_LT(r.wall_s, 30.0);
  }
  EXPECT_FALSE(fs::exists("x.json"));
}

TEST_F(CliHostile, TheLimitsAreInTheHelp) {
  const CliResult r = run_mrpp({"simulate", "--help"});
  ASSERT_EQ(r.exit_code, 0);
  for (const char* text :
       {"1 to 10000", "above 0, at most 1000000", "0.01 to 3600", "0 to 2^64-1"}) {
    EXPECT_NE(r.out.find(text), std::string::npos) << text << " not in\n" << r.out;
  }
  const CliResult e = run_mrpp({"experiment", "--help"});
  EXPECT_NE(e.out.find("fleet sizes from 1 to 10000"), std::string::npos) << e.out;
  EXPECT_NE(e.out.find("seeds from 0 to 2^63-1"), std::string::npos) << e.out;
}

TEST_F(CliHostile, TheEdgesOfTheRangesStillRun) {
  // The largest seed, and a seed range that ends at the largest signed value (it used to loop
  // until memory ran out).
  EXPECT_EQ(run_mrpp(sim({"--seed", "18446744073709551615"})).exit_code, 0);
  const CliResult r = run_mrpp({"experiment", "--planners", "naive", "--robots", "2", "--seeds",
                                "9223372036854775806-9223372036854775807", "--duration", "5",
                                "--no-plots", "--out", p("out")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(read_text(dir_->path() / "out" / "trials.csv").find(",9223372036854775807,"),
            std::string::npos);
}

TEST_F(CliHostile, ExitTwoNotThree) {
  // A number too large for a double in a trace.
  const std::string header =
      R"({"type":"header","format":"mrpp-trace/1","map":{"nodes":[{"name":"a","x":0,"y":0}],"edges":[]},"robots":[]})";
  const std::string trace = file("big.jsonl", header + "\n{\"type\":\"plan\",\"t\":1e400}\n");
  EXPECT_TRUE(fails_cleanly(run_mrpp({"view", trace}), trace + ": line 2: invalid JSON: "));
  EXPECT_FALSE(fs::exists(p("big.html")));
  // --trace naming a directory, a huge fleet, a huge grid.
  fs::create_directories(p("d"));
  EXPECT_TRUE(fails_cleanly(run_mrpp(sim({"--trace", p("d")})), "it is a directory"));
  EXPECT_TRUE(fails_cleanly(run_mrpp({"simulate", "--robots", "2000000000"}), "--robots"));
  const std::string grid = file("big.map", "type octile\nheight 10000\nwidth 10000\nmap\n");
  EXPECT_TRUE(fails_cleanly(run_mrpp({"map", "info", grid}), "grid is too large"));
  // A trial file with a number out of range.
  const std::string trial = file("t.json", R"({"format":"mrpp-trial","version":1,"robots":1e400})");
  EXPECT_TRUE(fails_cleanly(run_mrpp({"aggregate", trial, "--out", p("agg"), "--no-plots"}),
                            trial + ": not valid JSON"));
}

/// The bombs of the review, each a small file: exit 2 (the one that is a valid map: exit 0) and
/// quickly. The time limit here only guards against a hang; bench_io measures the speed.
TEST_F(CliHostile, LoaderBombsEndQuickly) {
  using namespace std::string_literals;
  const std::string merge =
      mrpp::test::merge_chain_map(40) + "    restrictions_planning: 'not (x'\n";
  const std::string stacked = mrpp::test::stacked_rows_map(40, 200);
  struct Bomb {
    std::string name, text, needle;
  };
  const Bomb bombs[] = {
      {"parens", mrpp::test::nested_restriction_map(200'000),
       "line 7: edge 'a_b': restriction expression"},
      {"far",
       "nodes:\n- node:\n    name: a\n    pose: {position: {x: 0, y: 0}}\n    edges: [{node: b, "
       "properties: {length: 0.001}}]\n"
       "- node:\n    name: b\n    pose: {position: {x: 100000, y: 100000}}\n",
       ""},
      {"huge", "nodes:\n- node:\n    name: a\n    pose: {position: {x: 1e300, y: -1e300}}\n",
       "is out of range"},
      {"stacked", stacked, "is this several maps stacked on one another?"},
      {"merge", merge, "line 127: node 'a': restriction expression 'not (x': missing ')'"},
      {"percent", "nodes:\n%\n", ""},
      {"percentx", "%x\n", ""},
      {"nul", "nodes:\n- node: {name: \"a\0\"}\n"s, "line 2, column 18: a NUL byte"},
  };
  for (const Bomb& b : bombs) {
    SCOPED_TRACE(b.name);
    const std::string path = file(b.name + ".tmap2", b.text);
    const CliResult r = run_mrpp({"map", "info", path}, 60);
    if (b.name == "far") {
      EXPECT_EQ(r.exit_code, 0) << r.err;
    } else {
      EXPECT_TRUE(fails_cleanly(r, path + ": "));
      EXPECT_NE(r.err.find(b.needle), std::string::npos) << r.err;
    }
    EXPECT_EQ(r.signal, 0) << "killed by the hang guard";
    EXPECT_LT(r.wall_s, 30.0);
  }
}

TEST_F(CliHostile, MessagesQuoteAndShortenWhatComesFromInput) {
  // A node name with a terminal escape and a newline, a megabyte long.
  const std::string name = "\\e[31mred\\nsecond line" + std::string(1'000'000, 'x');
  const std::string map = file("ansi.tmap2", "nodes:\n- node:\n    name: \"" + name +
                                                 "\"\n    pose: {position: {x: 0, y: 0}}\n"
                                                 "    edges: [{node: nowhere}]\n");
  CliResult r = run_mrpp({"map", "info", map});
  EXPECT_TRUE(fails_cleanly(r, "goes to unknown node 'nowhere'"));
  EXPECT_NE(r.err.find("'\\x1b[31mred\\nsecond line"), std::string::npos) << r.err;
  EXPECT_LT(r.err.size(), 600u);
  // Names given on the command line and in a fleet file.
  r = run_mrpp({"route", "t0-r0-c0", "no\nsuch\x1b[2J"});
  EXPECT_TRUE(fails_cleanly(r, "no node named 'no\\nsuch\\x1b[2J'"));
  const std::string fleet = file("fleet.yaml", "- {name: \"r\\e[5m\"}\n- {name: \"r\\e[5m\"}\n");
  EXPECT_TRUE(fails_cleanly(run_mrpp(sim({"--fleet", fleet})), "duplicate robot name 'r\\x1b[5m'"));
  r = run_mrpp(sim({"--param", std::string("x\n") + std::string(5000, 'y')}));
  EXPECT_TRUE(fails_cleanly(r, "--param 'x\\nyyy"));
  EXPECT_LT(r.err.size(), 300u);
}

TEST_F(CliHostile, InvalidUtf8IsRefusedAtLoad) {
  const std::string map =
      file("bad.tmap2", "nodes:\n- node:\n    name: a\xff\n    pose: {position: {x: 0, y: 0}}\n");
  EXPECT_TRUE(fails_cleanly(run_mrpp({"map", "info", map}),
                            map + ": line 3, column 12: invalid UTF-8 (byte \\xff)"));
  const std::string fleet = file("fleet.yaml", "- {name: \"r\xc3\"}\n");
  EXPECT_TRUE(fails_cleanly(run_mrpp(sim({"--fleet", fleet})),
                            fleet + ": line 1, column 12: invalid UTF-8"));
  // A map without a name is named after its file, whose path need not be UTF-8: the trace still
  // is, and `mrpp view` reads it.
  std::string ring = "nodes:\n";
  for (int i = 0; i < 6; ++i) {
    ring += fmt::format(
        "- node: {{name: n{}, pose: {{position: {{x: {}, y: {}}}}}, edges: [{{node: n{}}}, "
        "{{node: n{}}}]}}\n",
        i, i % 3, i / 3, (i + 1) % 6, (i + 5) % 6);
  }
  const std::string tmap = file("caf\xe9.tmap2", ring);
  const CliResult r = run_mrpp({"simulate", "--map", tmap, "--planner", "naive", "--robots", "2",
                                "--duration", "5", "--trace", p("t.jsonl"), "--view"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string trace = read_text(p("t.jsonl"));
  EXPECT_TRUE(mrpp::text::is_valid_utf8(trace));
  EXPECT_NE(trace.find("caf\xef\xbf\xbd.tmap2"), std::string::npos);  // U+FFFD for the byte
  EXPECT_TRUE(fs::exists(p("t.html")));
}

}  // namespace
