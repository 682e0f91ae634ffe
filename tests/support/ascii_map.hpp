#pragma once
// Tiny test maps drawn in ASCII, built with map::MapBuilder.
//
//   a1---a2        nodes: maximal runs of letters, digits and '_'; a node stands at the column of
//   |     |        its first character (x = column * metres_per_column) and its line
//   b1---b2-->c1   (y = -line * metres_per_line).
//                  '-' runs join the nodes left and right of them both ways; a run ending in '>'
//                  (or starting with '<') is one way. '|' runs join the nodes above and below them
//                  (a '|' may stand under any character of a node's name) both ways.
//
// Edge lengths are the straight-line distances between the nodes (the MapBuilder default) and
// max_speed is 1 m/s unless `specs` says otherwise for an unordered pair {"a1", "a2"}.

#include <algorithm>
#include <cctype>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "mrpp/map/map.hpp"

namespace mrpp::test {

struct AsciiMapOptions {
  double metres_per_column = 1.0;
  double metres_per_line = 2.0;
  double default_max_speed = 1.0;
  /// Attributes per unordered node pair (both directions); keys are {a, b} with a < b.
  std::map<std::pair<std::string, std::string>, map::EdgeSpec> specs;
};

/// Key for AsciiMapOptions::specs.
inline std::pair<std::string, std::string> pair_key(const std::string& a, const std::string& b) {
  return a < b ? std::make_pair(a, b) : std::make_pair(b, a);
}

inline map::Map ascii_map(const std::string& name, const std::string& picture,
                          const AsciiMapOptions& options = {}) {
  std::vector<std::string> lines;
  {
    std::istringstream in(picture);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
  }
  auto is_name = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
  auto at = [&](std::size_t line, std::size_t col) -> char {
    if (line >= lines.size() || col >= lines[line].size()) return ' ';
    return lines[line][col];
  };
  // The node covering (line, col), if any.
  auto node_at = [&](std::size_t line, std::size_t col) -> std::string {
    if (!is_name(at(line, col))) return {};
    std::size_t b = col, e = col;
    while (b > 0 && is_name(at(line, b - 1))) --b;
    while (is_name(at(line, e + 1))) ++e;
    return lines[line].substr(b, e - b + 1);
  };

  map::MapBuilder builder("ascii map " + name);
  builder.set_name(name);
  builder.set_default_max_speed(options.default_max_speed);
  std::vector<std::pair<std::string, std::string>> edges;  // directed
  for (std::size_t li = 0; li < lines.size(); ++li) {
    const std::string& l = lines[li];
    for (std::size_t c = 0; c < l.size(); ++c) {
      if (is_name(l[c]) && (c == 0 || !is_name(l[c - 1]))) {
        builder.add_node(node_at(li, c), static_cast<double>(c) * options.metres_per_column,
                         -static_cast<double>(li) * options.metres_per_line);
      }
      // Horizontal runs: start at a connector right after a node.
      if ((l[c] == '-' || l[c] == '<') && c > 0 && is_name(l[c - 1])) {
        const std::string left = node_at(li, c - 1);
        std::size_t e = c;
        while (e < l.size() && (l[e] == '-' || l[e] == '<' || l[e] == '>')) ++e;
        const std::string right = node_at(li, e);
        if (right.empty()) throw std::invalid_argument("ascii map " + name + ": dangling '-' run");
        const bool to_right = l[e - 1] != '<' && l[c] != '<';
        const bool to_left = l[e - 1] != '>';
        if (to_right) edges.emplace_back(left, right);
        if (to_left) edges.emplace_back(right, left);
      }
      // Vertical runs: start at a '|' right under a node.
      if (l[c] == '|' && li > 0 && is_name(at(li - 1, c))) {
        const std::string top = node_at(li - 1, c);
        std::size_t e = li;
        while (at(e, c) == '|') ++e;
        const std::string bottom = node_at(e, c);
        if (bottom.empty()) throw std::invalid_argument("ascii map " + name + ": dangling '|' run");
        edges.emplace_back(top, bottom);
        edges.emplace_back(bottom, top);
      }
    }
  }
  for (const auto& [a, b] : edges) {
    auto it = options.specs.find(pair_key(a, b));
    builder.add_edge(a, b, it == options.specs.end() ? map::EdgeSpec{} : it->second);
  }
  return std::move(builder).build();
}

}  // namespace mrpp::test
