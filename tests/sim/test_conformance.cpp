// The conformance suite: every registered planner, on every test map, with
// several seeds and fleet sizes, must produce traces that the independent validator
// (tests/support/trace_validator.hpp) accepts, without collisions unless the planner is allowed
// them, byte-for-byte deterministic for a seed and different for another seed. Planners are
// taken from the registry, so a newly registered planner is covered without touching this file.

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "mrpp/io/map_file.hpp"
#include "mrpp/map/default_map.hpp"
#include "mrpp/planners/registry.hpp"
#include "mrpp/planning/planner.hpp"
#include "mrpp/sim/simulator.hpp"
#include "support/ascii_map.hpp"
#include "support/example_planner.hpp"
#include "support/trace_validator.hpp"
#include "support/traced_run.hpp"

namespace {

using mrpp::map::Map;
using mrpp::trace_check::TraceCheckOptions;
using mrpp::trace_check::validate_trace;

// ---- the small corridor maps ------------------------------------------------------------------

// A single row (r1..r4) whose two ends open onto headland loops.
const char* const kRowWithLoops = R"(
a1-----a2                          b1-----b2
|      |                           |      |
a3-----a4-----r1-----r2-----r3-----r4-----b3
)";

// A headland loop with a dead-end row (d1..d3) off it.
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

// Two tunnels of two rows each (the vertical corridors), headlands above, between and below.
const char* const kGrid2x2 = R"(
a------b------c------d------e
|             |             |
f             g             h
|             |             |
i------j------k------l------m
|             |             |
n             o             p
|             |             |
q------r------s------t------u
)";

// A square ring with both diagonals, which cross in the middle (at no node):
//   d --- cd --- c
//   |  \       / |
//   da     X     bc
//   |  /       \ |
//   a --- ab --- b
Map crossing_map() {
  mrpp::map::MapBuilder b("crossing test map");
  b.set_name("crossing");
  const std::vector<std::tuple<const char*, double, double>> nodes = {
      {"a", 0, 0}, {"ab", 4, 0}, {"b", 8, 0}, {"bc", 8, 4},
      {"c", 8, 8}, {"cd", 4, 8}, {"d", 0, 8}, {"da", 0, 4}};
  for (const auto& [n, x, y] : nodes) b.add_node(n, x, y);
  const char* ring[] = {"a", "ab", "b", "bc", "c", "cd", "d", "da"};
  for (int i = 0; i < 8; ++i) b.add_two_way_edge(ring[i], ring[(i + 1) % 8]);
  b.add_two_way_edge("a", "c");
  b.add_two_way_edge("b", "d");
  return std::move(b).build();
}

std::shared_ptr<const Map> share(Map m) {
  return std::make_shared<const Map>(std::move(m));
}

std::shared_ptr<const Map> file_map(const std::string& file) {
  return share(mrpp::io::read_map(std::filesystem::path(MRPP_DATA_DIR) / "maps" / file));
}

struct Scenario {
  std::string name;
  int robots = 3;
  double duration = 600.0;
  std::vector<std::uint64_t> seeds;  // at least two
  bool real = false;                 // a real-size map: throughput must be positive
};

const std::vector<Scenario>& scenarios() {
  static const std::vector<Scenario> s = {
      {"default_5", 5, 900.0, {1, 2}, true},     {"default_10", 10, 600.0, {3, 4}, true},
      {"clockhouse_8", 8, 900.0, {1, 5}, true},  {"default_8", 8, 1800.0, {9, 10}, true},
      {"riseholme_6", 6, 900.0, {2, 7}, true},   {"riseholme_10", 10, 1200.0, {3, 8}, true},
      {"row_loops_2", 2, 1200.0, {1, 2}, false}, {"row_loops_3", 3, 1200.0, {3, 4}, false},
      {"dead_end_3", 3, 1200.0, {1, 2}, false},  {"grid_3", 3, 1200.0, {5, 6}, false},
      {"crossing_3", 3, 900.0, {1, 2}, false},
  };
  return s;
}

