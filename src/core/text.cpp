#include "mrpp/core/text.hpp"

#include <fmt/format.h>

namespace mrpp::text {

namespace {

/// Length of the valid UTF-8 sequence that starts at s[i], or 0 if none does.
std::size_t utf8_length(std::string_view s, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = byte(i);
  if (c < 0x80) return 1;
  std::size_t n = 0;
  unsigned char lo = 0x80, hi = 0xBF;  // allowed range of the second byte
  if (c >= 0xC2 && c <= 0xDF) {
    n = 2;
  } else if (c >= 0xE0 && c <= 0xEF) {
    n = 3;
    if (c == 0xE0) lo = 0xA0;  // overlong
    if (c == 0xED) hi = 0x9F;  // surrogates
  } else if (c >= 0xF0 && c <= 0xF4) {
    n = 4;
    if (c == 0xF0) lo = 0x90;  // overlong
    if (c == 0xF4) hi = 0x8F;  // past U+10FFFF
  } else {
    return 0;
  }
  if (i + n > s.size()) return 0;
  if (byte(i + 1) < lo || byte(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k) {
    if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
  }
  return n;
}

/// Where an escaped text goes: quoted()/one_line() messages, JSON or YAML double-quoted strings.
enum class Dialect { kMessage, kJson, kYaml };

/// The escape of a control byte (or, in messages, DEL or a byte that is not UTF-8): newline and tab
/// by name, return too except in YAML (map files have always spelt it \x0D), any other by its
/// code: \x1b in messages, \u001b in JSON, \x1B in YAML.
void append_control_escape(std::string& out, unsigned char u, Dialect d) {
  if (u == '\n') {
    out += "\\n";
  } else if (u == '\t') {
    out += "\\t";
  } else if (u == '\r' && d != Dialect::kYaml) {
    out += "\\r";
  } else if (d == Dialect::kJson) {
    out += fmt::format("\\u{:04x}", u);
  } else {
    out += d == Dialect::kYaml ? fmt::format("\\x{:02X}", u) : fmt::format("\\x{:02x}", u);
  }
}

/// `s` between double quotes, with quotes, backslashes and control characters (in YAML also DEL)
/// escaped; other bytes as they are.
std::string double_quoted(std::string_view s, Dialect d) {
  std::string out;
  out.reserve(s.size() + 2);
  out += '"';
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u < 0x20 || (d == Dialect::kYaml && u == 0x7F)) {
      append_control_escape(out, u, d);
    } else {
      out += c;
    }
  }
  out += '"';
  return out;
}

void append_escaped(std::string& out, std::string_view s, std::size_t max, bool quote) {
  std::size_t i = 0;
  while (i < s.size() && i < max) {
    const char c = s[i];
    const auto u = static_cast<unsigned char>(c);
    const std::size_t n = utf8_length(s, i);
    if (n > 1) {
      if (i + n > max) break;  // never cut a character in two
      out.append(s.substr(i, n));
      i += n;
      continue;
    }
    ++i;
    if (n == 0 || u < 0x20 || u == 0x7F) {
      append_control_escape(out, u, Dialect::kMessage);
    } else if (quote && (c == '\'' || c == '\\')) {
      out += '\\';
      out += c;
    } else {
      out += c;
    }
  }
  if (i < s.size()) out += "...";
}

}  // namespace

std::string quoted(std::string_view s, std::size_t max) {
  std::string out = "'";
  append_escaped(out, s, max, true);
  out += '\'';
  return out;
}

std::string one_line(std::string_view s, std::size_t max) {
  std::string out;
  append_escaped(out, s, max, false);
  return out;
}

std::string json_string(std::string_view s) {
  return double_quoted(s, Dialect::kJson);
}

std::string yaml_double_quoted(std::string_view s) {
  return double_quoted(s, Dialect::kYaml);
}

std::optional<std::size_t> invalid_utf8_at(std::string_view s) {
  for (std::size_t i = 0; i < s.size();) {
    const std::size_t n = utf8_length(s, i);
    if (n == 0) return i;
    i += n;
  }
  return std::nullopt;
}

std::string to_valid_utf8(std::string_view s) {
  if (is_valid_utf8(s)) return std::string(s);
  std::string out;
  for (std::size_t i = 0; i < s.size();) {
    const std::size_t n = utf8_length(s, i);
    if (n == 0) {
      out += "\xEF\xBF\xBD";
      ++i;
    } else {
      out.append(s.substr(i, n));
      i += n;
    }
  }
  return out;
}

std::optional<TextFault> find_text_fault(std::string_view s) {
  int line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < s.size();) {
    const auto u = static_cast<unsigned char>(s[i]);
    if (u >= 0x20 && u < 0x7F) {  // the common case: printable ASCII
      ++i;
      continue;
    }
    std::string what;
    if (u == 0) {
      what = "a NUL byte";
    } else if ((u < 0x20 && u != '\t' && u != '\n' && u != '\r') || u == 0x7F) {
      what = fmt::format("control character \\x{:02x}", u);
    } else if (utf8_length(s, i) == 0) {
      what = fmt::format("invalid UTF-8 (byte \\x{:02x})", u);
    }
    if (!what.empty()) {
      return TextFault{line, static_cast<int>(i - line_start) + 1, std::move(what)};
    }
    if (u == '\n') {
      ++line;
      line_start = i + 1;
    }
    i += utf8_length(s, i);
  }
  return std::nullopt;
}

}  // namespace mrpp::text
