#pragma once
// The embedded default map: a polytunnel farm modelled on the paper's (Section IV: four tunnels
// and the route to a packhouse on a strawberry farm in Kent; 414 nodes, 1050 directed edges,
// over 3.6 km of path). Ours has 414 nodes, 1056 directed edges and 3600.2 m of undirected path
// with 24 end-connected rows of 13 nodes (129 m) and a 5-node, 50 m road to the packhouse;
// docs/polytunnel.md gives every statistic and the trade-off behind them.

#include <memory>

#include "mrpp/map/map.hpp"
#include "mrpp/map/polytunnel.hpp"

namespace mrpp::map {

/// The parameters of the default map (PolytunnelParams{}, named "polytunnel_farm").
PolytunnelParams default_polytunnel_params();

/// The default map, generated on first use and shared read-only (thread-safe). Every call
/// returns the same map.
std::shared_ptr<const Map> default_map();

}  // namespace mrpp::map
