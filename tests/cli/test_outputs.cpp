// Users' files are sacred (through the command line): outputs are written through devices, FIFOs
// and symbolic links rather than replacing them, "-" is standard output, no output may be an
// input or another output, an interrupted run leaves nothing behind, and `experiment` stages its
// results privately and checks everything it can before the first trial.

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "mrpp/io/files.hpp"
#include "mrpp/io/tmap2.hpp"
#include "mrpp/map/default_map.hpp"
#include "support/mrpp_cli.hpp"
#include "support/temp_files.hpp"
#include "support/trace_validator.hpp"

namespace {

namespace fs = std::filesystem;
using mrpp::test::fails_cleanly;
using mrpp::test::read_text;
using mrpp::test::run_mrpp;

class CliOutputs : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::make_unique<mrpp::test::TempDir>("cli", info->name());
    map_ = path("m.tmap2");
    mrpp::io::write_tmap2(*mrpp::map::default_map(), map_);
    map_bytes_ = read_text(map_);
  }
  fs::path path(const std::string& name) const { return dir_->path() / name; }
  std::string p(const std::string& name) const { return path(name).string(); }
  /// The files now in the test folder, sorted.
  std::vector<std::string> listing() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_->path())) {
      names.push_back(e.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
  }
  void expect_map_intact() const {
    EXPECT_EQ(read_text(map_), map_bytes_) << "the input map changed";
  }
  static void expect_valid_trace(const std::string& text) {
    ASSERT_FALSE(text.empty());
    const auto report = mrpp::trace_check::validate_trace(text);
    EXPECT_TRUE(report.valid()) << report.describe();
  }

  std::unique_ptr<mrpp::test::TempDir> dir_;
  fs::path map_;
  std::string map_bytes_;
};

const std::vector<std::string> kShortRun{"--planner", "pp-name",    "--robots",
                                         "3",         "--duration", "60"};

