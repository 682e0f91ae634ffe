#pragma once
// What the replay tests share.

#include <string>

#include "mrpp/core/error.hpp"
#include "mrpp/viewer/replay.hpp"

namespace mrpp::test {

/// The message of the mrpp::Error that rendering `trace` throws ("" if none).
inline std::string replay_error(const std::string& trace) {
  try {
    viewer::render_replay_html(trace, "run.jsonl");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace mrpp::test
