#pragma once
// Helpers shared by the map-file tests.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

#include "mrpp/core/error.hpp"
#include "mrpp/map/map.hpp"

namespace mrpp::io::test {

inline std::filesystem::path map_file(const std::string& name) {
  return std::filesystem::path(MRPP_DATA_DIR) / "maps" / name;
}

/// The message of the MapError that `f` throws; fails the test if it throws nothing or anything
/// else.
inline std::string map_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const MapError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected MapError, got another exception: " << e.what();
    return {};
  } catch (...) {
    ADD_FAILURE() << "expected MapError, got a non-standard exception";
    return {};
  }
  ADD_FAILURE() << "expected MapError, nothing was thrown";
  return {};
}

/// The message of the MapError that `f` throws, or "" if it throws nothing; fails the test on
/// any other exception.
inline std::string map_error_or_empty(const std::function<void()>& f) {
  try {
    f();
  } catch (const MapError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected MapError or success, got another exception: " << e.what();
    return "?";
  }
  return {};
}

/// For EXPECT_CONTAINS: whether `haystack` contains `needle`, showing both if not.
inline ::testing::AssertionResult contains(const char* haystack_expr, const char* needle_expr,
                                           const std::string& haystack, const std::string& needle) {
  if (haystack.find(needle) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << haystack_expr << " does not contain " << needle_expr
                                       << "\n  text:   " << haystack << "\n  wanted: " << needle;
}

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_PRED_FORMAT2(::mrpp::io::test::contains, haystack, needle)

/// 1-based line of the first occurrence of `needle` in `text` (0 if absent).
inline int line_of(std::string_view text, std::string_view needle) {
  const auto at = text.find(needle);
  if (at == std::string_view::npos) return 0;
  int line = 1;
  for (std::size_t i = 0; i < at; ++i) line += text[i] == '\n';
  return line;
}

/// "line N: " as the readers write it.
inline std::string at_line(std::string_view text, std::string_view needle) {
  return "line " + std::to_string(line_of(text, needle)) + ": ";
}

/// Same map, field by field; edges are matched by their end nodes' names, not by id.
inline void expect_same_map(const map::Map& a, const map::Map& b) {
  EXPECT_EQ(a.name(), b.name());
  ASSERT_EQ(a.node_count(), b.node_count());
  ASSERT_EQ(a.edge_count(), b.edge_count());
  for (NodeId i = 0; i < a.node_count(); ++i) {
    const map::Node& na = a.node(i);
    const auto j = b.find_node(na.name);
    ASSERT_TRUE(j.has_value()) << "node " << na.name << " missing";
    const map::Node& nb = b.node(*j);
    EXPECT_EQ(na.x, nb.x) << na.name;
    EXPECT_EQ(na.y, nb.y) << na.name;
    EXPECT_EQ(na.tags, nb.tags) << na.name;
  }
  for (const map::Edge& ea : a.edges()) {
    const std::string& from = a.node(ea.from).name;
    const std::string& to = a.node(ea.to).name;
    const auto eid = b.find_edge(b.node_id(from), b.node_id(to));
    ASSERT_TRUE(eid.has_value()) << "edge " << from << " -> " << to << " missing";
    const map::Edge& eb = b.edge(*eid);
    EXPECT_NEAR(ea.length, eb.length, 1e-9 * ea.length) << from << " -> " << to;
    EXPECT_EQ(ea.max_speed, eb.max_speed) << from << " -> " << to;
    EXPECT_EQ(ea.envelope_width, eb.envelope_width) << from << " -> " << to;
    EXPECT_EQ(ea.action, eb.action) << from << " -> " << to;
    EXPECT_EQ(ea.restriction, eb.restriction) << from << " -> " << to;
  }
}

}  // namespace mrpp::io::test