std::vector<std::string> operator+(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

TEST_F(CliOutputs, ADeviceNodeIsWrittenThroughNotReplaced) {
  const fs::path dev = path("mynull");
  if (::mknod(dev.c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0) {
    GTEST_SKIP() << "mknod needs root (CI runs as root): " << std::strerror(errno);
  }
  const auto r = run_mrpp(std::vector<std::string>{"simulate", "--map", map_.string(), "--trace",
                                                   dev.string(), "--metrics-json", dev.string()} +
                          kShortRun);
  // A character device may be named twice: both outputs go to the same null device.
  ASSERT_EQ(r.exit_code, 0) << r.err;
  struct stat st {};
  ASSERT_EQ(::stat(dev.c_str(), &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode)) << "the device became a regular file";
  EXPECT_EQ(st.st_rdev, makedev(1, 3));
  EXPECT_EQ(listing(), (std::vector<std::string>{"m.tmap2", "mynull"}));
}

TEST_F(CliOutputs, ASymbolicLinkIsFollowedAndKept) {
  fs::create_directories(path("real"));
  std::ofstream(path("real/trace.jsonl")) << "old";
  fs::create_symlink("real/trace.jsonl", path("link.jsonl"));
  const auto r = run_mrpp(
      std::vector<std::string>{"simulate", "--map", map_.string(), "--trace", p("link.jsonl")} +
      kShortRun);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(path("link.jsonl")));
  EXPECT_EQ(fs::read_symlink(path("link.jsonl")), "real/trace.jsonl");
  expect_valid_trace(read_text(path("real/trace.jsonl")));
  EXPECT_EQ(listing(), (std::vector<std::string>{"link.jsonl", "m.tmap2", "real"}));
}

TEST_F(CliOutputs, AFifoIsWrittenThrough) {
  const fs::path fifo = path("pipe");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string got;
  std::thread reader([&] { got = mrpp::files::read_file(fifo, "fifo"); });
  const auto r = run_mrpp(
      std::vector<std::string>{"simulate", "--map", map_.string(), "--trace", fifo.string()} +
      kShortRun);
  reader.join();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_valid_trace(got);
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_EQ(listing(), (std::vector<std::string>{"m.tmap2", "pipe"}));
}

TEST_F(CliOutputs, DashAndDevStdoutAreStandardOutput) {
  for (const std::string out : {"-", "/dev/stdout"}) {
    SCOPED_TRACE(out);
    const auto r = run_mrpp(
        std::vector<std::string>{"simulate", "--map", map_.string(), "--trace", out} + kShortRun);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    expect_valid_trace(r.out);
    EXPECT_NE(r.err.find("throughput"), std::string::npos) << "the report goes to stderr";
  }
  const auto m =
      run_mrpp(std::vector<std::string>{"simulate", "--map", map_.string(), "--metrics-json", "-"} +
               kShortRun);
  ASSERT_EQ(m.exit_code, 0) << m.err;
  EXPECT_TRUE(nlohmann::json::parse(m.out).contains("throughput"));
  EXPECT_EQ(listing(), (std::vector<std::string>{"m.tmap2"}));
}

TEST_F(CliOutputs, AnOutputThatIsAnInputIsRefusedBeforeAnyWork) {
  fs::create_symlink("m.tmap2", path("alias.tmap2"));
  fs::create_hard_link(map_, path("hard.tmap2"));
  std::ofstream(path("fleet.yaml")) << "- {name: a}\n- {name: b}\n";
  const std::string fleet_bytes = read_text(path("fleet.yaml"));
  const std::string m = map_.string();
  struct Case {
    std::vector<std::string> args;
    std::string needle;
  };
  const Case cases[] = {
      {{"simulate", "--map", m, "--trace", m},
       "--trace '" + m + "' is the same file as the input --map"},
      {{"simulate", "--map", m, "--metrics-json", p("alias.tmap2")},
       "is the same file as the input --map"},
      {{"simulate", "--map", m, "--trace", p("hard.tmap2")}, "is the same file as the input --map"},
      {{"simulate", "--map", m, "--trace", dir_->path().string() + "/./m.tmap2"}, "the same file"},
      {{"simulate", "--map", m, "--fleet", p("fleet.yaml"), "--trace", p("fleet.yaml")},
       "is the same file as the input --fleet"},
      {{"trial", "--map", m, "--planner", "naive", "--robots", "2", "--seed", "1", "--out", m},
       "--out '" + m + "' is the same file as the input --map"},
      {{"experiment", "--map", m, "--robots", "2", "--seeds", "1", "--emit-jobs", m},
       "--emit-jobs '" + m + "' is the same file as the input --map"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args[0] + " " + c.needle);
    const auto r = run_mrpp(c.args + std::vector<std::string>{"--duration", "60"});
    EXPECT_TRUE(fails_cleanly(r, c.needle));
    EXPECT_TRUE(r.out.empty()) << "work was done: " << r.out;
    expect_map_intact();
  }
  EXPECT_EQ(read_text(path("fleet.yaml")), fleet_bytes);
  // `view` refuses to write its page over the trace, and `aggregate` to write over a named input.
  std::ofstream(path("t.jsonl")) << "{}\n";
  EXPECT_TRUE(fails_cleanly(run_mrpp({"view", p("t.jsonl"), "-o", p("t.jsonl")}),
                            "-o '" + p("t.jsonl") + "' is the same file as the input TRACE"));
  fs::create_directories(path("agg"));
  std::ofstream(path("agg/summary.md")) << "mine";
  EXPECT_TRUE(fails_cleanly(run_mrpp({"aggregate", p("agg/summary.md"), "--out", p("agg")}),
                            "is the same file as the input DIR"));
  EXPECT_EQ(read_text(path("agg/summary.md")), "mine");
  EXPECT_EQ(listing(), (std::vector<std::string>{"agg", "alias.tmap2", "fleet.yaml", "hard.tmap2",
                                                 "m.tmap2", "t.jsonl"}));
}

TEST_F(CliOutputs, TwoOutputsThatAreOneFileAreRefused) {
  fs::create_symlink("x.json", path("y.json"));
  for (const auto& second : {p("x.json"), p("y.json")}) {
    const auto r = run_mrpp(
        std::vector<std::string>{"simulate", "--trace", p("x.json"), "--metrics-json", second} +
        kShortRun);
    EXPECT_TRUE(fails_cleanly(r, "is the same file as --trace"));
  }
  EXPECT_TRUE(fails_cleanly(run_mrpp(std::vector<std::string>{"simulate", "--trace", "-",
                                                              "--metrics-json", "/dev/stdout"} +
                                     kShortRun),
                            "(standard output) is the same file as --trace"));
  EXPECT_EQ(listing(), (std::vector<std::string>{"m.tmap2", "y.json"}));
}

TEST_F(CliOutputs, ATraceNamingADirectoryIsExitTwo) {
  fs::create_directories(path("d"));
  EXPECT_TRUE(
      fails_cleanly(run_mrpp(std::vector<std::string>{"simulate", "--trace", p("d")} + kShortRun),
                    p("d") + ": cannot write trace: it is a directory"));
  EXPECT_TRUE(fs::is_empty(path("d")));
  EXPECT_EQ(listing(), (std::vector<std::string>{"d", "m.tmap2"}));
}

/// Starts a long `simulate`, waits until its temporary trace has grown, signals it, and checks
/// that it ended by that signal and left nothing behind.
void interrupt_simulate(CliOutputs& t, const fs::path& dir, const fs::path& trace, int sig) {
  mrpp::files::ChildProcess child({MRPP_BINARY, "simulate", "--planner", "naive", "--robots", "20",
                                   "--duration", "1000000", "--trace", trace.string(),
                                   "--metrics-json", (dir / "m.json").string()});
  const auto start = std::chrono::steady_clock::now();
  bool grown = false;
  while (!grown && std::chrono::steady_clock::now() - start < std::chrono::seconds(120)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string name = e.path().filename().string();
      std::error_code ec;
      if (name.starts_with(".trace.jsonl.") && name.ends_with(".partial") &&
          fs::file_size(e.path(), ec) > 100'000) {
        grown = true;
      }
    }
  }
  ASSERT_TRUE(grown) << "no growing temporary trace";
  child.send_signal(sig);
  const auto r = child.wait();
  EXPECT_EQ(r.signal, sig) << r.err;
  (void)t;
}

