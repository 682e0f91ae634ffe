// Bad input through the command line (`mrpp simulate`): each mistake gives exactly one line on
// stderr naming what is wrong, exit code 2, and no trace file (nor its temporary) left behind.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "support/trace_validator.hpp"

namespace {

namespace fs = std::filesystem;

struct Result {
  int exit_code = -1;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string rise() {
  return (fs::path(MRPP_DATA_DIR) / "maps" / "riseholme.tmap2").string();
}

class CliErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("mrpp_cli_errors_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  fs::path file(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  fs::path trace() const { return dir_ / "trace.jsonl"; }

  /// Runs `mrpp <args>` in the test's folder.
  Result mrpp(const std::string& args) const {
    const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    const std::string cmd = "cd " + quote(dir_.string()) + " && " + quote(MRPP_BINARY) + " " +
                            args + " >" + quote(out.string()) + " 2>" + quote(err.string());
    const int status = std::system(cmd.c_str());
    Result r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    fs::remove(out);
    fs::remove(err);
    return r;
  }

  /// `mrpp simulate <args> --trace trace.jsonl` must fail cleanly, naming `needle`.
  void expect_clean_failure(const std::string& args, const std::string& needle) const {
    const Result r = mrpp("simulate " + args + " --trace " + quote(trace().string()));
    EXPECT_EQ(r.exit_code, 2) << "stderr: " << r.err;
    ASSERT_FALSE(r.err.empty());
    EXPECT_EQ(r.err.back(), '\n') << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "not one line:\n" << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos)
        << "stderr does not name '" << needle << "': " << r.err;
    EXPECT_FALSE(fs::exists(trace())) << "trace file left behind";
    EXPECT_FALSE(fs::exists(trace().string() + ".partial")) << "partial trace left behind";
    // Nothing else either.
    for (const auto& entry : fs::directory_iterator(dir_)) {
      const std::string name = entry.path().filename().string();
      EXPECT_TRUE(name == "fleet.yaml" || name == "bad.tmap2") << "left behind: " << name;
    }
  }

  fs::path dir_;
};

TEST_F(CliErrors, AGoodRunWritesAValidTrace) {
  // The baseline the failures are measured against: same command shape, valid input.
  const Result r =
      mrpp("simulate --map " + quote(rise()) +
           " --planner pp-name --robots 3 --duration 120 --trace " + quote(trace().string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  ASSERT_TRUE(fs::exists(trace()));
  const auto report = mrpp::trace_check::validate_trace(slurp(trace()));
  EXPECT_TRUE(report.valid()) << report.describe();
}

TEST_F(CliErrors, UnknownPlanner) {
  expect_clean_failure("--planner no-such-planner --robots 2 --duration 10", "no-such-planner");
}

TEST_F(CliErrors, MoreRobotsThanTheMapHolds) {
  expect_clean_failure("--map " + quote(rise()) + " --planner pp-name --robots 500 --duration 10",
                       "500");
}

TEST_F(CliErrors, FleetWithAnUnknownStartNode) {
  const fs::path fleet = file("fleet.yaml",
                              "- {name: r0, speed: 0.8, start: no_such_node}\n"
                              "- {name: r1, speed: 0.8}\n");
  expect_clean_failure("--map " + quote(rise()) + " --planner pp-name --fleet " +
                           quote(fleet.string()) + " --duration 10",
                       "no_such_node");
}

TEST_F(CliErrors, NegativeDuration) {
  expect_clean_failure("--planner pp-name --robots 2 --duration -5", "duration");
}

TEST_F(CliErrors, UnknownParam) {
  expect_clean_failure("--planner pp-name --robots 2 --duration 10 --param bogus_knob=1",
                       "bogus_knob");
}

TEST_F(CliErrors, MalformedFleetFile) {
  const fs::path fleet = file("fleet.yaml", "- name: [r0\n  speed: fast\n");
  expect_clean_failure("--map " + quote(rise()) + " --planner pp-name --fleet " +
                           quote(fleet.string()) + " --duration 10",
                       "fleet.yaml");
}

TEST_F(CliErrors, MissingMapFile) {
  expect_clean_failure("--map " + quote((dir_ / "no_such_map.tmap2").string()) +
                           " --planner pp-name --robots 2 --duration 10",
                       "no_such_map.tmap2");
}

TEST_F(CliErrors, MalformedMapFile) {
  const fs::path bad = file("bad.tmap2", "name: broken\nnodes:\n- node: {name: [unclosed\n");
  expect_clean_failure(
      "--map " + quote(bad.string()) + " --planner pp-name --robots 2 --duration 10", "bad.tmap2");
}

}  // namespace
