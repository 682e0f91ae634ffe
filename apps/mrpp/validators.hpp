#pragma once
// Option checks with short messages (CLI11's own number checks print the whole double range, and
// its integer conversion lets 4294967301 through as 5 and -1 through as 18446744073709551615).
// Every number option has a sane range, stated in --help; anything else is refused with exit 2.

#include <CLI/CLI.hpp>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include <fmt/format.h>

#include "mrpp/core/text.hpp"

namespace mrpp::cli {

/// Fleets are at most this large (a map must also hold them: two nodes a robot).
inline constexpr std::int64_t kMaxRobots = 10'000;
/// Simulated seconds per run: at most a million (11.6 days).
inline constexpr double kMaxDuration = 1e6;
/// --replan-interval, seconds: planning more often than every 10 ms would flood the trace.
inline constexpr double kMinReplanInterval = 0.01;
inline constexpr double kMaxReplanInterval = 3600.0;

namespace detail {

inline std::string got(const std::string& text) {
  return text::quoted(text, 40);
}

inline CLI::Validator number_check(bool allow_zero, const char* name) {
  return CLI::Validator(
      [allow_zero](std::string& text) -> std::string {
        const std::string want = allow_zero ? "a number >= 0" : "a number > 0";
        try {
          std::size_t used = 0;
          const double v = std::stod(text, &used);
          if (used != text.size() || !std::isfinite(v) || v < 0.0 || (!allow_zero && v == 0.0))
            return "must be " + want + ", got " + got(text);
        } catch (const std::exception&) {
          return "must be " + want + ", got " + got(text);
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

/// A number in (lo, hi] (lo excluded when `lo_open`, else included).
inline CLI::Validator number_in(double lo, double hi, bool lo_open) {
  const std::string range =
      fmt::format("{} {} and at most {}", lo_open ? "above" : "at least", lo, hi);
  return CLI::Validator(
      [lo, hi, lo_open, range](std::string& text) -> std::string {
        double v = 0.0;
        const auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        const bool ok = !text.empty() && ec == std::errc() && p == text.data() + text.size() &&
                        std::isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi;
        return ok ? std::string() : "must be a number " + range + ", got " + detail::got(text);
      },
      fmt::format("NUMBER in {}{}, {}]", lo_open ? "(" : "[", lo, hi));
}

/// A whole number from lo to hi, written in decimal digits (a leading '-' only when lo < 0).
inline CLI::Validator whole_number(std::int64_t lo, std::int64_t hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        std::int64_t v = 0;
        const auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        const bool ok = !text.empty() && ec == std::errc() && p == text.data() + text.size() &&
                        v >= lo && v <= hi;
        return ok ? std::string()
                  : fmt::format("must be a whole number from {} to {}, got {}", lo, hi,
                                detail::got(text));
      },
      fmt::format("INT in [{}, {}]", lo, hi));
}

/// A seed: a whole number from 0 to 2^64 - 1.
inline const CLI::Validator& seed_number() {
  static const CLI::Validator v(
      [](std::string& text) -> std::string {
        std::uint64_t s = 0;
        const auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), s);
        const bool ok = !text.empty() && text[0] != '-' && text[0] != '+' && ec == std::errc() &&
                        p == text.data() + text.size();
        return ok ? std::string()
                  : fmt::format("must be a whole number from 0 to {}, got {}",
                                std::numeric_limits<std::uint64_t>::max(), detail::got(text));
      },
      "SEED in [0, 2^64-1]");
  return v;
}

// ---- options several commands share, with one range each ----------------------------------

/// --duration: simulated seconds, above 0 and at most kMaxDuration.
inline CLI::Option* add_duration_option(
    CLI::App* cmd, double& duration,
    const std::string& help = "simulated seconds (above 0, at most 1000000)") {
  return cmd->add_option("--duration", duration, help)
      ->capture_default_str()
      ->check(number_in(0.0, kMaxDuration, true));
}

/// --speed: a robot speed, m/s, above 0.
inline CLI::Option* add_speed_option(CLI::App* cmd, double& speed,
                                     const std::string& help = "robot speed, m/s") {
  return cmd->add_option("--speed", speed, help)->capture_default_str()->check(positive_number());
}

}  // namespace mrpp::cli
