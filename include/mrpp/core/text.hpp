#pragma once
// Text from files and the command line, made fit for one-line messages, and UTF-8 checks.
// Whatever a user's file holds (newlines, terminal escapes, a megabyte-long name, bytes that are
// not UTF-8) must never turn an error message into several lines, a recoloured terminal or a
// wall of text.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace mrpp::text {

/// `s` between single quotes, at most `max` bytes of it (then "..."), with control characters,
/// DEL and bytes that are not UTF-8 written as escapes (\n, \t, \x1b, \xff), and quotes and
/// backslashes escaped. The result is printable, one line, valid UTF-8.
std::string quoted(std::string_view s, std::size_t max = 60);

/// `s` with the same escapes as quoted() but no quotes, cut to `max` bytes: for a whole message.
std::string one_line(std::string_view s, std::size_t max = 1000);

/// `s` as a JSON string literal, quotes included: quotes, backslashes and control characters
/// escaped (\n, \u001b); other bytes as they are.
std::string json_string(std::string_view s);

/// `s` as a YAML double-quoted scalar: quotes, backslashes, control characters and DEL escaped
/// (\n, \t, \x1B); other bytes as they are.
std::string yaml_double_quoted(std::string_view s);

/// Offset of the first byte of `s` that does not start a valid UTF-8 sequence (overlong forms,
/// surrogates and code points past U+10FFFF are invalid), or nullopt if all of `s` is valid.
std::optional<std::size_t> invalid_utf8_at(std::string_view s);

inline bool is_valid_utf8(std::string_view s) {
  return !invalid_utf8_at(s).has_value();
}

/// `s` with every invalid UTF-8 byte replaced by U+FFFD; `s` itself when it is valid.
std::string to_valid_utf8(std::string_view s);

/// Where a text file stops being text: a NUL byte, a control character other than tab, line feed
/// and carriage return (YAML allows no others), DEL, or bytes that are not UTF-8.
struct TextFault {
  int line = 0;      ///< 1-based
  int column = 0;    ///< 1-based, in bytes
  std::string what;  ///< "a NUL byte", "control character \x1b", "invalid UTF-8 (byte \xff)"
};
std::optional<TextFault> find_text_fault(std::string_view s);

}  // namespace mrpp::text
