#!/usr/bin/env bash
# The execution-noise evaluation of docs/results.md: every planner, fleets 5, 10 and 20, seeds
# 1-10, one hour, on the default farm and Clock House; one experiment per noise kind, a control
# (the p = 0.01 delay draws costing 0.01 s each) and breakdown traces of 10 robots.
# Usage: scripts/noise_eval.sh [MRPP_BINARY] [OUT_DIR]   (about 35 min on 2 shared cores)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
M=$(realpath "${1:-$root/build/mrpp}")
OUT=${2:-$root/out/noise_eval}
mkdir -p "$OUT" "$OUT/traces"
cd "$root"
[ -f out/farms/default.tmap2 ] || bash scripts/farm_family.sh out/farms "$M"
declare -A MAPS=([default]=out/farms/default.tmap2
                 [clockhouse]=data/maps/clockhouse_transportation_rowtagged.tmap2)
common=(--planners all --robots 5,10,20 --seeds 1-10 --duration 3600 --jobs 2 --no-plots)
run() {  # NAME MAP NOISE...
  local name=$1 map=$2; shift 2
  local t0; t0=$(date +%s)
  "$M" experiment --map "$map" "$@" "${common[@]}" --out "$OUT/$name" > "$OUT/$name.log" 2>&1
  echo "$name $(( $(date +%s) - t0 )) s" | tee -a "$OUT/times.txt"
}
for m in default clockhouse; do run "delay_$m" "${MAPS[$m]}" --delay-p 0,0.001,0.01,0.05,0.2; done
for m in default clockhouse; do run "dwell_$m" "${MAPS[$m]}" --dwell 10 --dwell-random 20; done
for m in default clockhouse; do
  run "breakdown_$m" "${MAPS[$m]}" --breakdown-rate 1 --repair-time 120 --permanent-share 0.2
done
for m in default clockhouse; do run "control_$m" "${MAPS[$m]}" --delay-p 0.01 --delay-pause 0.01; done
for m in default clockhouse; do
  for p in fragment-space-time corridor pbs; do
    for s in $(seq 1 10); do
      "$M" simulate --map "${MAPS[$m]}" --planner "$p" --robots 10 --seed "$s" --duration 3600 \
        --breakdown-rate 1 --repair-time 120 --permanent-share 0.2 \
        --trace "$OUT/traces/$m-$p-$s.jsonl" > /dev/null
    done
  done
done
E=$OUT
/usr/bin/python3 scripts/noise_figure.py docs/img/noise_throughput_vs_delay.png "$E/delay_default" \
  "$E/delay_clockhouse" "$E/dwell_default" "$E/dwell_clockhouse" "$E/breakdown_default" \
  "$E/breakdown_clockhouse"
/usr/bin/python3 scripts/noise_paired_stats.py 'delay-p=0.01,' "$E/delay_default" "$E/delay_clockhouse"
/usr/bin/python3 scripts/noise_paired_stats.py 'pause=0.01' "$E/delay_default" \
  "$E/delay_clockhouse" "$E/control_default" "$E/control_clockhouse"
/usr/bin/python3 scripts/noise_breakdown_stats.py "$E"/traces/*.jsonl
