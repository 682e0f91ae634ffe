// Tests for the MovingAI grid reader and the extension dispatch of read_map.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "io/io_test_util.hpp"
#include "mrpp/core/error.hpp"
#include "mrpp/io/map_file.hpp"
#include "mrpp/io/movingai.hpp"

namespace mrpp::io {
namespace {

using test::map_error;
using test::map_file;

// The grid rows of a MovingAI file, read independently of the reader under test.
std::vector<std::string> grid_rows(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line) && line != "map") {
  }
  std::vector<std::string> rows;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty()) rows.push_back(line);
  }
  return rows;
}

bool free_cell(char c) {
  return c == '.' || c == 'G' || c == 'S';
}

TEST(MovingAi, MazeHasANodePerFreeCellAndFourConnectedEdges) {
  const auto file = map_file("maze-32-32-2.map");
  const std::vector<std::string> rows = grid_rows(file);
  ASSERT_EQ(rows.size(), 32u);
  std::size_t free_cells = 0, neighbour_pairs = 0;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    ASSERT_EQ(rows[r].size(), 32u);
    for (std::size_t c = 0; c < rows[r].size(); ++c) {
      if (!free_cell(rows[r][c])) continue;
      ++free_cells;
      neighbour_pairs += c + 1 < rows[r].size() && free_cell(rows[r][c + 1]);
      neighbour_pairs += r + 1 < rows.size() && free_cell(rows[r + 1][c]);
    }
  }

  const map::Map m = read_movingai_map(file);
  EXPECT_EQ(m.name(), "maze-32-32-2");
  EXPECT_EQ(m.node_count(), free_cells);
  EXPECT_EQ(m.edge_count(), 2 * neighbour_pairs);
  for (const map::Node& n : m.nodes()) {
    // "column-row" at x = column, y = -row, on a free cell.
    const auto dash = n.name.find('-');
    ASSERT_NE(dash, std::string::npos) << n.name;
    const int c = std::stoi(n.name.substr(0, dash));
    const int r = std::stoi(n.name.substr(dash + 1));
    EXPECT_EQ(n.x, c);
    EXPECT_EQ(n.y, -r);
    EXPECT_TRUE(free_cell(rows[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)]));
  }
  for (const map::Edge& e : m.edges()) {
    const map::Node& a = m.node(e.from);
    const map::Node& b = m.node(e.to);
    EXPECT_EQ(std::abs(a.x - b.x) + std::abs(a.y - b.y), 1.0) << a.name << " -> " << b.name;
    EXPECT_EQ(e.length, 1.0);
    EXPECT_EQ(e.max_speed, 1.0);
    EXPECT_NE(e.reverse, kNoEdge);
  }
}

TEST(MovingAi, WarehouseAndRandomGridsLoad) {
  for (const char* name : {"warehouse-10-20-10-2-1.map", "random-32-32-10.map"}) {
    SCOPED_TRACE(name);
    const auto file = map_file(name);
    std::size_t free_cells = 0;
    for (const std::string& row : grid_rows(file)) {
      for (char c : row) free_cells += free_cell(c);
    }
    EXPECT_EQ(read_map(file).node_count(), free_cells);
  }
}

TEST(MovingAi, SpeedOptionAndSmallGrid) {
  const std::string text =
      "type octile\n"
      "height 2\n"
      "width 3\n"
      "map\n"
      ".@G\n"
      "S..\n";
  const map::Map m = parse_movingai_map(text, "grids/tiny.map", 0.5);
  EXPECT_EQ(m.name(), "tiny");
  EXPECT_EQ(m.node_count(), 5u);
  // 0-0 - 0-1 - 1-1 - 2-1 - 2-0: four two-way edges.
  EXPECT_EQ(m.edge_count(), 8u);
  EXPECT_TRUE(m.find_edge(m.node_id("0-0"), m.node_id("0-1")));
  EXPECT_TRUE(m.find_edge(m.node_id("2-1"), m.node_id("2-0")));
  EXPECT_FALSE(m.find_edge(m.node_id("0-0"), m.node_id("2-0")));
  for (const map::Edge& e : m.edges()) EXPECT_EQ(e.max_speed, 0.5);
  EXPECT_EQ(m.node(m.node_id("2-1")).x, 2.0);
  EXPECT_EQ(m.node(m.node_id("2-1")).y, -1.0);
}

