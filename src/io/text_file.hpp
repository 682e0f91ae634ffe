#pragma once
// Whole-file reads for the map readers, with MapError messages that name the file.

#include <filesystem>
#include <string>

namespace mrpp::io::detail {

/// The bytes of `file`. Throws MapError naming the file if it is missing, a directory, or
/// unreadable.
std::string read_text_file(const std::filesystem::path& file);

}  // namespace mrpp::io::detail
