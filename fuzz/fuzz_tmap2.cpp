// libFuzzer harness: the tmap2 loader (text -> map), with the fast YAML reader and with yaml-cpp.
// Any exception but mrpp::Error is a crash, and so is a map the two readers both accept but
// read differently. Run by scripts/fuzz.sh.

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string_view>

#include "mrpp/core/error.hpp"
#include "mrpp/io/tmap2.hpp"

namespace {

std::optional<mrpp::map::Map> load(std::string_view text, bool fast) {
  mrpp::io::Tmap2Options options;
  options.fast_reader = fast;
  try {
    return mrpp::io::parse_tmap2(text, "fuzz.tmap2", options);
  } catch (const mrpp::Error&) {
    return std::nullopt;
  }
}

[[noreturn]] void disagree(const char* what) {
  std::fprintf(stderr, "the fast reader and yaml-cpp read this map differently: %s\n", what);
  std::abort();
}

bool same(double a, double b) {
  return a == b || (std::isnan(a) && std::isnan(b));
}

void compare(const mrpp::map::Map& a, const mrpp::map::Map& b) {
  if (a.name() != b.name()) disagree("map name");
  if (a.node_count() != b.node_count() || a.edge_count() != b.edge_count()) disagree("size");
  for (mrpp::NodeId n = 0; n < a.node_count(); ++n) {
    const auto &x = a.node(n), &y = b.node(n);
    if (x.name != y.name || !same(x.x, y.x) || !same(x.y, y.y) || x.tags != y.tags)
      disagree("node");
  }
  for (mrpp::EdgeId e = 0; e < a.edge_count(); ++e) {
    const auto &x = a.edge(e), &y = b.edge(e);
    if (x.from != y.from || x.to != y.to || !same(x.length, y.length) ||
        !same(x.max_speed, y.max_speed) || !same(x.envelope_width, y.envelope_width) ||
        x.action != y.action || x.restriction != y.restriction) {
      disagree("edge");
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto fast = load(text, true);
  if (!fast) return 0;  // the fast reader fell back to yaml-cpp or refused: nothing to compare
  const auto reference = load(text, false);
  if (reference) compare(*fast, *reference);
  return 0;
}
