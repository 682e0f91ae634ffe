#include "mrpp/core/number_list.hpp"

#include <fmt/format.h>

#include <charconv>
#include <string_view>

#include "mrpp/core/error.hpp"
#include "mrpp/core/text.hpp"

namespace mrpp::text {

std::vector<std::int64_t> parse_number_list(const std::string& text, const std::string& what,
                                            std::int64_t min, std::int64_t max) {
  std::vector<std::int64_t> out;
  auto bad = [&] {
    throw ConfigError(
        fmt::format("{} {}: expected numbers like 5-10 or 1,3,5", what, text::quoted(text)));
  };
  auto number = [&](std::string_view s) {
    std::int64_t v = 0;
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || ec == std::errc::invalid_argument || p != s.data() + s.size()) bad();
    if (ec == std::errc::result_out_of_range || v < min || v > max) {
      throw ConfigError(fmt::format("{} {}: {} is out of range (from {} to {})", what,
                                    text::quoted(text), text::quoted(s), min, max));
    }
    return v;
  };
  std::string_view rest(text);
  if (rest.empty()) bad();
  while (!rest.empty()) {
    const std::size_t comma = rest.find(',');
    std::string_view item = rest.substr(0, comma);
    rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
    if (comma != std::string_view::npos && rest.empty()) bad();  // "1,2,"
    const std::size_t dash = item.find('-', 1);
    if (dash == std::string_view::npos) {
      out.push_back(number(item));
    } else {
      const std::int64_t a = number(item.substr(0, dash)), b = number(item.substr(dash + 1));
      if (b < a) bad();
      // Unsigned: b - a may not fit in a signed 64-bit number.
      const auto count = static_cast<std::uint64_t>(b) - static_cast<std::uint64_t>(a) + 1;
      if (count > kMaxListedNumbers) {
        throw ConfigError(fmt::format("{} {}: more than {} numbers", what, text::quoted(text),
                                      kMaxListedNumbers));
      }
      for (std::uint64_t k = 0; k < count; ++k) out.push_back(a + static_cast<std::int64_t>(k));
    }
    if (out.size() > kMaxListedNumbers) {
      throw ConfigError(
          fmt::format("{} {}: more than {} numbers", what, text::quoted(text), kMaxListedNumbers));
    }
  }
  return out;
}

}  // namespace mrpp::text
