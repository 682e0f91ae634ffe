#pragma once
// Reading and writing LCAS topological_navigation maps (tmap2, YAML). See docs/map-format.md for
// the fields used, their defaults and the error messages.

#include <filesystem>
#include <iosfwd>
#include <string>
#include <string_view>

#include "mrpp/map/map.hpp"

namespace mrpp::io {

struct Tmap2Options {
  /// Speed limit (m/s) for edges that give neither `properties.max_speed` nor a `config`
  /// `top_vel`. Must be positive and finite.
  double default_max_speed = 1.0;
  /// Read block-style YAML (as written by PyYAML, the LCAS tools and write_tmap2) with the
  /// built-in fast reader, falling back to yaml-cpp for anything else. false always uses yaml-cpp:
  /// the same result, several times slower; meant for cross-checks.
  bool fast_reader = true;
};

/// Reads a tmap2 file. Throws MapError naming the file (and the line, node or edge at fault) if
/// it cannot be read, is not valid YAML, or does not describe a valid map.
map::Map read_tmap2(const std::filesystem::path& file, const Tmap2Options& options = {});

/// Parses tmap2 YAML text; `source_name` (usually the file path) starts every error message.
map::Map parse_tmap2(std::string_view yaml_text, const std::string& source_name,
                     const Tmap2Options& options = {});

/// Writes `m` as a tmap2 that the LCAS tools open and that read_tmap2 reads back to the same map
/// (names, poses, edge lengths, speeds, widths, actions, restrictions, tags). Doubles are written
/// exactly (shortest round-trip form). Throws MapError if the stream fails.
void write_tmap2(const map::Map& m, std::ostream& out);

/// Writes `m` to `file` through a temporary file in the same folder that is then renamed over
/// `file`, so a reader never sees partial output. Throws MapError naming the file on failure.
void write_tmap2(const map::Map& m, const std::filesystem::path& file);

}  // namespace mrpp::io
