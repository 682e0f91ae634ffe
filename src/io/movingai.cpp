#include "mrpp/io/movingai.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "io/text_file.hpp"
#include "mrpp/core/error.hpp"
#include "mrpp/core/text.hpp"
#include "mrpp/map/limits.hpp"

namespace mrpp::io {

namespace {

struct TextLine {
  std::string_view text;
  int number;  // 1-based
};

std::vector<TextLine> split_lines(std::string_view text) {
  std::vector<TextLine> lines;
  int number = 0;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back({line, ++number});
    start = end + 1;
  }
  return lines;
}

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t");
  return s.substr(first, last - first + 1);
}

bool is_free(char c) {
  return c == '.' || c == 'G' || c == 'S';
}
bool is_blocked(char c) {
  return c == '@' || c == 'O' || c == 'T' || c == 'W';
}

// A side this long would not be a MovingAI benchmark (and the cell count is capped too: see
// map/limits.hpp).
constexpr int kMaxSide = 100'000;

}  // namespace

map::Map parse_movingai_map(std::string_view text, const std::string& source_name,
                            double default_max_speed) {
  auto fail = [&source_name](int line, const std::string& what) -> MapError {
    if (line > 0) return MapError(source_name, fmt::format("line {}: {}", line, what));
    return MapError(source_name, what);
  };
  if (!(default_max_speed > 0.0) || !std::isfinite(default_max_speed)) {
    throw ConfigError(fmt::format(
        "default max speed must be a positive, finite speed in m/s, got {}", default_max_speed));
  }
  const std::vector<TextLine> lines = split_lines(text);

  // Header: "type octile", "height H", "width W" in any order, then "map".
  std::optional<int> height, width;
  bool typed = false;
  std::size_t i = 0;
  for (;; ++i) {
    if (i == lines.size()) throw fail(0, "no 'map' line: not a MovingAI grid file");
    const std::string_view line = trim(lines[i].text);
    const int number = lines[i].number;
    if (line.empty()) continue;
    const std::size_t space = line.find_first_of(" \t");
    const std::string_view key = line.substr(0, space);
    const std::string_view value =
        space == std::string_view::npos ? std::string_view{} : trim(line.substr(space));
    if (key == "map" && value.empty()) break;
    if (key == "type") {
      if (value != "octile") {
        throw fail(number, fmt::format("unsupported grid type {} (expected 'octile')",
                                       text::quoted(value)));
      }
      typed = true;
    } else if (key == "height" || key == "width") {
      int v = 0;
      const auto [ptr, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
      if (value.empty() || ec != std::errc() || ptr != value.data() + value.size() || v <= 0 ||
          v > kMaxSide) {
        throw fail(number, fmt::format("{} must be a whole number from 1 to {}, got {}", key,
                                       kMaxSide, text::quoted(value)));
      }
      (key == "height" ? height : width) = v;
    } else {
      throw fail(number, fmt::format("unexpected header line {} (expected 'type octile', "
                                     "'height H', 'width W', then 'map')",
                                     text::quoted(line)));
    }
  }
  const int map_line = lines[i].number;
  if (!typed) throw fail(map_line, "missing 'type octile' before 'map'");
  if (!height) throw fail(map_line, "missing 'height' before 'map'");
  if (!width) throw fail(map_line, "missing 'width' before 'map'");
  const int h = *height;
  const int w = *width;
  if (static_cast<std::size_t>(h) * static_cast<std::size_t>(w) > map::kMaxGridCells) {
    throw fail(map_line, fmt::format("a {} x {} grid is too large: at most {} cells (1024 x 1024)",
                                     w, h, map::kMaxGridCells));
  }

  // Rows. Blank lines after the last row are tolerated; nothing else is.
  std::vector<std::string_view> rows;
  rows.reserve(static_cast<std::size_t>(h));
  for (++i; i < lines.size(); ++i) {
    const std::string_view row = lines[i].text;
    const int number = lines[i].number;
    if (static_cast<int>(rows.size()) == h) {
      if (!trim(row).empty()) {
        throw fail(number, fmt::format("more rows than the header's height {}", h));
      }
      continue;
    }
    if (static_cast<int>(row.size()) != w) {
      throw fail(number,
                 fmt::format("row {} has {} cells, expected width {}", rows.size(), row.size(), w));
    }
    for (int c = 0; c < w; ++c) {
      const char cell = row[static_cast<std::size_t>(c)];
      if (!is_free(cell) && !is_blocked(cell)) {
        throw fail(number, fmt::format("row {}, column {}: unknown cell character {}", rows.size(),
                                       c, text::quoted(std::string_view(&cell, 1))));
      }
    }
    rows.push_back(row);
  }
  if (static_cast<int>(rows.size()) != h) {
    throw fail(0,
               fmt::format("the header's height is {} but the grid has {} rows", h, rows.size()));
  }

  map::MapBuilder builder(source_name);
  builder.set_name(text::to_valid_utf8(std::filesystem::path(source_name).stem().string()));
  builder.set_default_max_speed(default_max_speed);
  auto name = [](int c, int r) { return fmt::format("{}-{}", c, r); };
  auto free = [&rows](int c, int r) {
    return is_free(rows[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)]);
  };
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      if (free(c, r)) builder.add_node(name(c, r), c, -r);
    }
  }
  if (builder.node_count() == 0) throw fail(0, "the grid has no free cell");
  map::EdgeSpec spec;
  spec.length = 1.0;
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      if (!free(c, r)) continue;
      if (c + 1 < w && free(c + 1, r)) builder.add_two_way_edge(name(c, r), name(c + 1, r), spec);
      if (r + 1 < h && free(c, r + 1)) builder.add_two_way_edge(name(c, r), name(c, r + 1), spec);
    }
  }
  return std::move(builder).build();
}

map::Map read_movingai_map(const std::filesystem::path& file, double default_max_speed) {
  const std::string text = detail::read_text_file(file);
  return parse_movingai_map(text, file.string(), default_max_speed);
}

}  // namespace mrpp::io
