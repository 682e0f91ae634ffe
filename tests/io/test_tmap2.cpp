// Tests for the LCAS tmap2 reader and writer. Most reading tests run twice: with the built-in
// fast YAML reader and with yaml-cpp alone, which must agree.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <random>
#include <sstream>
#include <string>

#include "io/io_test_util.hpp"
#include "mrpp/core/error.hpp"
#include "mrpp/io/map_file.hpp"
#include "mrpp/io/tmap2.hpp"

namespace mrpp::io {
namespace {

using test::at_line;
using test::expect_same_map;
using test::map_error;
using test::map_error_or_empty;
using test::map_file;

const std::string kClockHouse = "clockhouse_transportation_rowtagged.tmap2";
const std::string kRiseholme = "riseholme.tmap2";
constexpr double kInf = std::numeric_limits<double>::infinity();

// Two nodes, a at the origin and b 5 m away, joined both ways.
const std::string kTwoNodes = R"(name: tiny
nodes:
- meta: {map: tiny, node: a, pointset: tiny}
  node:
    name: a
    pose: {position: {x: 0.0, y: 0.0, z: 0.0}}
    edges:
    - {edge_id: a_b, node: b, action: row_traversal, config: []}
- meta: {map: tiny, node: b, pointset: tiny}
  node:
    name: b
    pose: {position: {x: 3.0, y: 4.0, z: 0.0}}
    edges:
    - {edge_id: b_a, node: a, action: move_base, config: []}
)";

const map::Edge& edge(const map::Map& m, const std::string& from, const std::string& to) {
  const auto e = m.find_edge(m.node_id(from), m.node_id(to));
  if (!e) throw std::runtime_error("no edge " + from + " -> " + to);
  return m.edge(*e);
}

class Tmap2Read : public ::testing::TestWithParam<bool> {
 protected:
  Tmap2Options options() const {
    Tmap2Options o;
    o.fast_reader = GetParam();
    return o;
  }
  map::Map parse(const std::string& text) const {
    return parse_tmap2(text, "tiny.tmap2", options());
  }
  std::string error(const std::string& text) const {
    return map_error([&] { parse(text); });
  }
};

INSTANTIATE_TEST_SUITE_P(Readers, Tmap2Read, ::testing::Values(true, false),
                         [](const auto& info) { return info.param ? "Fast" : "YamlCpp"; });

// ---------------------------------------------------------------------------------------------
// The real maps

TEST_P(Tmap2Read, LoadsClockHouse) {
  const map::Map m = read_tmap2(map_file(kClockHouse), options());
  EXPECT_EQ(m.name(), "clockhouse_transportation");
  EXPECT_EQ(m.node_count(), 743u);
  EXPECT_EQ(m.edge_count(), 1494u);
  int row_traversal = 0;
  for (const map::Edge& e : m.edges()) {
    EXPECT_EQ(e.max_speed, 1.0);
    EXPECT_EQ(e.restriction, "True");
    EXPECT_EQ(e.envelope_width, kInf);
    EXPECT_NE(e.reverse, kNoEdge);  // every path in this map is two-way
    row_traversal += e.action == "row_traversal";
  }
  EXPECT_EQ(row_traversal, 1440);
  const map::Node& first_row = m.node(m.node_id("t0-r0-c0"));
  EXPECT_EQ(first_row.tags, std::vector<std::string>{"188-189"});
  const map::Node& s10 = m.node(m.node_id("s10"));
  EXPECT_TRUE(s10.tags.empty());
  EXPECT_EQ(s10.x, -68.3);
  EXPECT_EQ(s10.y, 36.0);
  const auto untagged = std::count_if(m.nodes().begin(), m.nodes().end(),
                                      [](const map::Node& n) { return n.tags.empty(); });
  EXPECT_EQ(untagged, 7);
}

TEST_P(Tmap2Read, LoadsRiseholmeWithItsTopVel) {
  const map::Map m = read_tmap2(map_file(kRiseholme), options());
  EXPECT_EQ(m.name(), "riseholme_rtk");
  EXPECT_EQ(m.node_count(), 138u);
  EXPECT_EQ(m.edge_count(), 308u);
  int docks = 0;
  for (const map::Edge& e : m.edges()) {
    EXPECT_EQ(e.max_speed, 0.55);
    EXPECT_EQ(e.restriction, "True");  // restrictions: {robot_type: '', ...}
    docks += e.action == "dock";
  }
  EXPECT_EQ(docks, 3);
  EXPECT_EQ(m.max_edge_speed(), 0.55);
}

TEST_P(Tmap2Read, DefaultSpeedAppliesOnlyWithoutTopVel) {
  Tmap2Options o = options();
  o.default_max_speed = 0.8;
  const map::Map clockhouse = read_tmap2(map_file(kClockHouse), o);
  for (const map::Edge& e : clockhouse.edges()) EXPECT_EQ(e.max_speed, 0.8);
  const map::Map riseholme = read_tmap2(map_file(kRiseholme), o);
  for (const map::Edge& e : riseholme.edges()) EXPECT_EQ(e.max_speed, 0.55);
}

TEST_P(Tmap2Read, ReadMapDispatchesTmap2) {
  EXPECT_EQ(read_map(map_file(kRiseholme), options()).node_count(), 138u);
}

// ---------------------------------------------------------------------------------------------
// Fields

TEST_P(Tmap2Read, ReadsASmallMap) {
  const map::Map m = parse(kTwoNodes);
  EXPECT_EQ(m.name(), "tiny");
  ASSERT_EQ(m.node_count(), 2u);
  ASSERT_EQ(m.edge_count(), 2u);
  const map::Edge& ab = edge(m, "a", "b");
  EXPECT_DOUBLE_EQ(ab.length, 5.0);  // from the poses
  EXPECT_EQ(ab.max_speed, 1.0);
  EXPECT_EQ(ab.envelope_width, kInf);
  EXPECT_EQ(ab.action, "row_traversal");
  EXPECT_EQ(ab.restriction, "True");
  EXPECT_EQ(edge(m, "b", "a").action, "move_base");
}

TEST_P(Tmap2Read, SpeedPrecedenceAndConfigShapes) {
  const std::string text = R"(name: speeds
nodes:
- node:
    name: hub
    pose: {position: {x: 0, y: 0}}
    edges:
    # properties.max_speed wins over config top_vel
    - edge_id: hub_a
      node: a
      config: {top_vel: 0.3}
      properties: {max_speed: 0.7}
    # config as a map
    - edge_id: hub_b
      node: b
      config: {inflation_radius: 0.0, top_vel: 0.3}
    # config as a list of {namespace, name, value}
    - edge_id: hub_c
      node: c
      config:
      - {namespace: move_base/DWAPlannerROS, name: max_vel_x, value: 0.9}
      - {namespace: '', name: top_vel, value: 0.4}
    # config as a list of one-key maps
    - edge_id: hub_d
      node: d
      config:
      - top_vel: 0.45
    # nothing: the default
    - edge_id: hub_e
      node: e
      config: []
- node: {name: a, pose: {position: {x: 1, y: 0}}}
- node: {name: b, pose: {position: {x: 0, y: 1}}}
- node: {name: c, pose: {position: {x: -1, y: 0}}}
- node: {name: d, pose: {position: {x: 0, y: -1}}}
- node: {name: e, pose: {position: {x: 1, y: 1}}}
)";
  Tmap2Options o = options();
  o.default_max_speed = 1.5;
  const map::Map m = parse_tmap2(text, "speeds.tmap2", o);
  EXPECT_EQ(edge(m, "hub", "a").max_speed, 0.7);
  EXPECT_EQ(edge(m, "hub", "b").max_speed, 0.3);
  EXPECT_EQ(edge(m, "hub", "c").max_speed, 0.4);
  EXPECT_EQ(edge(m, "hub", "d").max_speed, 0.45);
  EXPECT_EQ(edge(m, "hub", "e").max_speed, 1.5);
}

