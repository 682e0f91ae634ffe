#include "mrpp/io/map_file.hpp"

#include <algorithm>
#include <cctype>
#include <string>

#include "mrpp/core/error.hpp"
#include "mrpp/io/movingai.hpp"

namespace mrpp::io {

map::Map read_map(const std::filesystem::path& file, const Tmap2Options& options) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".tmap2" || ext == ".yaml" || ext == ".yml") return read_tmap2(file, options);
  if (ext == ".map") return read_movingai_map(file, options.default_max_speed);
  const std::string got = ext.empty() ? "no file extension" : "'" + ext + "'";
  throw MapError(file.string(),
                 "unknown map format: " + got + " (expected .tmap2, .yaml, .yml or .map)");
}

}  // namespace mrpp::io