TEST(MovingAi, WindowsLineEndingsAndHeaderOrder) {
  const std::string text = "type octile\r\nwidth 2\r\nheight 1\r\nmap\r\n..\r\n\r\n";
  EXPECT_EQ(parse_movingai_map(text, "crlf.map").node_count(), 2u);
}

std::string movingai_error(const std::string& text) {
  return map_error([&] { parse_movingai_map(text, "bad.map"); });
}

TEST(MovingAi, BadHeaders) {
  EXPECT_CONTAINS(movingai_error(""), "bad.map: no 'map' line");
  EXPECT_CONTAINS(movingai_error("type hex\nheight 1\nwidth 1\nmap\n.\n"),
                  "bad.map: line 1: unsupported grid type 'hex'");
  EXPECT_CONTAINS(movingai_error("type octile\nheight 1\nmap\n.\n"),
                  "bad.map: line 3: missing 'width' before 'map'");
  EXPECT_CONTAINS(movingai_error("type octile\nheight one\nwidth 1\nmap\n.\n"),
                  "bad.map: line 2: height must be a whole number from 1 to 100000, got 'one'");
  EXPECT_CONTAINS(movingai_error("type octile\nheight 1\nwidth -4\nmap\n.\n"),
                  "bad.map: line 3: width must be a whole number");
  EXPECT_CONTAINS(movingai_error("type octile\nheight 1\nwidth 1\ncolour blue\nmap\n.\n"),
                  "bad.map: line 4: unexpected header line 'colour blue'");
}

TEST(MovingAi, BadRows) {
  const std::string header = "type octile\nheight 2\nwidth 3\nmap\n";
  EXPECT_CONTAINS(movingai_error(header + "...\n..\n"),
                  "bad.map: line 6: row 1 has 2 cells, expected width 3");
  EXPECT_CONTAINS(movingai_error(header + "...\n.x.\n"),
                  "bad.map: line 6: row 1, column 1: unknown cell character 'x'");
  EXPECT_CONTAINS(movingai_error(header + "...\n"),
                  "bad.map: the header's height is 2 but the grid has 1 rows");
  EXPECT_CONTAINS(movingai_error(header + "...\n...\n...\n"),
                  "bad.map: line 7: more rows than the header's height 2");
  EXPECT_CONTAINS(movingai_error(header + "@@@\nTTT\n"), "bad.map: the grid has no free cell");
}

TEST(MovingAi, MissingFile) {
  EXPECT_CONTAINS(map_error([] { read_movingai_map("/no/such/grid.map"); }),
                  "/no/such/grid.map: cannot open map file");
}

TEST(ReadMap, DispatchesOnTheExtension) {
  EXPECT_EQ(read_map(map_file("maze-32-32-2.map")).name(), "maze-32-32-2");
  EXPECT_EQ(read_map(map_file("riseholme.tmap2")).name(), "riseholme_rtk");
  EXPECT_CONTAINS(map_error([] { read_map("farm.txt"); }),
                  "farm.txt: unknown map format: '.txt' (expected .tmap2, .yaml, .yml or .map)");
  EXPECT_CONTAINS(map_error([] { read_map("farm"); }),
                  "farm: unknown map format: no file extension");
}

TEST(ReadMap, ExtensionIsCaseInsensitive) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("mrpp_io_test_" + std::to_string(std::random_device{}()));
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(map_file("maze-32-32-2.map"), dir / "MAZE.MAP");
  std::filesystem::copy_file(map_file("riseholme.tmap2"), dir / "farm.YAML");
  EXPECT_EQ(read_map(dir / "MAZE.MAP").name(), "MAZE");
  EXPECT_EQ(read_map(dir / "farm.YAML").node_count(), 138u);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace mrpp::io
