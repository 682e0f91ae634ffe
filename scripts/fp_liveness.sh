#!/usr/bin/env bash
# Liveness of the Fragment Planner (space-time) over the farm family (scripts/farm_family.sh):
# `mrpp experiment` at 5, 10, 20, 40 robots, seeds 1-10, one hour, on every farm, then one table
# row per farm and fleet, over the seeds: the longest completed task, the oldest task open at the
# end, tasks open > 600 s at the end (summed), robots stuck at the end (summed; runs with any),
# mean throughput, collisions. Prints the Markdown table (docs/results.md, "Liveness of the
# Fragment Planner").
#
# Usage: scripts/fp_liveness.sh [OUT] [MRPP_BINARY]   env: SEEDS (1-10), FLEETS (5,10,20,40), JOBS (2)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/out/fp_liveness}
mrpp=${2:-$root/build/mrpp}
seeds=${SEEDS:-1-10}
fleets=${FLEETS:-5,10,20,40}
jobs=${JOBS:-2}
mkdir -p "$out"
mapfile -t maps < <("$root/scripts/farm_family.sh" "$out/farms" "$mrpp")
for map in "${maps[@]}"; do
  name=$(basename "$map" .tmap2)
  [ -s "$out/$name/trials.csv" ] && continue
  "$mrpp" experiment --map "$map" --planners fragment-space-time --robots "$fleets" \
    --seeds "$seeds" --jobs "$jobs" --no-plots --out "$out/$name" >/dev/null
done
/usr/bin/python3 - "$out" "${maps[@]}" <<'PY'
import csv, os, sys
out, maps = sys.argv[1], sys.argv[2:]
print("| map | robots | longest task (s) | oldest open at end (s) | tasks open > 600 s at end | "
      "robots stuck at end (runs) | throughput (mean) | collisions |")
print("|---|--:|--:|--:|--:|--:|--:|--:|")
for m in maps:
    name = os.path.basename(m)[: -len(".tmap2")]
    rows = list(csv.DictReader(open(os.path.join(out, name, "trials.csv"))))
    for n in sorted({int(r["robots"]) for r in rows}):
        rs = [r for r in rows if int(r["robots"]) == n]
        f = lambda k: [float(r[k]) for r in rs]
        stuck = [int(r["robots_stuck_at_end"]) for r in rs]
        coll = sum(int(r[k]) for r in rs for k in
                   ("collisions_node", "collisions_edge", "collisions_crossing"))
        print(f"| {name} | {n} | {max(f('longest_task_s')):.0f} | "
              f"{max(f('oldest_open_task_s')):.0f} | {sum(int(r['tasks_open_over_600s']) for r in rs)} | "
              f"{sum(stuck)} ({sum(s > 0 for s in stuck)}/{len(rs)}) | "
              f"{sum(f('throughput')) / len(rs):.1f} | {coll} |")
PY
