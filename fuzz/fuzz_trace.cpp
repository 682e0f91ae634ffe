// libFuzzer harness: the trace reader of `mrpp view` (checking a trace and embedding it in the
// replay page). Any exception but mrpp::Error is a crash, and so is a page whose embedded data
// holds a '<' (it could end the <script> element that holds it). Run by scripts/fuzz.sh.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "mrpp/core/error.hpp"
#include "mrpp/viewer/replay.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::string page;
  try {
    page = mrpp::viewer::render_replay_html(text, "fuzz.jsonl");
  } catch (const mrpp::Error&) {
    return 0;
  }
  // The page ends exactly its own two scripts, and no '<' is between the data's tags.
  auto count = [&](std::string_view what) {
    std::size_t n = 0;
    for (auto at = page.find(what); at != std::string::npos; at = page.find(what, at + 1)) ++n;
    return n;
  };
  const std::string open = R"(<script id="trace" type="application/x-ndjson">)";
  const auto start = page.find(open) + open.size();
  const auto end = page.find("</script>", start);
  if (count("</script>") != 2 || end == std::string::npos ||
      page.substr(start, end - start).find('<') != std::string::npos) {
    std::fprintf(stderr, "trace data escaped its <script> element\n");
    std::abort();
  }
  return 0;
}
