// libFuzzer harness: the MovingAI grid loader. Any exception but mrpp::Error is a crash.
// Run by scripts/fuzz.sh.

#include <cstdint>
#include <string_view>

#include "mrpp/core/error.hpp"
#include "mrpp/io/movingai.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)mrpp::io::parse_movingai_map(std::string_view(reinterpret_cast<const char*>(data), size),
                                       "fuzz.map");
  } catch (const mrpp::Error&) {
  }
  return 0;
}
