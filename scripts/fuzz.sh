#!/usr/bin/env bash
# libFuzzer over the loaders: tmap2 (fast reader and yaml-cpp, which must agree), MovingAI grids,
# fleet files, and the trace reader of `mrpp view`. Built with clang-14, AddressSanitizer and
# UndefinedBehaviorSanitizer in build-fuzz/; each target starts from its committed seed corpus
# (fuzz/corpus/<target>). Fails on any crash, sanitizer report, input taking over 2 s or memory
# over 1 GB; the input that did it is kept as build-fuzz/artifacts/<target>-crash-... .
#
# usage: scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]
#   SECONDS_PER_TARGET  default 60 (what scripts/test.sh runs); longer runs find more
#   TARGET              tmap2 movingai fleet trace (default: all)
# environment: MRPP_FUZZ_JOBS targets run at once (default: the number of cores)
#              MRPP_FUZZ_KEEP=1 adds the new inputs each run finds to build-fuzz/corpus/<target>,
#              and later runs start from there too (the committed corpus is never written)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-60}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(tmap2 movingai fleet trace)
jobs=${MRPP_FUZZ_JOBS:-$(nproc)}
build="$root/build-fuzz"

for tool in clang-14 clang++-14; do
  command -v "$tool" >/dev/null || { echo "fuzz: $tool not found (bash scripts/setup.sh)" >&2; exit 1; }
done
echo "== libFuzzer: building in $build"
CC=clang-14 CXX=clang++-14 cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DMRPP_FUZZ=ON -DMRPP_SANITIZE=ON -DMRPP_BUILD_TESTS=OFF -DMRPP_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" -j "$(nproc)" --target "${targets[@]/#/fuzz_}" >/dev/null

mkdir -p "$build/artifacts" "$build/logs"
run_one() {
  local t=$1 work
  if [ "${MRPP_FUZZ_KEEP:-0}" = 1 ]; then
    work="$build/corpus/$t"
    mkdir -p "$work"
  else
    work=$(mktemp -d)
  fi
  # New inputs go to the first folder; the committed seeds are only read.
  if UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 ASAN_OPTIONS=detect_leaks=1 \
    "$build/fuzz_$t" -max_total_time="$seconds" -timeout=2 -rss_limit_mb=1024 \
      -malloc_limit_mb=1024 -print_final_stats=1 -artifact_prefix="$build/artifacts/$t-" \
      "$work" "$root/fuzz/corpus/$t" >"$build/logs/$t.log" 2>&1; then
    echo "fuzz $t: ok, $(grep -m1 -o 'stat::number_of_executed_units: *[0-9]*' "$build/logs/$t.log" |
      grep -o '[0-9]*$') runs in $seconds s"
    status=0
  else
    echo "fuzz $t: FAILED (log: $build/logs/$t.log)"
    tail -n 40 "$build/logs/$t.log" | sed "s/^/  $t: /"
    status=1
  fi
  [ "${MRPP_FUZZ_KEEP:-0}" = 1 ] || rm -rf "$work"
  return $status
}

echo "== libFuzzer: ${#targets[@]} targets, $seconds s each, $jobs at once"
failed=0
pids=()
for t in "${targets[@]}"; do
  run_one "$t" &
  pids+=($!)
  if [ ${#pids[@]} -ge "$jobs" ]; then
    wait "${pids[0]}" || failed=1
    pids=("${pids[@]:1}")
  fi
done
for pid in "${pids[@]}"; do wait "$pid" || failed=1; done
[ $failed = 0 ] || { echo "fuzz: a target failed" >&2; exit 1; }
