#pragma once
// The one way every command turns a --map option into a Map: a file, or the embedded default.

#include <memory>
#include <string>

#include "mrpp/io/map_file.hpp"
#include "mrpp/map/default_map.hpp"

namespace mrpp::cli {

/// The map in `path`, or the embedded default map when `path` is empty.
inline std::shared_ptr<const map::Map> load_map(const std::string& path) {
  if (path.empty()) return map::default_map();
  return std::make_shared<const map::Map>(io::read_map(path));
}

}  // namespace mrpp::cli
