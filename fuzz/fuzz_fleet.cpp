// libFuzzer harness: the fleet file loader (YAML or JSON). Any exception but mrpp::Error is a
// crash. Run by scripts/fuzz.sh.

#include <cstdint>
#include <string>

#include "mrpp/core/error.hpp"
#include "mrpp/sim/fleet.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)mrpp::sim::parse_fleet(std::string(reinterpret_cast<const char*>(data), size),
                                 "fuzz.yaml");
  } catch (const mrpp::Error&) {
  }
  return 0;
}