TEST_P(Tmap2Read, WidthsAndLengths) {
  const std::string text = R"(name: widths
nodes:
- node:
    name: a
    pose: {position: {x: 0, y: 0}}
    edges:
    - {edge_id: a_b, node: b, properties: {envelope_width: 1.2, length: 7.5}}
    - {edge_id: a_c, node: c, properties: {width: 0.9}}
    - {edge_id: a_d, node: d, properties: {envelope_width: .inf}}
- node: {name: b, pose: {position: {x: 5, y: 0}}}
- node: {name: c, pose: {position: {x: 0, y: 2}}}
- node: {name: d, pose: {position: {x: 0, y: -2}}}
)";
  const map::Map m = parse(text);
  EXPECT_EQ(edge(m, "a", "b").envelope_width, 1.2);
  EXPECT_EQ(edge(m, "a", "b").length, 7.5);  // given, not the 5 m between the poses
  EXPECT_EQ(edge(m, "a", "c").envelope_width, 0.9);
  EXPECT_DOUBLE_EQ(edge(m, "a", "c").length, 2.0);
  EXPECT_EQ(edge(m, "a", "d").envelope_width, kInf);
}

TEST_P(Tmap2Read, Restrictions) {
  const std::string text = R"(name: restricted
nodes:
- node:
    name: a
    pose: {position: {x: 0, y: 0}}
    edges:
    - {edge_id: a_b, node: b, restrictions_planning: 'small and not loaded'}
    - {edge_id: a_c, node: c, restrictions: {robot_type: '', task_name: '', transition: ''}}
    - {edge_id: a_d, node: d, restrictions: {robot_type: thorvald, task_name: picking}}
    - {edge_id: a_e, node: e, restrictions_planning: true}
    - {edge_id: a_f, node: f, restrictions_planning: 'False', restrictions: {robot_type: x}}
    - {edge_id: a_g, node: g, restrictions_planning: ''}
- node: {name: b, pose: {position: {x: 1, y: 0}}}
- node: {name: c, pose: {position: {x: 2, y: 0}}}
- node: {name: d, pose: {position: {x: 3, y: 0}}}
- node: {name: e, pose: {position: {x: 4, y: 0}}}
- node: {name: f, pose: {position: {x: 5, y: 0}}}
- node:
    name: g
    pose: {position: {x: 6, y: 0}}
    restrictions_planning: tall
    edges:
    - {edge_id: g_a, node: a}
)";
  const map::Map m = parse(text);
  EXPECT_EQ(edge(m, "a", "b").restriction, "small and not loaded");
  EXPECT_EQ(edge(m, "a", "c").restriction, "True");
  EXPECT_EQ(edge(m, "a", "d").restriction, "thorvald");
  EXPECT_EQ(edge(m, "a", "e").restriction, "True");
  EXPECT_EQ(edge(m, "a", "f").restriction, "False");  // restrictions_planning wins
  // A node's restriction applies to the edges into it.
  EXPECT_EQ(edge(m, "a", "g").restriction, "tall");
  EXPECT_EQ(edge(m, "g", "a").restriction, "True");
}

