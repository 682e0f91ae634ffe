#!/usr/bin/env bash
# The family of farms that planners and defaults are judged over, so that nothing is tuned to one
# map: the maps the project ships plus generated polytunnels of every kind the generator makes
# (dead-end and open rows, one or two headland lanes, 2-8 tunnels, short and long rows, a long
# single-track road). Generates the farms into DIR (default out/farms) and prints one map path a
# line: the embedded default farm (written out as default.tmap2: the generator's defaults are that
# map), then the real maps, then the generated ones.
#
# Usage: scripts/farm_family.sh [DIR] [MRPP_BINARY]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
dir=${1:-$root/out/farms}
mrpp=${2:-$root/build/mrpp}
mkdir -p "$dir"

# name, then generator flags. Keep names stable: experiments and docs refer to them.
family=(
  "deadend-1lane-4x4-long   --row-ends dead-end --headland-lanes 1 --tunnels 4 --rows-per-tunnel 4 --nodes-per-row 46 --row-length 124"
  "deadend-1lane-2x6-long   --row-ends dead-end --headland-lanes 1 --tunnels 2 --rows-per-tunnel 6 --nodes-per-row 40 --row-length 100"
  "deadend-1lane-8x4-short  --row-ends dead-end --headland-lanes 1 --tunnels 8 --rows-per-tunnel 4 --nodes-per-row 12 --row-length 30"
  "deadend-2lane-4x6        --row-ends dead-end --headland-lanes 2 --tunnels 4 --rows-per-tunnel 6"
  "deadend-1lane-6x3-road   --row-ends dead-end --headland-lanes 1 --tunnels 6 --rows-per-tunnel 3 --nodes-per-row 20 --row-length 60 --road-nodes 29 --road-length 270"
  "open-1lane-4x6           --row-ends open --headland-lanes 1 --tunnels 4 --rows-per-tunnel 6"
  "open-1lane-8x3-short     --row-ends open --headland-lanes 1 --tunnels 8 --rows-per-tunnel 3 --nodes-per-row 10 --row-length 25"
  "open-2lane-2x8-long      --row-ends open --headland-lanes 2 --tunnels 2 --rows-per-tunnel 8 --nodes-per-row 30 --row-length 120"
)

[ -f "$dir/default.tmap2" ] || "$mrpp" map generate polytunnel -o "$dir/default.tmap2" >/dev/null
echo "$dir/default.tmap2"
for m in clockhouse_transportation_rowtagged.tmap2 riseholme.tmap2; do echo "$root/data/maps/$m"; done
for entry in "${family[@]}"; do
  read -r name flags <<<"$entry"
  out="$dir/$name.tmap2"
  # shellcheck disable=SC2086  # flags are words on purpose
  [ -f "$out" ] || "$mrpp" map generate polytunnel --name "$name" $flags -o "$out" >/dev/null
  echo "$out"
done