TEST_F(CliOutputs, InterruptingSimulateRemovesItsTemporaries) {
  for (int sig : {SIGINT, SIGTERM}) {
    SCOPED_TRACE(sig);
    interrupt_simulate(*this, dir_->path(), path("trace.jsonl"), sig);
    EXPECT_EQ(listing(), (std::vector<std::string>{"m.tmap2"})) << "left behind";
  }
}

TEST_F(CliOutputs, ExperimentChecksItsOutputBeforeTheFirstTrial) {
  const std::vector<std::string> base{"experiment", "--planners", "naive",
                                      "--duration", "30",         "--no-plots"};
  const std::vector<std::string> grid =
      base + std::vector<std::string>{"--robots", "2", "--seeds", "1"};
  // A folder that cannot be made.
  auto r = run_mrpp(grid + std::vector<std::string>{"--out", "/proc/mrpp-no-such/out"});
  EXPECT_TRUE(fails_cleanly(r, "/proc/mrpp-no-such/out: cannot create the folder"));
  EXPECT_EQ(r.err.find(" trials, "), std::string::npos) << "trials ran first";
  // A read-only one (root may write anywhere: run as nobody then).
  fs::create_directories(path("ro"));
  fs::permissions(path("ro"), fs::perms::owner_read | fs::perms::owner_exec |
                                  fs::perms::group_read | fs::perms::group_exec |
                                  fs::perms::others_read | fs::perms::others_exec);
  std::vector<std::string> as_nobody;
  if (::geteuid() == 0) as_nobody = {"--reuid=65534", "--regid=65534", "--clear-groups"};
  if (!as_nobody.empty()) {
    std::vector<std::string> argv{"setpriv"};
    argv.insert(argv.end(), as_nobody.begin(), as_nobody.end());
    argv.push_back(MRPP_BINARY);
    argv.insert(argv.end(), grid.begin(), grid.end());
    argv.insert(argv.end(), {"--out", p("ro")});
    const auto ro = mrpp::files::run_process(argv);
    EXPECT_TRUE(fails_cleanly({ro.exit_code, ro.signal, ro.out, ro.err, 0.0}, p("ro")));
    EXPECT_EQ(ro.err.find(" trials, "), std::string::npos) << "trials ran first";
  } else {
    r = run_mrpp(grid + std::vector<std::string>{"--out", p("ro")});
    EXPECT_TRUE(fails_cleanly(r, p("ro")));
  }
  EXPECT_TRUE(fs::is_empty(path("ro")));
  // An output that is a directory.
  fs::create_directories(path("out/summary.md"));
  r = run_mrpp(grid + std::vector<std::string>{"--out", p("out")});
  EXPECT_TRUE(fails_cleanly(r, p("out") + "/summary.md: cannot write output: it is a directory"));
  EXPECT_EQ(r.err.find(" trials, "), std::string::npos);
  // Duplicates, and a map whose name trials.csv cannot hold.
  EXPECT_TRUE(fails_cleanly(run_mrpp(base + std::vector<std::string>{"--robots", "2", "--seeds",
                                                                     "1,2,1", "--out", p("o")}),
                            "experiment: seed 1 is given twice"));
  EXPECT_TRUE(fails_cleanly(run_mrpp(base + std::vector<std::string>{"--seeds", "1", "--robots",
                                                                     "2-4,3", "--out", p("o")}),
                            "experiment: fleet size 3 is given twice"));
  std::ofstream(path("nl.tmap2"))
      << "name: \"two\\nlines\"\nnodes:\n"
      << "- node: {name: a, pose: {position: {x: 0, y: 0}}, edges: [{node: b}]}\n"
      << "- node: {name: b, pose: {position: {x: 1, y: 0}}, edges: [{node: a}]}\n"
      << "- node: {name: c, pose: {position: {x: 2, y: 0}}, edges: [{node: b}]}\n"
      << "- node: {name: d, pose: {position: {x: 3, y: 0}}, edges: [{node: c}]}\n";
  r = run_mrpp({"experiment", "--map", p("nl.tmap2"), "--planners", "naive", "--robots", "1",
                "--seeds", "1", "--duration", "30", "--no-plots", "--out", p("o")});
  EXPECT_TRUE(fails_cleanly(r, "experiment: the map's name 'two\\nlines' holds a line break"));
  EXPECT_EQ(r.err.find(" trials, "), std::string::npos);
  EXPECT_FALSE(fs::exists(path("o"))) << "a failed run made its output folder";
}

