// The replay viewer's C++ side: trace validation, embedding, and `mrpp view`.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "mrpp/core/error.hpp"
#include "mrpp/viewer/replay.hpp"
#include "viewer/replay_test_util.hpp"

namespace {

namespace fs = std::filesystem;
using mrpp::viewer::render_replay_html;

// A tiny hand-made run: two robots on a three-node line a - b - c with a spur b - d.
const std::string kHeader =
    R"({"type":"header","format":"mrpp-trace/1","planner":"test","seed":1,"duration":20,)"
    R"("map":{"name":"tiny","nodes":[{"name":"a","x":0,"y":0},{"name":"b","x":2,"y":0},)"
    R"({"name":"c","x":4,"y":0},{"name":"d","x":2,"y":2}],)"
    R"("edges":[{"from":"a","to":"b","length":2,"max_speed":0.5},)"
    R"({"from":"b","to":"a","length":2,"max_speed":0.5},{"from":"b","to":"c","length":2,"max_speed":1},)"
    R"({"from":"c","to":"b","length":2,"max_speed":1},{"from":"b","to":"d","length":2,"max_speed":1}]},)"
    R"("robots":[{"name":"r0","speed":1,"start":"a"},{"name":"r1","speed":1,"start":"c"}]})";

std::string tiny_trace() {
  return kHeader + "\n" +
         R"({"type":"task","t":0,"robot":"r0","goal":"d","start":"a","optimal":4})"
         "\n"
         R"({"type":"depart","t":0,"robot":"r0","from":"a","to":"b"})"
         "\n"
         R"({"type":"defer","t":0,"robot":"r1","to":"b"})"
         "\n"
         R"({"type":"plan","t":1,"fragments":{"r0":["b","d"],"r1":[]},"critical":["b"]})"
         "\n"
         R"({"type":"arrive","t":4,"robot":"r0","node":"b"})"
         "\n"
         R"({"type":"depart","t":4,"robot":"r0","from":"b","to":"d"})"
         "\n"
         R"({"type":"arrive","t":6,"robot":"r0","node":"d"})"
         "\n"
         R"({"type":"complete","t":6,"robot":"r0","goal":"d","executed":4,"optimal":4})"
         "\n"
         R"({"type":"deadlock","t":7,"robots":["r1"],"kind":"stall"})"
         "\n"
         R"({"type":"collision","t":8,"kind":"node","robots":["r0","r1"]})"
         "\n"
         R"({"type":"summary","throughput":1,"poe_task":1.0,"poe_avg":1.0,)"
         R"("collisions":{"node":1,"edge":0,"crossing":0},"plan_calls":1})"
         "\n";
}

/// The message of the mrpp::Error that rendering `trace` throws ("" if none).
const auto error_of = mrpp::test::replay_error;

/// The text between the trace <script> tags of a rendered page.
std::string embedded_data(const std::string& page) {
  const std::string open = R"(<script id="trace" type="application/x-ndjson">)";
  const auto begin = page.find(open);
  EXPECT_NE(begin, std::string::npos);
  const auto start = begin + open.size();
  const auto end = page.find("</script>", start);
  EXPECT_NE(end, std::string::npos);
  return page.substr(start, end - start);
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Replay, TinyTraceRoundTrips) {
  const std::string trace = tiny_trace();
  const std::string page = render_replay_html(trace, "tiny.jsonl");
  // The page is the template with the trace in place of its marker: every line, unchanged.
  EXPECT_EQ(embedded_data(page), trace);
  EXPECT_EQ(page.find("@@MRPP_"), std::string::npos);
  EXPECT_NE(page.find("<title>mrpp replay: tiny.jsonl</title>"), std::string::npos);
  EXPECT_NE(page.find("window.mrppViewer"), std::string::npos);
  EXPECT_NE(page.find(R"(<input type="range" id="time")"), std::string::npos);
  // Self-contained: nothing fetched from anywhere.
  EXPECT_EQ(page.find("http://"), std::string::npos);
  EXPECT_EQ(page.find("https://"), std::string::npos);
  EXPECT_EQ(page.find("<link"), std::string::npos);
  EXPECT_EQ(page.find("src="), std::string::npos);
}

TEST(Replay, EmbedsEveryEventAndNoRawScriptEnd) {
  // Strings in the data that would end the <script> element or open an HTML comment.
  std::string trace = kHeader + "\n";
  const std::string nasty = R"(</script><script>alert(1)</script><!-- </SCRIPT )";
  for (int i = 0; i < 500; ++i) {
    trace += R"({"type":"plan","t":)" + std::to_string(i) + R"(,"note":")" + nasty + R"(","i":)" +
             std::to_string(i) + "}\n";
  }
  const std::string page = render_replay_html(trace, "nasty.jsonl");
  const std::string data = embedded_data(page);
  EXPECT_EQ(data.find('<'), std::string::npos);
  // Exactly the page's own script elements close; none from the data.
  std::size_t closes = 0;
  for (auto p = page.find("</script>"); p != std::string::npos; p = page.find("</script>", p + 1)) {
    ++closes;
  }
  EXPECT_EQ(closes, 2u);
  // The escaped lines are the same JSON: '<' became \u003c and nothing else changed.
  std::string expected;
  for (char c : trace) expected += c == '<' ? std::string("\\u003c") : std::string(1, c);
  EXPECT_EQ(data, expected);
  for (int i = 0; i < 500; i += 97) {
    EXPECT_NE(data.find(R"("i":)" + std::to_string(i) + "}"), std::string::npos) << i;
  }
}

TEST(Replay, CarriageReturnsAndMissingFinalNewline) {
  std::string trace = tiny_trace();
  trace.pop_back();  // no final newline
  std::string crlf;
  for (char c : trace) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  const std::string data = embedded_data(render_replay_html(crlf, "crlf.jsonl"));
  EXPECT_EQ(data, tiny_trace());
}

TEST(Replay, BadTracesNameTheLine) {
  struct Case {
    std::string trace;
    std::string expected;
  };
  const Case cases[] = {
      {"", "run.jsonl: line 1: empty trace"},
      {"\n", "run.jsonl: line 1: blank line"},
      {"not json\n", "run.jsonl: line 1: invalid JSON at column"},
      {R"({"type":"task","t":0})"
       "\n",
       "run.jsonl: line 1: the first line must be the header"},
      {R"({"type":"header","format":"mrpp-trace/2","map":{"nodes":[],"edges":[]},"robots":[]})",
       "run.jsonl: line 1: header: unsupported format 'mrpp-trace/2'"},
      {R"({"type":"header","map":{"nodes":[],"edges":[]},"robots":[]})",
       "run.jsonl: line 1: header: missing string \"format\""},
      {R"({"type":"header","format":"mrpp-trace/1","robots":[]})",
       "run.jsonl: line 1: header: missing object \"map\""},
      {R"({"type":"header","format":"mrpp-trace/1","map":{"nodes":[{"name":"a","x":0}],"edges":[]},"robots":[]})",
       "run.jsonl: line 1: map.nodes[0]: missing number \"y\""},
      {R"({"type":"header","format":"mrpp-trace/1","map":{"nodes":[{"name":"a","x":0,"y":0}],)"
       R"("edges":[{"from":"a","to":"zz"}]},"robots":[]})",
       "run.jsonl: line 1: map.edges[0]: unknown node 'zz'"},
      {kHeader + "\n[1,2]\n", "run.jsonl: line 2: expected a JSON object"},
      {kHeader + "\n{\"t\":1}\n", "run.jsonl: line 2: missing string \"type\""},
      {kHeader + "\n" + R"({"type":"depart","t":0,"robot":"r0","from":"a","to":"b")" + "\n",
       "run.jsonl: line 2: invalid JSON at column"},
      {kHeader + "\n" + R"({"type":"depart","t":0,"robot":"r7","from":"a","to":"b"})" + "\n",
       "run.jsonl: line 2: depart: unknown robot 'r7'"},
      {kHeader + "\n" + R"({"type":"arrive","t":0,"robot":"r0","node":"q"})" + "\n",
       "run.jsonl: line 2: arrive: unknown node 'q'"},
      {kHeader + "\n" + R"({"type":"arrive","robot":"r0","node":"b"})" + "\n",
       "run.jsonl: line 2: arrive: missing number \"t\""},
      {kHeader + "\n" + R"({"type":"plan","t":5})" + "\n" + R"({"type":"plan","t":4})" + "\n",
       "run.jsonl: line 3: plan: time 4 is before the previous event's 5"},
      {kHeader + "\n\n" + R"({"type":"plan","t":5})" + "\n", "run.jsonl: line 2: blank line"},
      {kHeader + "\n" + R"({"type":"deadlock","t":1,"robots":["r0","x"],"kind":"cycle"})" + "\n",
       "run.jsonl: line 2: deadlock: unknown robot \"x\""},
      {kHeader + "\n" + R"({"type":"summary"})" + "\n" + R"({"type":"plan","t":5})" + "\n",
       "run.jsonl: line 3: an event after the summary line"},
      {kHeader + "\n" + kHeader + "\n", "run.jsonl: line 2: a second header"},
  };
  for (const auto& c : cases) {
    const std::string msg = error_of(c.trace);
    EXPECT_EQ(msg.rfind(c.expected, 0), 0u) << "got: " << msg << "\nexpected: " << c.expected;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
}

// Every field the page reads has its type checked (the page shows none of them as markup, but a
// trace the checker passes must also be one the page can draw).
TEST(Replay, EveryFieldThePageUsesIsTypeChecked) {
  const std::string h = kHeader + "\n";
  auto with_header = [](const std::string& from, const std::string& to) {
    std::string t = kHeader;
    t.replace(t.find(from), from.size(), to);
    return t + "\n";
  };
  struct Case {
    std::string trace;
    std::string expected;
  };
  const Case cases[] = {
      {h + R"({"type":"summary","throughput":"<img src=x onerror=alert(1)>"})" + "\n",
       "run.jsonl: line 2: summary: \"throughput\" must be a number, got \"<img src=x"},
      {h + R"({"type":"summary","poe_avg":[1]})" + "\n",
       "run.jsonl: line 2: summary: \"poe_avg\" must be a number"},
      {h + R"({"type":"summary","collisions":{"node":"1"}})" + "\n",
       "run.jsonl: line 2: summary: \"collisions\" must be an object of numbers"},
      {h + R"({"type":"summary","tasks_per_robot":[1,"x"]})" + "\n",
       "run.jsonl: line 2: summary: \"tasks_per_robot\" must be a list of numbers"},
      {h + R"({"type":"summary","oldest_open_task_s":"<b>old</b>"})" + "\n",
       "run.jsonl: line 2: summary: \"oldest_open_task_s\" must be a number"},
      {h + R"({"type":"summary","longest_task_x_optimal":[2]})" + "\n",
       "run.jsonl: line 2: summary: \"longest_task_x_optimal\" must be a number"},
      {h + R"({"type":"summary","tasks_open_over_600s":{"n":1}})" + "\n",
       "run.jsonl: line 2: summary: \"tasks_open_over_600s\" must be a number"},
      {h + R"({"type":"plan","t":1,"fragments":{"r0":["b",7]}})" + "\n",
       "run.jsonl: line 2: plan: fragments of 'r0': expected a node name, got 7"},
      {h + R"({"type":"plan","t":1,"fragments":{"r9":["b"]}})" + "\n",
       "run.jsonl: line 2: plan: fragments: unknown robot \"r9\""},
      {h + R"({"type":"plan","t":1,"critical":["b","zz"]})" + "\n",
       "run.jsonl: line 2: plan: \"critical\": unknown node 'zz'"},
      {h + R"({"type":"plan","t":1,"deadlocks":[{"kind":3,"robots":["r0"]}]})" + "\n",
       "run.jsonl: line 2: plan: deadlocks: missing string \"kind\""},
      {h + R"({"type":"plan","t":1,"deadlocks":{"kind":"cycle"}})" + "\n",
       "run.jsonl: line 2: plan: \"deadlocks\" must be a list"},
      {h + R"({"type":"plan","t":1,"deferrals":{"r0":["b"]}})" + "\n",
       "run.jsonl: line 2: plan: deferrals of 'r0': expected a node name"},
      {h + R"({"type":"plan","t":1,"wall_us":"fast"})" + "\n",
       "run.jsonl: line 2: plan: missing number \"wall_us\""},
      {h + R"({"type":"collision","t":1,"kind":{"a":1},"robots":["r0"]})" + "\n",
       "run.jsonl: line 2: collision: missing string \"kind\""},
      {h + R"({"type":"task","t":1,"robot":"r0","goal":"d","start":"zz"})" + "\n",
       "run.jsonl: line 2: task: unknown node 'zz'"},
      {with_header(R"("planner":"test")", R"("planner":["test"])"),
       "run.jsonl: line 1: header: missing string \"planner\""},
      {with_header(R"("seed":1)", R"("seed":"1")"),
       "run.jsonl: line 1: header: missing number \"seed\""},
      {with_header(R"("name":"tiny")", R"("name":{"x":1})"),
       "run.jsonl: line 1: header: map: missing string \"name\""},
      {with_header(R"("speed":1,"start":"a")", R"("speed":"1","start":"a")"),
       "run.jsonl: line 1: robots[0]: missing number \"speed\""},
      {with_header(R"("start":"a"})", R"("start":"a","attributes":[1]})"),
       "run.jsonl: line 1: robots[0]: \"attributes\" must be a list of names"},
      {h + R"({"type":"plan","t":1e400})" + "\n", "run.jsonl: line 2: invalid JSON: "},
  };
  for (const auto& c : cases) {
    const std::string msg = error_of(c.trace);
    EXPECT_EQ(msg.rfind(c.expected, 0), 0u) << "got: " << msg << "\nexpected: " << c.expected;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
  // Strings with markup are fine where a string belongs: the page shows them as text, and the
  // data block holds no '<' at all.
  const std::string hostile =
      with_header(R"("planner":"test")", R"("planner":"<img src=x onerror=alert(1)>")") +
      R"({"type":"deadlock","t":1,"robots":["r0"],"kind":"</script><script>alert(2)</script>"})" +
      "\n" + R"({"type":"summary","throughput":1,"note":"<b>not shown</b>"})" + "\n";
  const std::string page = render_replay_html(hostile, "run.jsonl");
  EXPECT_EQ(embedded_data(page).find('<'), std::string::npos);
  EXPECT_EQ(page.find("<img"), std::string::npos);
  EXPECT_EQ(page.find("alert(2)</script>"), std::string::npos);
}

TEST(Replay, NamesAndDataThatLookLikeMarkersStayPut) {
  const std::string trace =
      kHeader + "\n" + R"({"type":"plan","t":1,"note":"@@MRPP_TITLE@@"})" + "\n";
  const std::string page = render_replay_html(trace, "@@MRPP_TRACE@@ <b>&.jsonl");
  EXPECT_NE(page.find("<title>mrpp replay: @@MRPP_TRACE@@ &lt;b&gt;&amp;.jsonl</title>"),
            std::string::npos);
  EXPECT_EQ(embedded_data(page), trace);
}

TEST(Replay, UnknownEventTypesAreKept) {
  const std::string trace = kHeader + "\n" + R"({"type":"weather","t":3,"rain":true})" + "\n";
  EXPECT_NE(embedded_data(render_replay_html(trace, "x")).find("weather"), std::string::npos);
}

class ReplayFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        fs::temp_directory_path() /
        ("mrpp_test_viewer_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
         "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(ReplayFiles, WritesThePageAndNoTemporaries) {
  const fs::path trace = dir_ / "run.jsonl";
  std::ofstream(trace) << tiny_trace();
  const fs::path out = dir_ / "replay.html";
  mrpp::viewer::write_replay_html(trace, out);
  const std::string page = read(out);
  EXPECT_EQ(embedded_data(page), tiny_trace());
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir_)) ++files;
  EXPECT_EQ(files, 2u);
}

TEST_F(ReplayFiles, ABadTraceLeavesTheOldOutputAlone) {
  const fs::path trace = dir_ / "bad.jsonl";
  std::ofstream(trace) << kHeader << "\n{oops\n";
  const fs::path out = dir_ / "replay.html";
  std::ofstream(out) << "old";
  try {
    mrpp::viewer::write_replay_html(trace, out);
    FAIL() << "no error";
  } catch (const mrpp::Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(trace.string() + ": line 2: invalid JSON", 0), 0u)
        << e.what();
  }
  EXPECT_EQ(read(out), "old");
  EXPECT_THROW(mrpp::viewer::write_replay_html(dir_ / "missing.jsonl", out), mrpp::Error);
  EXPECT_THROW(mrpp::viewer::write_replay_html(trace, trace), mrpp::Error);
}

