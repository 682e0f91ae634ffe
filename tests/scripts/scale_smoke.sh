#!/usr/bin/env bash
# Smoke test of scripts/scale.sh on its smallest rung only (10 robots, the 414-node farm, 60
# simulated seconds: well under a second), and of its refusals.
# Usage: tests/scripts/scale_smoke.sh MRPP_BINARY SOURCE_DIR WORK_DIR
set -uo pipefail
mrpp=$1 src=$2 work=$3/scale-smoke
rm -rf "$work" && mkdir -p "$work"
fail() {
  echo "FAIL: $*" >&2
  exit 1
}

MRPP_SCALE_RUNGS=10 MRPP_SCALE_DIR="$work" bash "$src/scripts/scale.sh" "$mrpp" 60 \
  >"$work/out" 2>"$work/err" || fail "scale.sh exited $? ($(cat "$work/err"))"
cat "$work/out"
grep -q '^farm  *nodes  *robots  *sim_s  *wall_s  *sim_s/wall_s  *collisions$' "$work/out" ||
  fail "no header line"
[ "$(wc -l <"$work/out")" -eq 2 ] || fail "expected the header and one rung"
read -r farm nodes robots sim wall rate collisions < <(tail -n 1 "$work/out")
[ "$farm $nodes $robots $sim $collisions" = "farm_400 414 10 60 0" ] ||
  fail "unexpected rung line: $(tail -n 1 "$work/out")"
awk -v r="$rate" -v w="$wall" 'BEGIN { exit !(r > 0 && w >= 0) }' ||
  fail "rate $rate or wall time $wall is not a positive number"
grep -q 'skipping the 200-robot rung (MRPP_SCALE_RUNGS=10)' "$work/err" || fail "no skip message"
grep -q 'skipping the 1000-robot rung' "$work/err" || fail "no skip message for 1000"
[ -s "$work/farm_400.10.metrics.json" ] || fail "no metrics file"

MRPP_SCALE_RUNGS=10,7 MRPP_SCALE_DIR="$work" bash "$src/scripts/scale.sh" "$mrpp" 60 \
  >"$work/out2" 2>"$work/err2"
[ $? -eq 2 ] || fail "a bad rung did not exit 2"
grep -q 'no rung with 7 robots' "$work/err2" || fail "no message for a bad rung"
[ ! -s "$work/out2" ] || fail "output despite a bad rung"
MRPP_SCALE_DIR="$work" bash "$src/scripts/scale.sh" "$mrpp" 0 >/dev/null 2>"$work/err3"
[ $? -eq 2 ] || fail "SIM_SECONDS 0 did not exit 2"
grep -q 'SIM_SECONDS must be a positive number' "$work/err3" || fail "no message for SIM_SECONDS"
echo "scale.sh smoke: ok"
