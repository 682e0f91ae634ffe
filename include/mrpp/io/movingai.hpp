#pragma once
// Reading MovingAI benchmark grids (the octile ".map" format of Sturtevant's benchmarks, as used
// by the MAPF benchmark of Stern et al. 2019) as topological maps.

#include <filesystem>
#include <string>
#include <string_view>

#include "mrpp/map/map.hpp"

namespace mrpp::io {

/// Reads a MovingAI grid file. Each free cell ('.', 'G' or 'S') becomes a node named
/// "<column>-<row>" at x = column, y = -row (metres, so the picture stays upright); free
/// 4-neighbours are joined by two-way edges of length 1 m with speed limit `default_max_speed`
/// (m/s). Blocked cells are '@', 'O', 'T' and 'W'. Throws MapError naming the file (and the line)
/// for a missing file, a bad header, a row of the wrong length, an unknown cell character or a
/// grid without a free cell.
map::Map read_movingai_map(const std::filesystem::path& file, double default_max_speed = 1.0);

/// Parses MovingAI grid text; `source_name` starts every error message and its stem names the map.
map::Map parse_movingai_map(std::string_view text, const std::string& source_name,
                            double default_max_speed = 1.0);

}  // namespace mrpp::io
