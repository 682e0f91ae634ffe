// Small hostile files: each gives one MapError naming the file (and the line where there is one),
// whichever YAML reader reads it, instead of a crash, a hang or memory without end. The limits
// are those of include/mrpp/map/limits.hpp (docs/map-format.md, "Limits").

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <string>

#include "io/io_test_util.hpp"
#include "mrpp/io/movingai.hpp"
#include "mrpp/io/tmap2.hpp"
#include "mrpp/map/limits.hpp"
#include "support/hostile_maps.hpp"

namespace mrpp::io {
namespace {

using test::map_error;

class LoadLimits : public ::testing::TestWithParam<bool> {
 protected:
  map::Map parse(const std::string& text) const {
    Tmap2Options o;
    o.fast_reader = GetParam();
    return parse_tmap2(text, "bomb.tmap2", o);
  }
  std::string error(const std::string& text) const {
    return map_error([&] { parse(text); });
  }
};

INSTANTIATE_TEST_SUITE_P(Readers, LoadLimits, ::testing::Values(true, false),
                         [](const auto& info) { return info.param ? "Fast" : "YamlCpp"; });

/// Two nodes a -> b, the edge carrying `restriction`.
std::string with_restriction(const std::string& restriction) {
  return "nodes:\n- node:\n    name: a\n    pose: {position: {x: 0, y: 0}}\n    edges:\n"
         "    - node: b\n      restrictions_planning: '" +
         restriction + "'\n- node:\n    name: b\n    pose: {position: {x: 1, y: 0}}\n";
}

TEST_P(LoadLimits, DeeplyNestedRestrictionIsRefusedAtLoadWithTheLine) {
  const int depth = 200'000;
  const std::string msg = error(mrpp::test::nested_restriction_map(depth));
  EXPECT_CONTAINS(msg, "bomb.tmap2: line 7: edge 'a_b': restriction expression '((((");
  EXPECT_CONTAINS(msg, "nested too deeply");
  EXPECT_LT(msg.size(), 400u);  // the expression is quoted, not printed whole
  EXPECT_CONTAINS(error(with_restriction(std::string(depth, '!') + "x")), "nested too deeply");
  // The limit itself is fine.
  const int ok = map::kMaxRestrictionDepth - 1;
  const auto m = parse(with_restriction(std::string(ok, '(') + "x" + std::string(ok, ')')));
  EXPECT_EQ(m.edge_count(), 1u);
}

TEST_P(LoadLimits, BadRestrictionsAreFoundAtLoadNotWhenARunStarts) {
  EXPECT_CONTAINS(error(with_restriction("small and")),
                  "bomb.tmap2: line 7: edge 'a_b': restriction expression 'small and': expected "
                  "a name at character 10");
  EXPECT_CONTAINS(error(with_restriction("(small")), "missing ')'");
  // A node's restriction is checked at the node's line too.
  const std::string node_restricted =
      "nodes:\n- node:\n    name: a\n    pose: {position: {x: 0, y: 0}}\n"
      "    restrictions_planning: 'tall or'\n";
  EXPECT_CONTAINS(error(node_restricted), "bomb.tmap2: line 5: node 'a': restriction expression");
}

TEST_P(LoadLimits, CopiesOfNodeRestrictionsAreBounded) {
  // One long node restriction, copied to every one of many edges into the node.
  const std::string restriction = "r" + std::string(20'000, 'x');
  std::string text =
      "nodes:\n- node:\n    name: hub\n    pose: {position: {x: 0, y: 0}}\n"
      "    restrictions_planning: " +
      restriction + "\n";
  for (int i = 0; i < 2000; ++i) {
    text += fmt::format(
        "- node: {{name: n{0}, pose: {{position: {{x: {0}, y: 1}}}}, edges: "
        "[{{node: hub}}]}}\n",
        i + 1);
  }
  EXPECT_CONTAINS(error(text), "the restrictions of the edges add up to more than");
}

TEST_P(LoadLimits, CoordinatesAreRangeChecked) {
  const auto at = [](const std::string& x) {
    return "nodes:\n- node:\n    name: a\n    pose:\n      position: {x: " + x +
           ", y: 0}\n    edges: [{node: b}]\n- node: {name: b, pose: {position: {x: 0, y: 0}}}\n";
  };
  EXPECT_CONTAINS(error(at("1e300")),
                  "bomb.tmap2: line 5: node 'a': pose.position (1e+300, 0) is out of range");
  EXPECT_CONTAINS(error(at("-1.000001e9")), "out of range");
  EXPECT_EQ(parse(at("-1e9")).node_count(), 2u);
}

TEST_P(LoadLimits, AClaimedLengthDoesNotSizeTheCrossingGrid) {
  // 141 km between the nodes, and a claimed length of a millimetre: the grid is sized by the
  // segments as drawn, so this loads at once (it used to ask for 10^16 cells).
  const std::string text = R"(nodes:
- node:
    name: a
    pose: {position: {x: 0, y: 0}}
    edges: [{node: b, properties: {length: 0.001}}]
- node:
    name: b
    pose: {position: {x: 100000, y: 100000}}
    edges: [{node: a, properties: {length: 0.001}}]
- node:
    name: c
    pose: {position: {x: 0, y: 100000}}
    edges: [{node: d, properties: {length: 0.001}}]
- node:
    name: d
    pose: {position: {x: 100000, y: 0}}
)";
  const map::Map m = parse(text);
  EXPECT_EQ(m.crossing_pairs().size(), 2u);  // c->d crosses a->b and b->a
}

TEST_P(LoadLimits, StackedCopiesOfAMapAreRefused) {
  // 40 copies of one 200-node row at the same place: every segment crosses (overlaps) about
  // 120 others. No planner can use that, and the pairs would grow with the square of the copies.
  const std::string text = mrpp::test::stacked_rows_map(40, 200);
  EXPECT_CONTAINS(error(text), "bomb.tmap2: more than");
  EXPECT_CONTAINS(error(text), "is this several maps stacked on one another?");
}

TEST_P(LoadLimits, PercentLines) {
  for (const std::string text : {"nodes:\n%\n", "%x\nnodes: []\n", "%\n", "nodes: []\n%YAML\n"}) {
    SCOPED_TRACE(text);
    EXPECT_CONTAINS(error(text), "bomb.tmap2: ");
  }
}

TEST_P(LoadLimits, NulBytesAndOtherControlCharactersAreRefused) {
  using namespace std::string_literals;
  const std::string nul = "nodes:\n- node:\n    name: a\0b\n    pose: {position: {x: 0, y: 0}}\n"s;
  EXPECT_EQ(error(nul),
            "bomb.tmap2: line 3, column 12: a NUL byte (a map file must be UTF-8 text)");
  EXPECT_CONTAINS(error("nodes:\n- node:\n    name: 'a\x1b[31m'\n"),
                  "line 3, column 13: control character \\x1b");
  // Written as an escape, a NUL is text both readers decode alike.
  const map::Map m =
      parse("nodes:\n- node:\n    name: \"a\\0b\"\n    pose: {position: {x: 0, y: 0}}\n");
  EXPECT_EQ(m.node(0).name, std::string("a\0b", 3));
}

TEST_P(LoadLimits, InvalidUtf8IsRefused) {
  EXPECT_EQ(error("nodes:\n- node:\n    name: a\xff\n"),
            "bomb.tmap2: line 3, column 12: invalid UTF-8 (byte \\xff) (a map file must be UTF-8 "
            "text)");
  EXPECT_CONTAINS(error("name: \xc0\xaf\n"), "invalid UTF-8");      // overlong '/'
  EXPECT_CONTAINS(error("name: \xed\xa0\x80\n"), "invalid UTF-8");  // a surrogate
  const map::Map m = parse(
      "name: caf\xc3\xa9\nnodes:\n- node: {name: \xe2\x86\x92, pose: {position: {x: 0, y: 0}}}\n");
  EXPECT_EQ(m.name(), "caf\xc3\xa9");
}

TEST(LoadLimitsFast, MergeChainsAreMemoised) {
  // Each level merges the one before twice: 2^40 steps if merges were followed afresh.
  const std::string text = mrpp::test::merge_chain_map(40);
  const map::Map m = parse_tmap2(text, "merge.tmap2");
  EXPECT_EQ(m.node_count(), 1u);
  // yaml-cpp copies every alias, so it stops at its node budget rather than merging.
  Tmap2Options slow;
  slow.fast_reader = false;
  EXPECT_CONTAINS(map_error([&] { parse_tmap2(text, "merge.tmap2", slow); }), "merge.tmap2: ");
}

TEST_P(LoadLimits, MergesKeepTheirMeaning) {
  // Own keys win; of a list of bases the first that has a key wins; a base's own merges count.
  const std::string text = R"(defaults:
  inner: &inner {action: inner_action, properties: {max_speed: 0.3}}
  outer: &outer {<<: *inner, action: outer_action}
  other: &other {properties: {max_speed: 0.9}, edge_id: from_other}
nodes:
- node:
    name: a
    pose: {position: {x: 0, y: 0}}
    edges:
    - <<: [*outer, *other]
      node: b
    - <<: *other
      node: c
      action: own_action
- node: {name: b, pose: {position: {x: 1, y: 0}}}
- node: {name: c, pose: {position: {x: 0, y: 1}}}
)";
  const map::Map m = parse(text);
  const auto& ab = m.edge(*m.find_edge(m.node_id("a"), m.node_id("b")));
  EXPECT_EQ(ab.action, "outer_action");
  EXPECT_DOUBLE_EQ(ab.max_speed, 0.3);
  const auto& ac = m.edge(*m.find_edge(m.node_id("a"), m.node_id("c")));
  EXPECT_EQ(ac.action, "own_action");
  EXPECT_DOUBLE_EQ(ac.max_speed, 0.9);
}

TEST(LoadLimitsFast, MergeWorkIsBudgeted) {
  // One base with 2000 keys, merged into 800 mappings: more entries than the budget allows for a
  // file this small.
  std::string text = "big: &big\n";
  for (int i = 0; i < 2000; ++i) text += fmt::format("  k{}: 1\n", i);
  text += "many:\n";
  for (int i = 0; i < 800; ++i) text += "- {<<: *big}\n";
  text += "nodes: []\n";
  EXPECT_CONTAINS(map_error([&] { parse_tmap2(text, "merge.tmap2"); }),
                  "merge.tmap2: YAML merge keys (<<) expand to too many entries");
}

TEST(LoadLimitsMovingAi, HugeGridsAreRefusedFromTheHeader) {
  EXPECT_CONTAINS(map_error([] {
                    parse_movingai_map("type octile\nheight 10000\nwidth 10000\nmap\n", "big.map");
                  }),
                  "big.map: line 4: a 10000 x 10000 grid is too large: at most 1048576 cells");
  // A control character in a cell is quoted, not printed.
  EXPECT_CONTAINS(
      map_error([] { parse_movingai_map("type octile\nheight 1\nwidth 1\nmap\n\x1b\n", "x.map"); }),
      "unknown cell character '\\x1b'");
}

}  // namespace
}  // namespace mrpp::io
