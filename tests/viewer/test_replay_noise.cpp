// The replay viewer and execution noise: a trace with delay, dwell, breakdown and repair events
// renders, and every field of them the page shows is type-checked first.
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "mrpp/core/error.hpp"
#include "mrpp/map/default_map.hpp"
#include "mrpp/sim/simulator.hpp"
#include "mrpp/viewer/replay.hpp"
#include "viewer/replay_test_util.hpp"

namespace {

using mrpp::viewer::render_replay_html;

const std::string kHeader =
    R"({"type":"header","format":"mrpp-trace/1","planner":"test","seed":1,"duration":20,)"
    R"("map":{"name":"tiny","nodes":[{"name":"a","x":0,"y":0},{"name":"b","x":2,"y":0}],)"
    R"("edges":[{"from":"a","to":"b","length":2,"max_speed":1},)"
    R"({"from":"b","to":"a","length":2,"max_speed":1}]},)"
    R"("robots":[{"name":"r0","speed":1,"start":"a"}]})";

/// The message of the mrpp::Error that rendering `trace` throws ("" if none).
const auto error_of = mrpp::test::replay_error;

TEST(ReplayNoise, ASimulatedNoisyRunRendersWithItsNoiseEvents) {
  mrpp::sim::SimulationConfig c;
  c.map = mrpp::map::default_map();
  c.fleet = mrpp::sim::uniform_fleet(6, 0.8);
  c.duration = 900.0;
  c.noise.delay_p = 0.1;
  c.noise.dwell_s = 5.0;
  c.noise.breakdown_rate = 4.0;
  c.noise.permanent_share = 0.5;
  std::ostringstream out;
  c.trace = &out;
  mrpp::sim::run_simulation(c);
  const std::string trace = out.str();
  for (const char* type : {"delay", "dwell", "breakdown"})
    EXPECT_NE(trace.find(std::string("{\"type\":\"") + type + "\""), std::string::npos) << type;
  const std::string page = render_replay_html(trace, "noisy.jsonl");
  EXPECT_NE(page.find("\"type\":\"breakdown\""), std::string::npos);
  EXPECT_NE(page.find("function indexNoise"), std::string::npos);
}

TEST(ReplayNoise, EveryNoiseFieldThePageUsesIsTypeChecked) {
  const std::string h = kHeader + "\n";
  struct Case {
    std::string line, expected;
  };
  const Case cases[] = {
      {R"({"type":"delay","t":0,"robot":"r0","from":"a","to":"b","nominal":"2","actual":3})",
       "run.jsonl: line 2: delay: missing number \"nominal\""},
      {R"({"type":"delay","t":0,"robot":"r0","from":"a","to":"zz","nominal":2,"actual":3})",
       "run.jsonl: line 2: delay: unknown node 'zz'"},
      {R"({"type":"delay","t":0,"robot":"r9","from":"a","to":"b","nominal":2,"actual":3})",
       "run.jsonl: line 2: delay: unknown robot"},
      {R"({"type":"dwell","t":0,"robot":"r0","node":"a"})",
       "run.jsonl: line 2: dwell: missing number \"until\""},
      {R"({"type":"breakdown","t":0,"robot":"r0","node":"a","permanent":"yes","task_lost":null})",
       "run.jsonl: line 2: breakdown: \"permanent\" must be true or false"},
      {R"({"type":"breakdown","t":0,"robot":"r0","node":"a","permanent":false,"until":"9"})",
       "run.jsonl: line 2: breakdown: missing number \"until\""},
      {R"({"type":"breakdown","t":0,"robot":"r0","node":"a","permanent":true,"task_lost":"zz"})",
       "run.jsonl: line 2: breakdown: unknown node 'zz'"},
      {R"({"type":"repair","t":0,"robot":"r0","node":["a"]})", "run.jsonl: line 2: repair: "},
      {R"({"type":"summary","noise":{"delays":"1"}})",
       "run.jsonl: line 2: summary: \"noise\" must be an object of numbers"},
  };
  for (const auto& c : cases) {
    const std::string msg = error_of(h + c.line + "\n");
    EXPECT_EQ(msg.rfind(c.expected, 0), 0u) << "got: " << msg << "\nexpected: " << c.expected;
  }
  std::string bad_header = kHeader;
  bad_header.insert(bad_header.size() - 1, R"(,"noise":{"delay_p":"0.1"})");
  EXPECT_EQ(error_of(bad_header + "\n")
                .rfind("run.jsonl: line 1: header: \"noise\" must be an object of numbers", 0),
            0u)
      << error_of(bad_header + "\n");
}

}  // namespace
