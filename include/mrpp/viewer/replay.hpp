#pragma once
// The replay viewer: turns a simulation trace (`mrpp-trace/1`, see
// docs/trace-format.md) into one self-contained HTML page that draws the map and plays the run
// back in a browser. The page needs no network and no build step; see docs/viewer.md.

#include <filesystem>
#include <string>
#include <string_view>

namespace mrpp::viewer {

/// The trace format this viewer reads (the header's `format` field).
inline constexpr std::string_view kTraceFormat = "mrpp-trace/1";

/// Validates a trace and returns the replay page with the trace embedded in it.
///
/// The trace must be JSON Lines: the first line a header object with `"format":"mrpp-trace/1"`
/// and a map (`map.nodes` with names and positions, `map.edges` between known nodes) and
/// `robots` starting on known nodes; every other line a JSON object with a string `type`, times
/// `t` that never decrease, and the robots and nodes that the viewer draws (`depart`, `arrive`,
/// `task`, `complete`, `defer`, `collision`, `deadlock`) naming known ones. Lines of types it
/// does not know are kept and ignored by the page. A final newline is allowed, blank lines
/// elsewhere are not.
///
/// Throws mrpp::Error with a one-line message `source_name: line N: what is wrong`.
std::string render_replay_html(std::string_view trace_jsonl, const std::string& source_name);

/// Reads the trace file, renders it (render_replay_html) and writes the page to `out`: first to
/// a temporary file beside it, then renamed into place, so `out` is never left half written.
/// Throws mrpp::Error naming the file for a trace it cannot read or an output it cannot write.
void write_replay_html(const std::filesystem::path& trace, const std::filesystem::path& out);

}  // namespace mrpp::viewer