TEST_F(CliOutputs, ExperimentStagesPrivatelyAndCommitsOneSet) {
  // Trials planted where an old run staged them, or in OUT, never reach the results.
  fs::create_directories(path("out/trials"));
  fs::create_directories(path("out/.mrpp-experiment-000000"));
  const std::string planted =
      R"({"format":"mrpp-trial","version":2,"map":"polytunnel_farm","planner":"naive","robots":2,)"
      R"("seed":99,"duration_s":30,"throughput":1000,"poe_task":1,"poe_avg":1,"collisions_node":0,)"
      R"("collisions_edge":0,"collisions_crossing":0,"deadlocks_detected":0,"deadlocks_resolved":0,)"
      R"("longest_stuck_s":0,"robots_stuck_at_end":0,"longest_task_s":0,"longest_task_x_optimal":0,)"
      R"("oldest_open_task_s":0,"tasks_open_over_600s":0,"task_p95_s":0,"plan_us_p50":0,)"
      R"("plan_us_p95":0,"wall_s":0})";
  std::ofstream(path("out/trials/planted.json")) << planted;
  std::ofstream(path("out/.mrpp-experiment-000000/planted.json")) << planted;
  std::ofstream(path("out/summary.md")) << "an old summary";
  const auto r = run_mrpp({"experiment", "--planners", "naive,pp-name", "--robots", "2,3",
                           "--seeds", "1-2", "--duration", "30", "--no-plots", "--out", p("out")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = read_text(path("out/trials.csv"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 8);  // header and the 2x2x2 grid only
  EXPECT_EQ(csv.find(",99,"), std::string::npos) << "a planted trial got in";
  EXPECT_NE(read_text(path("out/summary.md")), "an old summary");
  std::string why;
  EXPECT_TRUE(mrpp::files::outputs_complete(path("out"), &why)) << why;
  const auto manifest = nlohmann::json::parse(read_text(path("out/manifest.json")));
  std::vector<std::string> listed;
  for (const auto& f : manifest["files"]) listed.push_back(f["name"]);
  EXPECT_EQ(listed, (std::vector<std::string>{"trials.csv", "summary.md", "summary.json"}));
  // No staging folder of this run is left; the planted one is not ours to remove.
  std::vector<std::string> hidden;
  for (const auto& e : fs::directory_iterator(path("out"))) {
    if (e.path().filename().string().starts_with(".")) hidden.push_back(e.path().filename());
  }
  EXPECT_EQ(hidden, (std::vector<std::string>{".mrpp-experiment-000000"}));
}

}  // namespace