TEST_F(ReplayFiles, ViewCommandDefaultsToTheTraceNameWithHtml) {
  const fs::path trace = dir_ / "run.jsonl";
  std::ofstream(trace) << tiny_trace();
  const std::string cmd = std::string("\"") + MRPP_BINARY + "\" view \"" + trace.string() +
                          "\" > \"" + (dir_ / "stdout.txt").string() + "\"";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(embedded_data(read(dir_ / "run.html")), tiny_trace());
  EXPECT_EQ(read(dir_ / "stdout.txt"), (dir_ / "run.html").string() + "\n");

  const std::string with_o = std::string("\"") + MRPP_BINARY + "\" view \"" + trace.string() +
                             "\" -o \"" + (dir_ / "other.html").string() + "\" > /dev/null";
  ASSERT_EQ(std::system(with_o.c_str()), 0);
  EXPECT_TRUE(fs::exists(dir_ / "other.html"));
}

TEST_F(ReplayFiles, ViewCommandReportsBadTracesOnOneLineWithExitTwo) {
  const fs::path trace = dir_ / "bad.jsonl";
  std::ofstream(trace) << "{\"type\":\"header\"}\n";
  const fs::path err = dir_ / "stderr.txt";
  const std::string cmd = std::string("\"") + MRPP_BINARY + "\" view \"" + trace.string() +
                          "\" 2> \"" + err.string() + "\"";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  const std::string msg = read(err);
  EXPECT_EQ(msg, "mrpp: " + trace.string() + ": line 1: header: missing string \"format\"\n");
  EXPECT_FALSE(fs::exists(dir_ / "bad.html"));
}

}  // namespace
