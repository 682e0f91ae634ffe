#pragma once
// Small hostile tmap2 files of the review of the loaders (docs/map-format.md, "Limits"), shared
// by the tests that expect them refused and the benchmark that times the refusal.

#include <fmt/format.h>

#include <string>

namespace mrpp::test {

/// Two nodes a -> b; the edge's restriction (line 7) is `depth` parentheses around `x`.
inline std::string nested_restriction_map(int depth) {
  return "nodes:\n- node:\n    name: a\n    pose: {position: {x: 0, y: 0}}\n    edges:\n"
         "    - node: b\n      restrictions_planning: '" +
         std::string(depth, '(') + "x" + std::string(depth, ')') +
         "'\n- node:\n    name: b\n    pose: {position: {x: 1, y: 0}}\n";
}

/// Merge keys where each of `levels` levels merges the one before twice (2^levels steps if
/// merges were followed afresh), then one node merging the last level. Ends inside that node's
/// mapping, so callers may add keys to it.
inline std::string merge_chain_map(int levels) {
  std::string text = "base0: &m0 {k0: 0}\n";
  for (int i = 1; i <= levels; ++i) {
    text += fmt::format("base{0}: &m{0}\n  <<: [*m{1}, *m{1}]\n  k{0}: {0}\n", i, i - 1);
  }
  return text + fmt::format(
                    "nodes:\n- node:\n    <<: *m{}\n    name: a\n    pose: {{position: "
                    "{{x: 0, y: 0}}}}\n",
                    levels);
}

/// `copies` copies of one row of `length` nodes, all at the same place: each segment crosses
/// (overlaps) about three segments of every other copy.
inline std::string stacked_rows_map(int copies, int length) {
  std::string text = "nodes:\n";
  for (int copy = 0; copy < copies; ++copy) {
    for (int i = 0; i < length; ++i) {
      text += fmt::format(
          "- node: {{name: c{0}-{1}, pose: {{position: {{x: {1}, y: 0}}}}{2}}}\n", copy, i,
          i + 1 < length ? fmt::format(", edges: [{{node: c{}-{}}}]", copy, i + 1) : std::string());
    }
  }
  return text;
}

}  // namespace mrpp::test