TEST_P(Tmap2Read, AnchorsAliasesAndMergeKeys) {
  const std::string text = R"(name: anchored
defaults:
  row_edge: &row_edge
    action: row_traversal
    config: &slow_config
    - {namespace: '', name: top_vel, value: 0.25}
    restrictions_planning: &narrow 'narrow'
  origin: &origin {x: 0.0, y: 0.0}
nodes:
- node:
    name: a
    pose: {position: *origin}
    edges:
    - <<: *row_edge
      edge_id: a_b
      node: b
    - {edge_id: a_c, node: c, config: *slow_config, restrictions_planning: *narrow}
- node:
    name: b
    pose: {position: {x: 2.0, y: 0.0}}
    edges:
    - <<: *row_edge
      edge_id: b_a
      node: a
      action: move_base
- node: {name: c, pose: {position: {x: 0.0, y: 2.0}}}
)";
  const map::Map m = parse(text);
  const map::Edge& ab = edge(m, "a", "b");
  EXPECT_EQ(ab.action, "row_traversal");
  EXPECT_EQ(ab.max_speed, 0.25);
  EXPECT_EQ(ab.restriction, "narrow");
  EXPECT_EQ(edge(m, "b", "a").action, "move_base");  // a key of its own beats the merged one
  EXPECT_EQ(edge(m, "b", "a").max_speed, 0.25);
  EXPECT_EQ(edge(m, "a", "c").max_speed, 0.25);
  EXPECT_EQ(edge(m, "a", "c").restriction, "narrow");
  EXPECT_EQ(m.node(m.node_id("a")).x, 0.0);
}

// The fast reader reads each node entry out as soon as it is parsed and frees it; an entry that
// defines an anchor stays in the tree for the aliases after it.
TEST_P(Tmap2Read, AnchorsInsideNodeEntries) {
  const std::string text = R"(name: anchored
nodes:
- node:
    name: a
    pose: {position: &p {x: 1.0, y: 2.0}}
    edges:
    - &e {edge_id: a_b, node: b, action: row_traversal, properties: {max_speed: 0.3}}
- node:
    name: b
    pose: {position: {x: 4.0, y: 6.0}}
    edges:
    - {<<: *e, edge_id: b_a, node: a}
- node: {name: c, pose: {position: *p}}
)";
  const map::Map m = parse(text);
  EXPECT_EQ(edge(m, "b", "a").action, "row_traversal");
  EXPECT_EQ(edge(m, "b", "a").max_speed, 0.3);
  EXPECT_EQ(m.node(m.node_id("c")).x, 1.0);
  EXPECT_EQ(m.node(m.node_id("c")).y, 2.0);
}

