// Reading a tmap2 map from a file goes through the file in passes, giving back the pages each
// pass has read (the text is mapped, not copied). These tests check that a file read that way
// gives exactly what the same text gives in memory: the same map, node by node and edge by
// edge, and the same first error, with faults placed across the boundaries of the passes'
// pieces (one megabyte of whole lines).

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>

#include "io/io_test_util.hpp"
#include "mrpp/core/error.hpp"
#include "mrpp/io/tmap2.hpp"
#include "mrpp/map/polytunnel.hpp"
#include "support/temp_files.hpp"

namespace mrpp::io {
namespace {

using test::map_error;

constexpr std::size_t kPiece = std::size_t{1} << 20;  // the readers' progress step
constexpr int kChain = 8000;                          // nodes: a text of some 2.3 MB

void write(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

// `text` with `what` at `at` (std::string::insert of a literal trips GCC 12's -Wrestrict).
std::string inserted(const std::string& text, std::size_t at, std::string_view what) {
  std::string out;
  out.reserve(text.size() + what.size());
  out.append(text, 0, at).append(what).append(text, at);
  return out;
}

// Same nodes and edges in the same order, field by field.
void expect_identical(const map::Map& a, const map::Map& b) {
  EXPECT_EQ(a.name(), b.name());
  ASSERT_EQ(a.node_count(), b.node_count());
  ASSERT_EQ(a.edge_count(), b.edge_count());
  for (NodeId i = 0; i < a.node_count(); ++i) {
    EXPECT_EQ(a.node(i).name, b.node(i).name);
    EXPECT_EQ(a.node(i).x, b.node(i).x);
    EXPECT_EQ(a.node(i).y, b.node(i).y);
    EXPECT_EQ(a.node(i).tags, b.node(i).tags);
  }
  for (EdgeId e = 0; e < a.edge_count(); ++e) {
    const map::Edge &x = a.edge(e), &y = b.edge(e);
    EXPECT_EQ(x.from, y.from);
    EXPECT_EQ(x.to, y.to);
    EXPECT_EQ(x.length, y.length);
    EXPECT_EQ(x.max_speed, y.max_speed);
    EXPECT_EQ(x.envelope_width, y.envelope_width);
    EXPECT_EQ(x.action, y.action);
    EXPECT_EQ(x.restriction, y.restriction);
  }
}

// A row of `n` nodes joined both ways, one entry per node, with an anchor in the first entry
// that the last entry's alias uses: the first entry stays in the YAML tree until the end, far
// behind the pages the reader has given back. Node restrictions make the edges into them
// conjoined.
std::string anchored_chain(int n) {
  std::string t = "name: chain\nnodes:\n";
  for (int i = 0; i < n; ++i) {
    t += fmt::format(
        "- meta: {{map: chain, node: n{0}, pointset: chain, tag: [row]}}\n"
        "  node:\n"
        "    name: n{0}\n"
        "    pose: {{position: {{x: {0}.25, y: 1.0, z: 0.0}}}}\n",
        i);
    if (i % 7 == 3) t += "    restrictions_planning: small\n";
    t += "    edges:\n";
    if (i > 0) {
      t += fmt::format("    - {{edge_id: n{0}_n{1}, node: n{1}, action: row_traversal}}\n", i,
                       i - 1);
    }
    if (i + 1 < n) {
      t += fmt::format("    - edge_id: n{0}_n{1}\n      node: n{1}\n", i, i + 1);
      if (i == 0) {
        t += "      properties: &slow {max_speed: 0.3}\n";
      } else if (i == n - 2) {
        t += "      properties: *slow\n";
      } else {
        t += fmt::format("      properties: {{max_speed: 0.{}}}\n", 1 + i % 9);
      }
    }
  }
  return t;
}

// With the fast YAML reader (which gives back pages as it parses); Tmap2File runs a test with
// yaml-cpp too, which reads the text whole but still has it checked in pieces.
class Tmap2FileFast : public ::testing::Test {
 protected:
  Tmap2Options options() const {
    Tmap2Options o;
    o.fast_reader = fast_;
    return o;
  }
  // The map or the error message read from the file, then from the same text in memory under
  // the file's name: both must agree.
  void expect_file_reads_as_text(const std::string& text, const std::string& name) {
    const std::filesystem::path file = dir_.path() / name;
    write(file, text);
    const std::string from_file =
        test::map_error_or_empty([&] { file_map_ = read_tmap2(file, options()); });
    const std::string from_text =
        test::map_error_or_empty([&] { text_map_ = parse_tmap2(text, file.string(), options()); });
    EXPECT_EQ(from_file, from_text);
    if (from_file.empty() && from_text.empty()) expect_identical(*file_map_, *text_map_);
  }
  std::string file_error(const std::string& text, const std::string& name) {
    const std::filesystem::path file = dir_.path() / name;
    write(file, text);
    return map_error([&] { read_tmap2(file, options()); });
  }

  mrpp::test::TempDir dir_{"io", "tmap2_file"};
  bool fast_ = true;
  std::optional<map::Map> file_map_, text_map_;
};

class Tmap2File : public Tmap2FileFast, public ::testing::WithParamInterface<bool> {
 protected:
  void SetUp() override { fast_ = GetParam(); }
};

INSTANTIATE_TEST_SUITE_P(Readers, Tmap2File, ::testing::Values(true, false),
                         [](const auto& info) { return info.param ? "Fast" : "YamlCpp"; });

TEST_F(Tmap2FileFast, LargeGeneratedFarmReadsAsItsText) {
  map::PolytunnelParams p;
  p.tunnels = 12;
  std::ostringstream out;
  write_tmap2(map::generate_polytunnel(p), out);
  const std::string text = out.str();
  ASSERT_GT(text.size(), 2 * kPiece);
  expect_file_reads_as_text(text, "farm.tmap2");
  ASSERT_TRUE(file_map_.has_value());
  EXPECT_EQ(file_map_->node_count(), map::generate_polytunnel(p).node_count());
}

TEST_P(Tmap2File, AnEntryKeptForItsAnchorIsReadBackAfterItsPagesWereGivenBack) {
  const std::string text = anchored_chain(kChain);
  ASSERT_GT(text.size(), 2 * kPiece);
  expect_file_reads_as_text(text, "chain.tmap2");
  ASSERT_TRUE(file_map_.has_value());
  const map::Map& m = *file_map_;
  const auto edge = [&m](const std::string& a, const std::string& b) -> const map::Edge& {
    return m.edge(*m.find_edge(m.node_id(a), m.node_id(b)));
  };
  EXPECT_EQ(edge(fmt::format("n{}", kChain - 2), fmt::format("n{}", kChain - 1)).max_speed, 0.3);
  EXPECT_EQ(edge("n2", "n3").restriction, "small");
  EXPECT_EQ(edge("n4", "n3").restriction, "small");
  EXPECT_EQ(edge("n3", "n4").restriction, "True");
}

// A bad byte on the first line of the second piece, and one far into the file: the line and
// column count across the pieces.
TEST_P(Tmap2File, TextFaultsAcrossPiecesGiveTheirLineAndColumn) {
  const std::string text = anchored_chain(kChain);
  std::string at_piece = text;
  const std::size_t piece_end = at_piece.find('\n', kPiece) + 1;
  at_piece = inserted(at_piece, piece_end, "\xff");
  expect_file_reads_as_text(at_piece, "at_piece.tmap2");
  EXPECT_CONTAINS(file_error(at_piece, "at_piece.tmap2"),
                  fmt::format("line {}, column 1: invalid UTF-8 (byte \\xff)",
                              test::line_of(at_piece, "\xff")));

  std::string late = text;
  const std::size_t name_at = late.find("name: n7000\n") + 8;
  late = inserted(late, name_at, "\x1b");
  expect_file_reads_as_text(late, "late.tmap2");
  EXPECT_CONTAINS(
      file_error(late, "late.tmap2"),
      fmt::format("line {}, column 13: control character \\x1b", test::line_of(late, "\x1b")));
}

TEST_F(Tmap2FileFast, ErrorsLateInALargeFileAreTheTextsErrors) {
  const std::string text = anchored_chain(kChain);
  std::string unknown = text;
  const std::string last_edge = fmt::format("node: n{}, action", kChain - 2);
  unknown.replace(unknown.rfind(last_edge), last_edge.size(), "node: nowhere, action");
  expect_file_reads_as_text(unknown, "unknown.tmap2");
  EXPECT_CONTAINS(file_error(unknown, "unknown.tmap2"), "goes to unknown node 'nowhere'");

  std::string duplicate = text;
  const std::string name = fmt::format("    name: n{}\n", kChain - 2);
  duplicate.replace(duplicate.rfind(name), name.size(), "    name: n3\n");
  expect_file_reads_as_text(duplicate, "duplicate.tmap2");
  EXPECT_CONTAINS(file_error(duplicate, "duplicate.tmap2"), "duplicate node name 'n3'");

  std::string malformed = text;
  malformed = inserted(malformed, malformed.rfind("- meta"), "- node: [unclosed\n");
  expect_file_reads_as_text(malformed, "malformed.tmap2");
}

// A file that cannot be mapped (a pipe) is read whole, with the same result.
TEST_P(Tmap2File, APipeReadsAsAFile) {
  const std::string text = anchored_chain(50);
  const std::filesystem::path fifo = dir_.path() / "pipe.tmap2";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::thread writer([&] { write(fifo, text); });
  std::optional<map::Map> from_pipe;
  const std::string error =
      test::map_error_or_empty([&] { from_pipe = read_tmap2(fifo, options()); });
  writer.join();
  ASSERT_EQ(error, "");
  expect_identical(*from_pipe, parse_tmap2(text, "pipe", options()));
}

TEST_P(Tmap2File, AnEmptyFileIsStillAnEmptyMap) {
  EXPECT_CONTAINS(file_error("", "empty.tmap2"),
                  "empty.tmap2: the file is empty (expected a tmap2 map)");
}

}  // namespace
}  // namespace mrpp::io
