#!/usr/bin/env bash
# Driver of the ctest test `viewer_browser`: makes a one-hour, 10-robot trace on the Clock House
# map, writes its replay page with `mrpp view`, and checks the page in headless Chromium
# (replay.test.mjs), then opens hostile traces there (hostile.test.mjs). The screenshot goes to
# WORK_DIR/replay.png (or $MRPP_SCREENSHOT).
#
# usage: run.sh MRPP_BINARY SOURCE_DIR [WORK_DIR]
#
# Needs node (>= 18), npm (first run: `npm ci` here, from the committed package-lock.json) and
# Chromium at /usr/bin/chromium (or $MRPP_CHROMIUM). Without node or Chromium it exits 77, which
# ctest reports as skipped; under CI (CI set) that is a failure instead.
set -euo pipefail

MRPP=${1:?usage: run.sh MRPP_BINARY SOURCE_DIR [WORK_DIR]}
SRC=${2:?usage: run.sh MRPP_BINARY SOURCE_DIR [WORK_DIR]}
WORK=${3:-$PWD}
HERE="$SRC/tests/viewer/browser"
CHROMIUM=${MRPP_CHROMIUM:-/usr/bin/chromium}
MAP="$SRC/data/maps/clockhouse_transportation_rowtagged.tmap2"

missing() {
  echo "viewer_browser: $1" >&2
  if [ -n "${CI:-}" ]; then exit 1; fi
  echo "viewer_browser: SKIPPED" >&2
  exit 77
}
command -v node >/dev/null || missing "node not found"
[ -x "$CHROMIUM" ] || missing "$CHROMIUM not found (apt-get install chromium)"
if [ ! -d "$HERE/node_modules/playwright-core" ]; then
  command -v npm >/dev/null || missing "npm not found"
  (cd "$HERE" && npm ci --no-audit --no-fund)
fi

mkdir -p "$WORK"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT

if "$MRPP" simulate --help >/dev/null 2>&1; then
  echo "viewer_browser: trace from mrpp simulate"
  "$MRPP" simulate --map "$MAP" --planner fragment-space-time --robots 10 --duration 3600 --seed 1 \
    --trace "$TMP/trace.jsonl" >/dev/null
else
  echo "viewer_browser: mrpp simulate not available yet: synthetic trace (make_synthetic_trace.mjs)"
  node "$HERE/make_synthetic_trace.mjs" --map "$MAP" --robots 10 --duration 3600 --seed 1 \
    --out "$TMP/trace.jsonl"
fi
"$MRPP" view "$TMP/trace.jsonl" -o "$TMP/replay.html" >/dev/null

MRPP_TRACE="$TMP/trace.jsonl" MRPP_REPLAY_HTML="$TMP/replay.html" \
  MRPP_SCREENSHOT="${MRPP_SCREENSHOT:-$WORK/replay.png}" MRPP_CHROMIUM="$CHROMIUM" \
  node --test "$HERE/replay.test.mjs"

# Hostile traces: names from `mrpp simulate`, and payloads in every field (hostile.test.mjs).
MRPP_BINARY="$MRPP" MRPP_CHROMIUM="$CHROMIUM" node --test "$HERE/hostile.test.mjs"
