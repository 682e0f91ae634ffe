#!/usr/bin/env bash
# The scale ladder through the CLI: one simulation (Fragment Planner space-time, seed 1) per rung,
# printing simulated seconds per wall second (above 1: faster than real time). The rungs are
# those of bench/bench_scale.cpp:
#
#   robots  farm       generated as                                   nodes
#       10  farm_400   the generator's defaults (the default map)       414
#      200  farm_10k   10 tunnels x 20 rows x 46 nodes, 460 m rows    10,006
#    1,000  farm_50k   50 tunnels x 20 rows x 46 nodes, 460 m rows    50,006
#
# Usage: scripts/scale.sh [MRPP_BINARY] [SIM_SECONDS]
#   SIM_SECONDS (default 3600: one simulated hour) is the simulated time of every rung; give less
#   for a quick look.
# Environment:
#   MRPP_SCALE_RUNGS  which rungs to run, by robot count: "all" (default), "small" (10 and 200:
#                     the 1,000-robot rung takes hours of wall time for an hour before incremental
#                     replanning is done), or a list such as "10,1000".
#   MRPP_SCALE_DIR    where farms and metrics go (default out/scale); farms are generated once
#                     and again whenever the binary is newer than them.
# The wall time of a rung includes loading its map. Exit status 2 on a bad argument.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
mrpp=${1:-$root/build/mrpp}
duration=${2:-3600}
dir=${MRPP_SCALE_DIR:-$root/out/scale}
rungs=${MRPP_SCALE_RUNGS:-all}

die() {
  echo "scale.sh: $*" >&2
  exit 2
}
[ -x "$mrpp" ] || die "no mrpp binary at '$mrpp' (build it, or give its path first)"
[[ $duration =~ ^[0-9]+([.][0-9]+)?$ ]] && awk -v d="$duration" 'BEGIN { exit !(d > 0) }' ||
  die "SIM_SECONDS must be a positive number of seconds, got '$duration'"
case $rungs in
  all) rungs="10 200 1000" ;;
  small) rungs="10 200" ;;
  *) rungs=${rungs//,/ } ;;
esac
for r in $rungs; do
  case $r in 10 | 200 | 1000) ;; *) die "MRPP_SCALE_RUNGS: no rung with $r robots (rungs: 10, 200, 1000; or all, small)" ;; esac
done
for r in 10 200 1000; do
  [[ " $rungs " == *" $r "* ]] ||
    echo "scale.sh: skipping the $r-robot rung (MRPP_SCALE_RUNGS=${MRPP_SCALE_RUNGS:-all})" >&2
done
mkdir -p "$dir"

gen() {  # file name, then generator flags
  local out="$dir/$1.tmap2"
  shift
  if [ ! -f "$out" ] || [ "$mrpp" -nt "$out" ]; then
    "$mrpp" map generate polytunnel "$@" -o "$out" >/dev/null
  fi
  echo "$out"
}
farm_of() {  # robots -> farm name
  case $1 in 10) echo farm_400 ;; 200) echo farm_10k ;; 1000) echo farm_50k ;; esac
}
farm_flags() {  # farm name -> generator flags (bench/mid_run_state.hpp, bench_farm)
  case $1 in
    farm_400) ;;
    *) echo "--name $1 --tunnels $2 --rows-per-tunnel 20 --nodes-per-row 46 --row-length 460" ;;
  esac
}

printf '%-10s %7s %7s %9s %10s %12s %10s\n' farm nodes robots sim_s wall_s sim_s/wall_s collisions
for robots in $rungs; do
  name=$(farm_of "$robots")
  case $name in
    farm_400) map=$(gen farm_400) ;;
    farm_10k) map=$(gen farm_10k $(farm_flags farm_10k 10)) ;;
    farm_50k) map=$(gen farm_50k $(farm_flags farm_50k 50)) ;;
  esac
  metrics="$dir/$name.$robots.metrics.json"
  t0=$(date +%s.%N)
  "$mrpp" simulate --map "$map" --robots "$robots" --seed 1 --duration "$duration" \
    --metrics-json "$metrics" >/dev/null
  t1=$(date +%s.%N)
  nodes=$("$mrpp" map info "$map" | awk '/^nodes/ { print $2; exit }')
  collisions=$(/usr/bin/python3 -c 'import json, sys; print(sum(json.load(open(sys.argv[1]))["collisions"].values()))' "$metrics")
  awk -v n="$name" -v k="$nodes" -v r="$robots" -v d="$duration" -v a="$t0" -v b="$t1" -v c="$collisions" \
    'BEGIN { w = b - a; printf "%-10s %7s %7d %9g %10.2f %12.3f %10s\n", n, k, r, d, w, d / w, c }'
done