/// The scenario's map, built or read once.
std::shared_ptr<const Map> scenario_map(const std::string& scenario) {
  static std::mutex mu;
  static std::map<std::string, std::shared_ptr<const Map>> cache;
  const std::string kind = scenario.substr(0, scenario.rfind('_'));
  std::lock_guard<std::mutex> lock(mu);
  auto& m = cache[kind];
  if (!m) {
    if (kind == "default") {
      m = mrpp::map::default_map();
    } else if (kind == "clockhouse") {
      m = file_map("clockhouse_transportation_rowtagged.tmap2");
    } else if (kind == "riseholme") {
      m = file_map("riseholme.tmap2");
    } else if (kind == "row_loops") {
      m = share(mrpp::test::ascii_map("row_loops", kRowWithLoops));
    } else if (kind == "dead_end") {
      m = share(mrpp::test::ascii_map("dead_end", kDeadEndRow));
    } else if (kind == "grid") {
      m = share(mrpp::test::ascii_map("grid", kGrid2x2));
    } else if (kind == "crossing") {
      m = share(crossing_map());
    }
  }
  return m;
}

const Scenario& scenario(const std::string& name) {
  for (const Scenario& s : scenarios()) {
    if (s.name == name) return s;
  }
  throw std::invalid_argument("no scenario " + name);
}

std::vector<std::string> planner_names() {
  mrpp::test::register_example_planner();  // the docs' worked example joins the built-in ones
  std::vector<std::string> names;
  for (const auto& p : mrpp::planners::planner_registry()) names.push_back(p.name);
  return names;
}

std::vector<std::string> scenario_names() {
  std::vector<std::string> names;
  for (const Scenario& s : scenarios()) names.push_back(s.name);
  return names;
}

bool allows_collisions(const std::string& planner) {
  return planner == "naive" || mrpp::planners::make_planner(planner)->allows_collisions();
}

using SimRun = mrpp::test::TracedRun;

SimRun simulate(const std::string& planner, std::shared_ptr<const Map> map,
                std::vector<mrpp::sim::RobotSpec> fleet, double duration, std::uint64_t seed) {
  mrpp::sim::SimulationConfig c;
  c.map = std::move(map);
  c.fleet = std::move(fleet);
  c.planner = planner;
  c.duration = duration;
  c.seed = seed;
  return mrpp::test::run_traced(c);
}

/// The first line where two traces differ, for failure messages (traces are long).
std::string first_difference(const std::string& a, const std::string& b) {
  std::istringstream ia(a), ib(b);
  std::string la, lb;
  for (int line = 1;; ++line) {
    const bool ha = static_cast<bool>(std::getline(ia, la));
    const bool hb = static_cast<bool>(std::getline(ib, lb));
    if (!ha && !hb) return "identical";
    if (!ha || !hb || la != lb)
      return "line " + std::to_string(line) + ":\n  first:  " + (ha ? la : "<end>") +
             "\n  second: " + (hb ? lb : "<end>");
  }
}

std::string param_name(const std::string& s) {
  std::string out;
  for (char c : s) out += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return out;
}

// ---- every planner x every scenario
// --------------------------------------------------------------

class Conformance : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