// A bad entry is reported where the whole-tree reading reports it: the first fault in file
// order, whichever of the entries before and after it were read out early.
TEST_P(Tmap2Read, FirstFaultInFileOrder) {
  const std::string bad_then_duplicate = R"(name: m
nodes:
- node: {name: a, pose: {position: {x: 0, y: 0}}}
- node: {name: b}
- node: {name: a, pose: {position: {x: 2, y: 0}}}
)";
  EXPECT_CONTAINS(error(bad_then_duplicate), "tiny.tmap2: line 4: node 'b' has no pose.position");
  const std::string duplicate_then_bad = R"(name: m
nodes:
- node: {name: a, pose: {position: {x: 0, y: 0}}}
- node: {name: a, pose: {position: {x: 2, y: 0}}}
- node: {name: b}
)";
  EXPECT_CONTAINS(error(duplicate_then_bad),
                  "tiny.tmap2: line 4: duplicate node name 'a' (first defined at line 3)");
}

TEST_P(Tmap2Read, MapNameFallsBackToPointsetThenMetricMap) {
  std::string text = kTwoNodes;
  text.replace(0, text.find('\n'), "pointset: the_pointset\nmetric_map: the_metric_map");
  EXPECT_EQ(parse(text).name(), "the_pointset");
  text.replace(0, text.find('\n'), "metric_map: the_metric_map");
  EXPECT_EQ(parse(text).name(), "the_metric_map");
}

// ---------------------------------------------------------------------------------------------
// Bad input: one line naming the file and the thing at fault

TEST_P(Tmap2Read, MissingFile) {
  const std::string msg = map_error([&] { read_tmap2("/no/such/dir/farm.tmap2", options()); });
  EXPECT_CONTAINS(msg, "/no/such/dir/farm.tmap2: cannot open map file");
}

TEST_P(Tmap2Read, DirectoryInsteadOfFile) {
  const std::string msg = map_error([&] { read_tmap2(MRPP_DATA_DIR, options()); });
  EXPECT_CONTAINS(msg, "is a directory");
}

TEST_P(Tmap2Read, MalformedYamlGivesTheLine) {
  const std::string text = R"(name: broken
nodes:
- node:
    name: a
   pose: {position: {x: 0, y: 0}}
)";
  const std::string msg = error(text);
  EXPECT_CONTAINS(msg, "tiny.tmap2: " + at_line(text, "   pose") + "malformed YAML");
  EXPECT_EQ(msg.find('\n'), std::string::npos);
}

TEST_P(Tmap2Read, UnclosedFlowMapping) {
  const std::string text = R"(name: broken
nodes:
- node: {name: a, pose: {position: {x: 0, y: 0}}
- node: {name: b, pose: {position: {x: 1, y: 0}}}
)";
  EXPECT_CONTAINS(error(text), "tiny.tmap2: line 4: malformed YAML");
}

TEST_P(Tmap2Read, UndefinedAlias) {
  const std::string text = R"(name: broken
nodes:
- node: {name: a, pose: {position: *nowhere}}
)";
  EXPECT_CONTAINS(error(text), "tiny.tmap2: line 3: malformed YAML");
}

TEST_P(Tmap2Read, DeepNestingAndAliasBombs) {
  const std::string deep = "nodes: " + std::string(300, '[') + std::string(300, ']') + "\n";
  EXPECT_CONTAINS(error(deep), "tiny.tmap2: ");
  EXPECT_CONTAINS(error(deep), "nesting is too deep");
  // Each level refers four times to the one before: 4^12 copies if aliases were expanded.
  std::string bomb = "l0: &l0 [x, x, x, x]\n";
  for (int i = 1; i <= 12; ++i)
    bomb += fmt::format("l{0}: &l{0} [*l{1}, *l{1}, *l{1}, *l{1}]\n", i, i - 1);
  bomb += "nodes: *l12\n";
  EXPECT_CONTAINS(error(bomb), "tiny.tmap2: ");
}

TEST_P(Tmap2Read, EmptyFile) {
  EXPECT_CONTAINS(error(""), "tiny.tmap2: the file is empty");
  EXPECT_CONTAINS(error("# nothing here\n"), "tiny.tmap2: the file is empty");
}

