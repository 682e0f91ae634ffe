#!/usr/bin/env bash
# The bounded evaluation of the Corridor Planner behind docs/results.md ("Corridor Planner"):
# seeds 1-3, one hour, fleets 5-60, on Clock House, the default farm and three generated dead-end
# farms of the family (scripts/farm_family.sh), against FP space-time, PP and PBS (and Naive on
# the default farm). Writes out/corridor_eval/<map>/ (trials.csv, summary.md) and prints the
# tables with scripts/corridor_table.py.
#
# Usage: scripts/corridor_eval.sh [MRPP_BINARY] [SEEDS]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
mrpp=${1:-$root/build/mrpp}
seeds=${2:-1-3}
out=$root/out/corridor_eval
mkdir -p "$out"
"$root/scripts/farm_family.sh" "$root/out/farms" "$mrpp" >/dev/null
paper="fragment-space-time,pp-name,pp-shortest-route,pp-task-start,pbs"
run() {  # name map planners fleets
  "$mrpp" experiment --map "$2" --planners "$3" --robots "$4" --seeds "$seeds" --jobs 2 \
    --no-plots --out "$out/$1" >"$out/$1.log" 2>&1
}
run clockhouse "$root/data/maps/clockhouse_transportation_rowtagged.tmap2" "corridor,$paper" 5,10,20,40,60
run default "$root/out/farms/default.tmap2" "corridor,naive,$paper" 5,6,7,8,9,10,20,40,60
for farm in deadend-1lane-4x4-long deadend-1lane-8x4-short deadend-1lane-6x3-road; do
  run "$farm" "$root/out/farms/$farm.tmap2" "corridor,$paper" 5,10,20,40,60
done
/usr/bin/python3 "$root/scripts/corridor_table.py" "$out"/*/trials.csv