TEST_P(Conformance, ValidDeterministicTraces) {
  const auto& [planner, scenario_name] = GetParam();
  const Scenario& s = scenario(scenario_name);
  const auto map = scenario_map(s.name);
  ASSERT_TRUE(map);
  const bool colliding = allows_collisions(planner);
  const auto fleet = mrpp::sim::uniform_fleet(s.robots, 0.8);

  std::vector<std::string> traces;
  for (std::uint64_t seed : s.seeds) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    SimRun r = simulate(planner, map, fleet, s.duration, seed);
    const auto report = validate_trace(r.trace);
    EXPECT_TRUE(report.valid()) << report.describe();
    const auto header = nlohmann::json::parse(r.trace.substr(0, r.trace.find('\n')));
    EXPECT_EQ(header["planner"], planner);
    EXPECT_EQ(header["seed"], seed);
    EXPECT_EQ(header["robots"].size(), fleet.size());
    EXPECT_EQ(header["map"]["nodes"].size(), map->node_count());
    const auto& m = r.result.metrics;
    if (!colliding) {
      EXPECT_EQ(m.collisions(), 0) << m.collisions_node << " node, " << m.collisions_edge
                                   << " edge, " << m.collisions_crossing << " crossing";
    }
    // What the run reports agrees with what the validator recomputed from the trace.
    EXPECT_EQ(m.throughput, report.metrics.throughput);
    EXPECT_EQ(m.plan_calls, report.metrics.plan_calls);
    EXPECT_EQ(m.collisions_node, report.metrics.collisions_node);
    EXPECT_EQ(m.collisions_edge, report.metrics.collisions_edge);
    EXPECT_EQ(m.collisions_crossing, report.metrics.collisions_crossing);
    EXPECT_NEAR(m.poe_avg, report.metrics.poe_avg, 1e-9);
    // Liveness: the summary carries it (so the validator compared it) and it agrees.
    const auto summary =
        nlohmann::json::parse(r.trace.substr(r.trace.rfind('\n', r.trace.size() - 2) + 1));
    for (const char* key :
         {"longest_stuck_s", "robots_stuck_at_end", "longest_task_s", "longest_task_x_optimal",
          "oldest_open_task_s", "tasks_open_over_600s", "task_p95_s"})
      EXPECT_TRUE(summary.contains(key)) << key;
    EXPECT_NEAR(m.longest_stuck_s, report.metrics.longest_stuck_s, 1e-9);
    EXPECT_EQ(m.robots_stuck_at_end, report.metrics.robots_stuck_at_end);
    EXPECT_EQ(m.deadlocks_detected, report.metrics.deadlocks_detected);
    EXPECT_EQ(m.deadlocks_resolved, report.metrics.deadlocks_resolved);
    EXPECT_NEAR(m.longest_task_s, report.metrics.longest_task_s, 1e-9);
    EXPECT_NEAR(m.longest_task_x_optimal, report.metrics.longest_task_x_optimal, 1e-9);
    EXPECT_NEAR(m.oldest_open_task_s, report.metrics.oldest_open_task_s, 1e-9);
    EXPECT_EQ(m.tasks_open_over_600s, report.metrics.tasks_open_over_600s);
    EXPECT_NEAR(m.task_p95_s, report.metrics.task_p95_s, 1e-9);
    EXPECT_GE(report.metrics.tasks, s.robots);
    if (s.real) {
      EXPECT_GT(report.metrics.throughput, 0);
    }
    traces.push_back(std::move(r.trace));
  }

  // The same configuration again gives the same bytes.
  const SimRun again = simulate(planner, map, fleet, s.duration, s.seeds.front());
  EXPECT_TRUE(again.trace == traces.front())
      << "not deterministic, first difference at " << first_difference(traces.front(), again.trace);
  // Another seed gives another run.
  for (std::size_t i = 1; i < traces.size(); ++i)
    EXPECT_FALSE(traces[i] == traces.front())
        << "seeds " << s.seeds.front() << " and " << s.seeds[i] << " give identical traces";
}

INSTANTIATE_TEST_SUITE_P(Registry, Conformance,
                         ::testing::Combine(::testing::ValuesIn(planner_names()),
                                            ::testing::ValuesIn(scenario_names())),
                         [](const auto& info) {
                           return param_name(std::get<0>(info.param) + "__" +
                                             std::get<1>(info.param));
                         });

// ---- declared defaults ------------------------------------------------------------------------

// A planner made with no parameters runs exactly as one given every declared default as text: the
// defaults `mrpp planners` prints are the ones a default-made planner uses, and each one parses
// back to the same setting.
class DeclaredDefaults : public ::testing::TestWithParam<std::string> {};

TEST_P(DeclaredDefaults, AreWhatTheDefaultPlannerRuns) {
  const std::string& planner = GetParam();
  std::map<std::string, std::string> explicit_defaults;
  for (const auto& p : mrpp::planners::planner_info(planner).params)
    explicit_defaults[p.name] = p.default_value;
  for (const char* name : {"default_10", "dead_end_3"}) {
    SCOPED_TRACE(name);
    const Scenario& s = scenario(name);
    mrpp::sim::SimulationConfig c;
    c.map = scenario_map(s.name);
    c.fleet = mrpp::sim::uniform_fleet(s.robots, 0.8);
    c.planner = planner;
    c.duration = s.duration;
    c.seed = s.seeds.front();
    std::ostringstream plain, given;
    c.trace = &plain;
    mrpp::sim::run_simulation(c);
    c.planner_params = explicit_defaults;
    c.trace = &given;
    mrpp::sim::run_simulation(c);
    // The header may record the parameters given; everything after it must be the same bytes.
    const std::string a = plain.str(), b = given.str();
    const std::string body_a = a.substr(a.find('\n')), body_b = b.substr(b.find('\n'));
    EXPECT_TRUE(body_a == body_b) << first_difference(body_a, body_b);
  }
}

