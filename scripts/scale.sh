#!/usr/bin/env bash
# The scale ladder through the CLI: one simulation (Fragment Planner space-time, seed 1) per rung,
# printing simulated seconds per wall second (above 1: faster than real time).
#
# Usage: scripts/scale.sh [MRPP_BINARY] [SIM_SECONDS]
#   SIM_SECONDS (default 3600) is the simulated time of every rung; give less for a quick look
#   (the 1,000-robot rung costs far more than real time without incremental replanning).
# Farms are generated into out/scale/ once.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
mrpp=${1:-$root/build/mrpp}
duration=${2:-3600}
dir=$root/out/scale
mkdir -p "$dir"

gen() {  # name, then generator flags
  local out="$dir/$1.tmap2"
  shift
  [ -f "$out" ] || "$mrpp" map generate polytunnel "$@" -o "$out" >/dev/null
  echo "$out"
}
farm_400=$(gen farm_400)
farm_10k=$(gen farm_10k --name farm_10k --tunnels 10 --rows-per-tunnel 20 --nodes-per-row 46 --row-length 460)
farm_50k=$(gen farm_50k --name farm_50k --tunnels 50 --rows-per-tunnel 20 --nodes-per-row 46 --row-length 460)

printf '%-10s %7s %9s %10s %12s\n' farm robots sim_s wall_s sim_s/wall_s
for rung in "farm_400 10" "farm_10k 200" "farm_50k 1000"; do
  read -r name robots <<<"$rung"
  map=${!name}
  t0=$(date +%s.%N)
  "$mrpp" simulate --map "$map" --robots "$robots" --seed 1 --duration "$duration" \
    --metrics-json "$dir/$name.metrics.json" >/dev/null
  t1=$(date +%s.%N)
  awk -v n="$name" -v r="$robots" -v d="$duration" -v a="$t0" -v b="$t1" \
    'BEGIN { w = b - a; printf "%-10s %7d %9g %10.1f %12.2f\n", n, r, d, w, d / w }'
done
