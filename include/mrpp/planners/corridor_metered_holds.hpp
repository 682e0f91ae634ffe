#pragma once
// Short holds at side nodes on metered maps (beyond the paper; docs/planners.md, "Corridor
// Planner", admission). On farms of dead-end rows off a single-track headland (the maps the
// admission meters), deferral's stall detection sends admitted robots aside into the mouths of
// other rows, where each holds its side node until the robots it made way for have moved, or
// hold_max_s passes; held there, it blocks the next robot into that row, which stalls in turn.
// A shorter hold breaks that cascade sooner. Elsewhere the hold is deferral's (measured: a short
// hold lost throughput on riseholme, which is not metered).

namespace mrpp::planners {

/// Deferral's hold_max_s for the Corridor Planner: `metered_s` on a metered map when it is
/// positive, else `configured`.
double metered_hold_max_s(bool metered, double configured, double metered_s);

}  // namespace mrpp::planners