INSTANTIATE_TEST_SUITE_P(Registry, DeclaredDefaults, ::testing::ValuesIn(planner_names()),
                         [](const auto& info) { return param_name(info.param); });

// ---- a mixed fleet on a map with narrow and restricted edges -----------------------------------

// Top row a..e: narrow (0.5 m envelope), only the small robots fit. Rungs b-g and d-i: restriction
// `big`, only the big robots may take them. Everything else is open. Bottom row f..j is slow
// (0.3 m/s), slower than either robot; the others allow 1 m/s, between the two robots' speeds.
const char* const kLadder = R"(
a-----b-----c-----d-----e
|     |     |     |     |
f-----g-----h-----i-----j
)";

struct MixedMap {
  std::shared_ptr<const Map> map;
  std::set<std::pair<std::string, std::string>> narrow, big_only;  // unordered pairs (sorted)
};

const MixedMap& mixed_map() {
  static const MixedMap mm = [] {
    MixedMap out;
    mrpp::test::AsciiMapOptions o;
    mrpp::map::EdgeSpec narrow;
    narrow.envelope_width = 0.5;
    mrpp::map::EdgeSpec big;
    big.restriction = "big";
    mrpp::map::EdgeSpec slow;
    slow.max_speed = 0.3;
    for (auto [a, b] : {std::pair{"a", "b"}, {"b", "c"}, {"c", "d"}, {"d", "e"}}) {
      o.specs[mrpp::test::pair_key(a, b)] = narrow;
      out.narrow.insert(mrpp::test::pair_key(a, b));
    }
    for (auto [a, b] : {std::pair{"b", "g"}, {"d", "i"}}) {
      o.specs[mrpp::test::pair_key(a, b)] = big;
      out.big_only.insert(mrpp::test::pair_key(a, b));
    }
    for (auto [a, b] : {std::pair{"f", "g"}, {"g", "h"}, {"h", "i"}, {"i", "j"}})
      o.specs[mrpp::test::pair_key(a, b)] = slow;
    out.map = share(mrpp::test::ascii_map("ladder", kLadder, o));
    return out;
  }();
  return mm;
}

std::vector<mrpp::sim::RobotSpec> mixed_fleet() {
  std::vector<mrpp::sim::RobotSpec> fleet;
  auto add = [&](const std::string& name, const std::string& type, double speed, double width) {
    mrpp::sim::RobotSpec r;
    r.name = name;
    r.profile.type = type;
    r.profile.speed = speed;
    r.profile.width = width;
    fleet.push_back(r);
  };
  add("small0", "small", 1.5, 0.4);
  add("big0", "big", 0.6, 1.0);
  add("small1", "small", 1.5, 0.4);
  add("big1", "big", 0.6, 1.0);
  return fleet;
}

class MixedFleet : public ::testing::TestWithParam<std::string> {};