TEST_P(Tmap2Read, TopLevelNotAMapping) {
  EXPECT_CONTAINS(error("- a\n- b\n"), "tiny.tmap2: line 1: not a tmap2 map");
}

TEST_P(Tmap2Read, MissingNodes) {
  EXPECT_CONTAINS(error("name: m\nmetric_map: m\n"), "tiny.tmap2: line 1: no 'nodes' list");
  EXPECT_CONTAINS(error("name: m\nnodes: 3\n"), "tiny.tmap2: line 2: 'nodes' is not a list");
}

TEST_P(Tmap2Read, EmptyMap) {
  EXPECT_CONTAINS(error("name: m\nnodes: []\n"), "tiny.tmap2: line 2: the map has no nodes");
  EXPECT_CONTAINS(error("name: m\nnodes:\n"), "tiny.tmap2: line 2: the map has no nodes");
}

TEST_P(Tmap2Read, NodeWithoutName) {
  const std::string text = R"(name: m
nodes:
- node: {name: a, pose: {position: {x: 0, y: 0}}}
- node: {pose: {position: {x: 1, y: 0}}}
)";
  EXPECT_CONTAINS(error(text), "tiny.tmap2: line 4: nodes entry #2 has no node name");
}

TEST_P(Tmap2Read, NodeWithoutPose) {
  const std::string text = R"(name: m
nodes:
- node: {name: a, pose: {position: {x: 0, y: 0}}}
- node: {name: b, edges: []}
)";
  EXPECT_CONTAINS(error(text), "tiny.tmap2: line 4: node 'b' has no pose.position");
}

TEST_P(Tmap2Read, NodeWithoutY) {
  const std::string text = R"(name: m
nodes:
- node: {name: a, pose: {position: {x: 0}}}
)";
  EXPECT_CONTAINS(error(text), "tiny.tmap2: line 3: node 'a': pose.position.y is missing");
}

TEST_P(Tmap2Read, PositionOfTheWrongType) {
  const std::string text = R"(name: m
nodes:
- node:
    name: a
    pose:
      position: [1.0, 2.0]
)";
  EXPECT_CONTAINS(error(text), at_line(text, "position:") +
                                   "node 'a': pose.position is not a mapping with x and y");
}

TEST_P(Tmap2Read, NonNumericCoordinate) {
  const std::string text = R"(name: m
nodes:
- node:
    name: a
    pose:
      position:
        x: twelve
        y: 0.0
)";
  EXPECT_CONTAINS(error(text), "tiny.tmap2: " + at_line(text, "x: twelve") +
                                   "node 'a': pose.position.x is not a number: 'twelve'");
}

TEST_P(Tmap2Read, NonFiniteCoordinates) {
  const std::string inf = R"(name: m
nodes:
- node: {name: a, pose: {position: {x: .inf, y: 0.0}}}
)";
  EXPECT_CONTAINS(error(inf), "line 3: node 'a': pose.position is not finite");
  const std::string nan = R"(name: m
nodes:
- node: {name: a, pose: {position: {x: 0.0, y: .nan}}}
)";
  EXPECT_CONTAINS(error(nan), "line 3: node 'a': pose.position.y is not a number: NaN");
}

TEST_P(Tmap2Read, DuplicateNodeNames) {
  const std::string text = R"(name: m
nodes:
- node: {name: a, pose: {position: {x: 0, y: 0}}}
- node: {name: b, pose: {position: {x: 1, y: 0}}}
- node: {name: a, pose: {position: {x: 2, y: 0}}}
)";
  EXPECT_CONTAINS(error(text),
                  "tiny.tmap2: line 5: duplicate node name 'a' (first defined at line 3)");
}

TEST_P(Tmap2Read, EdgeToUnknownNode) {
  const std::string text = R"(name: m
nodes:
- node:
    name: a
    pose: {position: {x: 0, y: 0}}
    edges:
    - {edge_id: a_b, node: b}
    - {edge_id: a_zz, node: zz}
- node: {name: b, pose: {position: {x: 1, y: 0}}}
)";
  EXPECT_CONTAINS(error(text), "tiny.tmap2: " + at_line(text, "a_zz") +
                                   "edge 'a_zz' from node 'a' goes to unknown node 'zz'");
}

TEST_P(Tmap2Read, EdgeWithoutTarget) {
  const std::string text = R"(name: m
nodes:
- node:
    name: a
    pose: {position: {x: 0, y: 0}}
    edges:
    - {edge_id: a_b, action: move_base}
)";
  EXPECT_CONTAINS(error(text), at_line(text, "a_b") + "edge 'a_b' of node 'a' has no target");
}

