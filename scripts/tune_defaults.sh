#!/usr/bin/env bash
# Chooses the deferral defaults over the farm family (scripts/farm_family.sh), not one map: every
# planner that defers (PP, PBS, FP) at fleets 5, 10, 20, 40 on every farm, one simulated hour,
# for each setting of reserve_way and of the rules for the robot sent aside. `mrpp experiment`
# takes no planner parameters, so each trial is one `mrpp simulate --param ... --metrics-json`
# run (the same simulation a trial runs), two at a time. The defaults (seed 1: 528 runs) took
# 9 min 8 s on a 2-core machine shared with other work.
#
# Writes OUT/runs.csv (one line a run) and prints, per planner and setting, the total throughput
# over the family and the throughput per map, summed over fleets and seeds.
#
# Usage: scripts/tune_defaults.sh [OUT] [MRPP_BINARY]
#   env: SEEDS (default "1"), FLEETS ("5 10 20 40"), JOBS (2), PLANNERS, SETTINGS (lines of
#   "label|--param a=b --param c=d").
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/out/tune}
mrpp=${2:-$root/build/mrpp}
seeds=${SEEDS:-"1"}
fleets=${FLEETS:-"5 10 20 40"}
jobs=${JOBS:-2}
planners=${PLANNERS:-"pp-shortest-route pbs fragment-space-time"}
# The deferral settings compared: reserve_way on/off, each with the shipped choice of the robot
# sent aside (the nearest side node's robot, which may be sent deeper into its row) and with the
# root-blocker rules (defer_root_blocker, defer_never_deeper). defer_off_all_ways and
# defer_memory_s stay at their defaults.
settings=${SETTINGS:-"reserve-on|--param reserve_way=true
reserve-off|--param reserve_way=false
reserve-on,rules|--param reserve_way=true --param defer_root_blocker=true --param defer_never_deeper=true
reserve-off,rules|--param reserve_way=false --param defer_root_blocker=true --param defer_never_deeper=true"}
mkdir -p "$out/runs"

# One line a run: label, planner, map path, fleet, seed, params. Seeds outermost, so that a run
# cut short still covers every map and setting for the first seeds.
jobs_file="$out/jobs.txt"
: >"$jobs_file"
mapfile -t maps < <("$root/scripts/farm_family.sh" "$out/farms" "$mrpp")
for s in $seeds; do
  for n in $fleets; do
    for map in "${maps[@]}"; do
      for planner in $planners; do
        while IFS='|' read -r label params; do
          printf '%s\t%s\t%s\t%s\t%s\t%s\n' "$label" "$planner" "$map" "$n" "$s" "$params" \
            >>"$jobs_file"
        done <<<"$settings"
      done
    done
  done
done

run_one() {
  local mrpp=$1 out=$2 label=$3 planner=$4 map=$5 n=$6 s=$7 params=$8
  local name
  name="$(basename "$map" .tmap2)"
  local f="$out/runs/$label~$planner~$name~$n~$s.json"
  [ -s "$f" ] && return 0
  # shellcheck disable=SC2086  # params are words on purpose
  "$mrpp" simulate --map "$map" --planner "$planner" --robots "$n" --seed "$s" \
    --duration 3600 $params --metrics-json "$f.tmp" >/dev/null 2>&1 && mv "$f.tmp" "$f"
}
export -f run_one
start=$SECONDS
# shellcheck disable=SC2016  # the inner script expands its own arguments
tr '\n' '\0' <"$jobs_file" |
  xargs -0 -P "$jobs" -I{} bash -c 'IFS=$'"'"'\t'"'"' read -r a b c d e f <<<"$1"; run_one "$2" "$3" "$a" "$b" "$c" "$d" "$e" "$f"' _ {} "$mrpp" "$out"
echo "$(wc -l <"$jobs_file") runs in $((SECONDS - start)) s" >&2

# Collect: label,planner,map,robots,seed,throughput,collisions,stuck_at_end
/usr/bin/python3 - "$out" <<'PY'
import json, os, sys, collections
out = sys.argv[1]
rows = []
for f in sorted(os.listdir(os.path.join(out, "runs"))):
    if not f.endswith(".json"):
        continue
    label, planner, m, n, s = f[:-5].split("~")
    j = json.load(open(os.path.join(out, "runs", f)))
    c = j["collisions"]
    rows.append((label, planner, m, int(n), int(s), j["throughput"],
                 c["node"] + c["edge"] + c["crossing"], j["robots_stuck_at_end"]))
with open(os.path.join(out, "runs.csv"), "w") as fh:
    fh.write("setting,planner,map,robots,seed,throughput,collisions,robots_stuck_at_end\n")
    for r in rows:
        fh.write(",".join(map(str, r)) + "\n")
maps = sorted({r[2] for r in rows})
by = collections.defaultdict(int)
for r in rows:
    by[(r[1], r[0], r[2])] += r[5]
    by[(r[1], r[0], "total")] += r[5]
for planner in sorted({r[1] for r in rows}):
    labels = sorted({r[0] for r in rows if r[1] == planner})
    print(f"\n{planner}: tasks completed, summed over fleets and seeds")
    print("| map | " + " | ".join(labels) + " |")
    print("|---|" + "---:|" * len(labels))
    for m in maps + ["total"]:
        print(f"| {m} | " + " | ".join(str(by[(planner, l, m)]) for l in labels) + " |")
bad = [r for r in rows if r[6] and r[1] != "naive"]
if bad:
    print(f"\nCOLLISIONS in {len(bad)} runs: {bad[:5]}")
PY