TEST_P(MixedFleet, EachRobotKeepsToItsEdgesAndItsSpeed) {
  const std::string planner = GetParam();
  const MixedMap& mm = mixed_map();
  const auto fleet = mixed_fleet();
  // What each robot may use, from this test's own knowledge of the map (not the library's).
  TraceCheckOptions options;
  for (const auto& r : fleet) {
    auto& allowed = options.allowed_edges[r.name];
    for (const auto& e : mm.map->edges()) {
      const std::string& a = mm.map->node(e.from).name;
      const std::string& b = mm.map->node(e.to).name;
      const auto key = mrpp::test::pair_key(a, b);
      const bool ok = r.profile.type == "big" ? !mm.narrow.count(key) : !mm.big_only.count(key);
      if (ok) allowed.emplace(a, b);
    }
  }
  std::map<std::string, double> speed;
  for (const auto& r : fleet) speed[r.name] = r.profile.speed;

  std::set<std::string> moved;
  for (std::uint64_t seed : {1, 2, 3}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const SimRun r = simulate(planner, mm.map, fleet, 1200.0, seed);
    const auto report = validate_trace(r.trace, options);
    EXPECT_TRUE(report.valid()) << report.describe();
    if (!allows_collisions(planner)) {
      EXPECT_EQ(r.result.metrics.collisions(), 0);
    }

    const auto lines = mrpp::trace_check::parse_trace(r.trace);
    ASSERT_FALSE(lines.empty());
    const auto& header = lines.front();
    for (const auto& hr : header["robots"])
      EXPECT_EQ(hr["speed"].get<double>(), speed.at(hr["name"].get<std::string>()));
    // The simulator adds no delays: every traversal takes exactly length / min(own speed, limit).
    std::map<std::pair<std::string, std::string>, std::pair<double, double>> edge;  // length, limit
    for (const auto& e : header["map"]["edges"])
      edge[{e["from"].get<std::string>(), e["to"].get<std::string>()}] = {
          e["length"].get<double>(), e["max_speed"].get<double>()};
    std::map<std::string, std::pair<double, std::pair<std::string, std::string>>> departed;
    for (const auto& ev : lines) {
      if (!ev.is_object() || !ev.contains("type")) continue;
      const std::string type = ev["type"];
      if (type == "depart") {
        departed[ev["robot"]] = {ev["t"].get<double>(), {ev["from"], ev["to"]}};
        moved.insert(ev["robot"].get<std::string>());
      } else if (type == "arrive") {
        const std::string robot = ev["robot"];
        ASSERT_TRUE(departed.count(robot));
        const auto& [t0, e] = departed.at(robot);
        const auto [length, limit] = edge.at(e);
        const double want = length / std::min(speed.at(robot), limit);
        EXPECT_NEAR(ev["t"].get<double>() - t0, want, 1e-6)
            << robot << " on " << e.first << "->" << e.second;
      }
    }
  }
  // Over three seeds every robot got somewhere (planners that never move anyone would pass the
  // checks above trivially).
  EXPECT_EQ(moved.size(), fleet.size());
}

INSTANTIATE_TEST_SUITE_P(Registry, MixedFleet, ::testing::ValuesIn(planner_names()),
                         [](const auto& info) { return param_name(info.param); });

// The validator really does hold restricted robots to their edges: with big0 allowed no edge at
// all, a run where it moves is rejected.
TEST(MixedFleetValidator, RejectsAForbiddenEdge) {
  const MixedMap& mm = mixed_map();
  const SimRun r = simulate("naive", mm.map, mixed_fleet(), 600.0, 1);
  ASSERT_NE(r.trace.find(R"("robot":"big0","from")"), std::string::npos) << "big0 never moved";
  TraceCheckOptions options;
  options.allowed_edges["big0"] = {};
  EXPECT_TRUE(validate_trace(r.trace, options).mentions("'big0' drives edge"));
}

// Naive collides; on these maps it must produce every kind of conflict, so that the validator's
// independent count is compared with the simulator's for all three kinds, not just for zeros.
TEST(NaiveCounting, EveryKindOccursAndAgrees) {
  mrpp::trace_check::TraceMetrics total;
  for (const char* scenario : {"crossing_3", "row_loops_3", "grid_3"}) {
    for (std::uint64_t seed : {1, 2, 3}) {
      const SimRun r =
          simulate("naive", scenario_map(scenario), mrpp::sim::uniform_fleet(3, 0.8), 900.0, seed);
      const auto report = validate_trace(r.trace);
      EXPECT_TRUE(report.valid()) << scenario << " seed " << seed << ": " << report.describe();
      total.collisions_node += report.metrics.collisions_node;
      total.collisions_edge += report.metrics.collisions_edge;
      total.collisions_crossing += report.metrics.collisions_crossing;
    }
  }
  EXPECT_GT(total.collisions_node, 0);
  EXPECT_GT(total.collisions_edge, 0);
  EXPECT_GT(total.collisions_crossing, 0);
}

}  // namespace