TEST_P(Tmap2Read, SelfLoopAndDuplicateEdge) {
  const std::string loop = R"(name: m
nodes:
- node:
    name: a
    pose: {position: {x: 0, y: 0}}
    edges:
    - {edge_id: a_a, node: a}
)";
  EXPECT_CONTAINS(error(loop), "line 7: edge 'a_a' of node 'a' is a self-loop");
  const std::string twice = R"(name: m
nodes:
- node:
    name: a
    pose: {position: {x: 0, y: 0}}
    edges:
    - {edge_id: a_b, node: b}
    - {edge_id: a_b_again, node: b}
- node: {name: b, pose: {position: {x: 1, y: 0}}}
)";
  EXPECT_CONTAINS(error(twice), "line 8: edge 'a_b_again': node 'a' has two edges to node 'b'");
}

TEST_P(Tmap2Read, BadSpeeds) {
  auto with_edge = [](const std::string& edge_fields) {
    return "name: m\n"
           "nodes:\n"
           "- node:\n"
           "    name: a\n"
           "    pose: {position: {x: 0, y: 0}}\n"
           "    edges:\n"
           "    - {edge_id: a_b, node: b, " +
           edge_fields +
           "}\n"
           "- node: {name: b, pose: {position: {x: 1, y: 0}}}\n";
  };
  EXPECT_CONTAINS(error(with_edge("properties: {max_speed: 0}")),
                  "tiny.tmap2: line 7: edge 'a_b': properties.max_speed must be a positive, "
                  "finite speed in m/s, got '0'");
  EXPECT_CONTAINS(error(with_edge("properties: {max_speed: -0.5}")),
                  "line 7: edge 'a_b': properties.max_speed must be a positive");
  EXPECT_CONTAINS(error(with_edge("properties: {max_speed: .inf}")),
                  "line 7: edge 'a_b': properties.max_speed must be a positive");
  EXPECT_CONTAINS(error(with_edge("properties: {max_speed: fast}")),
                  "line 7: edge 'a_b': properties.max_speed is not a number: 'fast'");
  EXPECT_CONTAINS(error(with_edge("config: {top_vel: -1}")),
                  "line 7: edge 'a_b': config top_vel must be a positive");
  EXPECT_CONTAINS(error(with_edge("config: [{name: top_vel, value: [1]}]")),
                  "line 7: edge 'a_b': config top_vel is not a number");
  EXPECT_CONTAINS(error(with_edge("properties: {envelope_width: -1}")),
                  "line 7: edge 'a_b': properties.envelope_width must be positive");
  EXPECT_CONTAINS(error(with_edge("properties: {width: narrow}")),
                  "line 7: edge 'a_b': properties.width is not a number: 'narrow'");
  EXPECT_CONTAINS(error(with_edge("properties: {length: 0}")),
                  "line 7: edge 'a_b': properties.length must be a positive");
  EXPECT_CONTAINS(error(with_edge("properties: [max_speed, 1]")),
                  "line 7: edge 'a_b': 'properties' is not a mapping");
  EXPECT_CONTAINS(error(with_edge("action: [row_traversal]")),
                  "line 7: edge 'a_b': 'action' is not a name");
  EXPECT_CONTAINS(error(with_edge("restrictions_planning: [a, b]")),
                  "line 7: edge 'a_b': restriction is not an expression string");
}

TEST_P(Tmap2Read, WrongShapes) {
  EXPECT_CONTAINS(error("name: m\nnodes:\n- just a string\n"),
                  "line 3: nodes entry #1 is not a mapping");
  EXPECT_CONTAINS(
      error("name: m\nnodes:\n- node: {name: a, pose: {position: {x: 0, y: 0}}, edges: 7}\n"),
      "line 3: node 'a': 'edges' is not a list");
  EXPECT_CONTAINS(
      error("name: m\nnodes:\n- node: {name: a, pose: {position: {x: 0, y: 0}}, edges: [b]}\n"),
      "line 3: node 'a': edge #1 is not a mapping");
  EXPECT_CONTAINS(
      error("name: m\nnodes:\n- node: {name: {first: a}, pose: {position: {x: 0, y: 0}}}\n"),
      "line 3: nodes entry #1 has no node name");
  EXPECT_CONTAINS(error("name: m\nnodes:\n- meta: {tag: [[x]]}\n  node: {name: a, pose: {position: "
                        "{x: 0, y: 0}}}\n"),
                  "line 3: node 'a': meta.tag is not a list of names");
}

