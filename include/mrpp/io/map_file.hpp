#pragma once
// One entry point for every map file format the tool reads.

#include <filesystem>

#include "mrpp/io/tmap2.hpp"
#include "mrpp/map/map.hpp"

namespace mrpp::io {

/// Reads a map file, choosing the format from the extension (case-insensitive): ".tmap2", ".yaml"
/// and ".yml" are LCAS tmap2, ".map" is a MovingAI grid (which uses only
/// `options.default_max_speed`). Throws MapError naming the file: "unknown map format" for any
/// other extension, or the reader's error.
map::Map read_map(const std::filesystem::path& file, const Tmap2Options& options = {});

}  // namespace mrpp::io
