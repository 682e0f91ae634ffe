#pragma once
// Option checks with short messages (CLI11's own number checks print the whole double range).

#include <CLI/CLI.hpp>
#include <cmath>
#include <string>

namespace mrpp::cli {

namespace detail {
inline CLI::Validator number_check(bool allow_zero, const char* name) {
  return CLI::Validator(
      [allow_zero](std::string& text) -> std::string {
        const std::string want = allow_zero ? "a number >= 0" : "a number > 0";
        try {
          std::size_t used = 0;
          const double v = std::stod(text, &used);
          if (used != text.size() || !std::isfinite(v) || v < 0.0 || (!allow_zero && v == 0.0))
            return "must be " + want + ", got '" + text + "'";
        } catch (const std::exception&) {
          return "must be " + want + ", got '" + text + "'";
        }
        return {};
      },
      allow_zero ? "NUMBER>=0" : "NUMBER>0", name);
}
}  // namespace detail

inline const CLI::Validator& positive_number() {
  static const CLI::Validator v = detail::number_check(false, "positive");
  return v;
}
inline const CLI::Validator& non_negative_number() {
  static const CLI::Validator v = detail::number_check(true, "non-negative");
  return v;
}

}  // namespace mrpp::cli