TEST_P(Tmap2Read, BadDefaultSpeedOption) {
  Tmap2Options o = options();
  o.default_max_speed = 0.0;
  EXPECT_THROW(parse_tmap2(kTwoNodes, "tiny.tmap2", o), ConfigError);
}

// ---------------------------------------------------------------------------------------------
// The fast reader against yaml-cpp

TEST(Tmap2FastReader, MatchesYamlCppOnTheRealMaps) {
  for (const std::string& name : {kClockHouse, kRiseholme}) {
    SCOPED_TRACE(name);
    Tmap2Options slow;
    slow.fast_reader = false;
    expect_same_map(read_tmap2(map_file(name)), read_tmap2(map_file(name), slow));
  }
}

TEST(Tmap2FastReader, FallsBackToYamlCppForOtherYaml) {
  // Each text uses something the fast reader leaves to yaml-cpp; all mean the same map.
  const std::string texts[] = {
      // a multi-line plain scalar
      "name: two\n  words\nnodes:\n- node: {name: a, pose: {position: {x: 0, y: 0}}}\n",
      // a block scalar
      "name: |-\n  two words\nnodes:\n- node: {name: a, pose: {position: {x: 0, y: 0}}}\n",
      // a multi-line flow collection
      "name: two words\nnodes: [\n  {node: {name: a, pose: {position: {x: 0, y: 0}}}}]\n",
      // an explicit tag and a tab
      "name: two words\nnodes:\n- node:\n    name: a\n    pose: {position: {x: !!float 0, y: "
      "0}}\t\n",
      // double-quoted escapes are read by both
      "name: \"two\\x20words\"\nnodes:\n- node: {name: \"\\u0061\", pose: {position: {x: 0, y: "
      "0}}}\n",
  };
  for (const std::string& text : texts) {
    SCOPED_TRACE(text);
    Tmap2Options slow;
    slow.fast_reader = false;
    const map::Map fast = parse_tmap2(text, "t.tmap2");
    EXPECT_EQ(fast.name(), "two words");
    EXPECT_EQ(fast.node(0).name, "a");
    expect_same_map(fast, parse_tmap2(text, "t.tmap2", slow));
  }
}

// Random small edits of a valid map: whatever the fast reader accepts must mean what it means to
// yaml-cpp, and neither may throw anything but MapError.
TEST(Tmap2FastReader, AgreesWithYamlCppOnMutatedText) {
  const std::string base = R"(name: &n mutated
defaults:
  edge: &edge {action: row_traversal, config: [{name: top_vel, value: 0.5}]}
nodes:
- meta: {tag: ['r-1', "r-2"]}
  node:
    name: 'a''s'
    pose:
      position: {x: 0.0, y: -1.5e-1}
    edges:
    - <<: *edge
      edge_id: a_b   # a comment
      node: b
- node:
    name: b
    pose: {position: {x: 3, y: 4}}
    restrictions: {robot_type: small}
    edges:
    - {edge_id: b_a, node: "a's", properties: {max_speed: 0.25, envelope_width: .inf}}
)";
  const std::string alphabet = " \n:-'\"[]{},#&*!|>~.0a\\?<";
  std::mt19937 rng(12345);
  Tmap2Options slow;
  slow.fast_reader = false;
  int both_read = 0;
  for (int run = 0; run < 400; ++run) {
    std::string text = base;
    for (int k = 0, edits = 1 + static_cast<int>(rng() % 3); k < edits; ++k) {
      const std::size_t at = rng() % text.size();
      const char c = alphabet[rng() % alphabet.size()];
      switch (rng() % 3) {
        case 0:
          text.insert(at, 1, c);
          break;
        case 1:
          text.erase(at, 1);
          break;
        default:
          text[at] = c;
      }
    }
    SCOPED_TRACE(text);
    std::optional<map::Map> fast, reference;
    const std::string fast_error = map_error_or_empty([&] { fast = parse_tmap2(text, "m", {}); });
    const std::string slow_error =
        map_error_or_empty([&] { reference = parse_tmap2(text, "m", slow); });
    ASSERT_EQ(fast.has_value(), reference.has_value()) << fast_error << " | " << slow_error;
    if (fast) {
      ++both_read;
      expect_same_map(*fast, *reference);
    }
  }
  EXPECT_GT(both_read, 50);  // the edits do not all break the map
}

