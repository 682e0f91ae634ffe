#pragma once
// Lists of whole numbers as people type them on a command line ("5-10", "1,3,5", "5-8,12"):
// for the CLI's --robots and --seeds and the Python module's arguments, with the same messages.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace mrpp::text {

/// Lists are at most this long (parse_number_list).
inline constexpr std::size_t kMaxListedNumbers = 100'000;

/// Parses "5-10", "5,7,9" or "3" (inclusive ranges, comma lists, mixed) into numbers from `min`
/// to `max`; throws ConfigError naming `what` on anything else, on a number out of that range
/// and on more than kMaxListedNumbers numbers.
std::vector<std::int64_t> parse_number_list(
    const std::string& text, const std::string& what,
    std::int64_t min = std::numeric_limits<std::int64_t>::min(),
    std::int64_t max = std::numeric_limits<std::int64_t>::max());

}  // namespace mrpp::text
