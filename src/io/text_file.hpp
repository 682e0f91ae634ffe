#pragma once
// Whole-file reads for the map readers, with MapError messages that name the file.

#include <filesystem>
#include <string>
#include <string_view>

namespace mrpp::io::detail {

/// The bytes of `file` (files::read_file). Throws MapError naming the file if it is missing, a
/// directory, or unreadable.
std::string read_text_file(const std::filesystem::path& file);

/// Throws MapError "<source>: line L, column C: <what>" if `text` holds a NUL byte, a control
/// character YAML does not allow, or bytes that are not UTF-8: the fast reader and yaml-cpp
/// would not agree on such text, and names holding it would make traces no JSON reader takes.
void check_text(std::string_view text, const std::string& source);

}  // namespace mrpp::io::detail