// ---------------------------------------------------------------------------------------------
// Writing

map::Map round_trip(const map::Map& m, bool fast_reader = true) {
  std::ostringstream out;
  write_tmap2(m, out);
  Tmap2Options o;
  o.fast_reader = fast_reader;
  return parse_tmap2(out.str(), "written.tmap2", o);
}

TEST(Tmap2Write, RoundTripsTheRealMaps) {
  for (const std::string& name : {kClockHouse, kRiseholme}) {
    SCOPED_TRACE(name);
    const map::Map m = read_tmap2(map_file(name));
    expect_same_map(m, round_trip(m));
    expect_same_map(m, round_trip(m, false));
  }
}

map::Map hand_built() {
  map::MapBuilder b("hand-built");
  b.set_name("it's a \"test\" map");
  b.add_node("a", 0.1, 0.2, {"row-1", "183-184"});
  b.add_node("1", 1.0 / 3.0, -2.5e-7);  // a name that looks like a number
  b.add_node("true", 1e9, 4.0);  // ... and like a boolean; x at the coordinate limit, "1.0e+09"
  b.add_node("x: y # z", -0.0, 7.0, {"'quoted'"});
  b.add_node("tab\there", 3.0, 3.0);
  map::EdgeSpec narrow;
  narrow.envelope_width = 0.95;
  narrow.max_speed = 0.3;
  narrow.action = "row_traversal";
  narrow.restriction = "small and (tall or not loaded)";
  b.add_two_way_edge("a", "1", narrow);
  map::EdgeSpec long_edge;
  long_edge.length = 12.345678901234567;
  b.add_edge("1", "true", long_edge);
  b.add_edge("true", "x: y # z");
  map::EdgeSpec closed;
  closed.restriction = "False";
  b.add_edge("x: y # z", "tab\there", closed);
  b.add_edge("tab\there", "a");
  return std::move(b).build();
}

TEST(Tmap2Write, RoundTripsAHandBuiltMap) {
  const map::Map m = hand_built();
  const map::Map back = round_trip(m);
  expect_same_map(m, back);
  expect_same_map(m, round_trip(m, false));
  EXPECT_EQ(edge(back, "a", "1").envelope_width, 0.95);
  EXPECT_EQ(edge(back, "a", "1").restriction, "small and (tall or not loaded)");
  EXPECT_EQ(edge(back, "1", "true").length, 12.345678901234567);
  EXPECT_EQ(edge(back, "true", "x: y # z").envelope_width, kInf);
}

TEST(Tmap2Write, WritesTheLcasFields) {
  std::ostringstream out;
  write_tmap2(hand_built(), out);
  const std::string text = out.str();
  for (const char* field :
       {"meta:\n  last_updated: ", "\nmetric_map: ", "\nname: ", "\npointset: ",
        "\ntransformation:\n", "\n- meta:\n    map: ", "    tag:\n    - 'row-1'\n",
        "    parent_frame: map\n", "      orientation:\n", "      xy_goal_tolerance: 0.3\n",
        "    restrictions_runtime: 'True'\n", "    verts:\n    - x: 0.69\n",
        "    - action: 'row_traversal'\n", "      edge_id: 'a_1'\n", "      config: []\n",
        "      fail_policy: fail\n", "        max_speed: 0.3\n",
        "        envelope_width: 0.95\n"}) {
    EXPECT_CONTAINS(text, field);
  }
}

TEST(Tmap2Write, PathOverloadReplacesTheFileAtomically) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("mrpp_io_test_" + std::to_string(std::random_device{}()));
  std::filesystem::create_directories(dir);
  const auto file = dir / "out.tmap2";
  std::ofstream(file) << "old contents\n";
  const map::Map m = hand_built();
  write_tmap2(m, file);
  expect_same_map(m, read_map(file));
  int entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1);  // no temporary file left behind
  std::filesystem::remove_all(dir);
}

TEST(Tmap2Write, PathOverloadFailsWithMapError) {
  const std::string msg =
      map_error([] { write_tmap2(hand_built(), std::filesystem::path("/no/such/dir/out.tmap2")); });
  EXPECT_CONTAINS(msg, "/no/such/dir/out.tmap2: cannot write map file");
}

TEST(Tmap2Write, FailedStreamThrows) {
  std::ostringstream out;
  out.setstate(std::ios::badbit);
  EXPECT_THROW(write_tmap2(hand_built(), out), MapError);
}

}  // namespace
}  // namespace mrpp::io
