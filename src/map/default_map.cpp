#include "mrpp/map/default_map.hpp"

namespace mrpp::map {

PolytunnelParams default_polytunnel_params() {
  return PolytunnelParams{};
}

const Map& default_map() {
  // A function-local static is initialised once, thread-safely, on first use (C++11 and later).
  static const Map map = generate_polytunnel(default_polytunnel_params());
  return map;
}

}  // namespace mrpp::map
