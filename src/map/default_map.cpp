#include "mrpp/map/default_map.hpp"

namespace mrpp::map {

PolytunnelParams default_polytunnel_params() {
  return PolytunnelParams{};
}

std::shared_ptr<const Map> default_map() {
  // A function-local static is initialised once, thread-safely, on first use (C++11 and later).
  static const auto map =
      std::make_shared<const Map>(generate_polytunnel(default_polytunnel_params()));
  return map;
}

}  // namespace mrpp::map
