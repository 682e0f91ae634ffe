#!/usr/bin/env bash
# Sets up, builds and runs every test: the Release build (unit, conformance, CLI, figures, browser
# replay), the unit tests again under AddressSanitizer + UndefinedBehaviorSanitizer, and a short
# libFuzzer session over the loaders (scripts/fuzz.sh, 60 s a loader; longer: scripts/fuzz.sh 600).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/setup.sh"

echo "== Release build and every test (the Python module's too: label python)"
bash "$root/scripts/build.sh" "$root/build" -DMRPP_BUILD_PYTHON=ON
(cd "$root/build" && ctest --output-on-failure -j "$(nproc)" --timeout 900)

echo "== AddressSanitizer + UndefinedBehaviorSanitizer build, unit tests"
bash "$root/scripts/build.sh" "$root/build-asan" -DMRPP_SANITIZE=ON -DMRPP_BUILD_BENCH=OFF \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo
(cd "$root/build-asan" && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --output-on-failure -j "$(nproc)" --timeout 1800 -L unit)

echo "== libFuzzer over the loaders (tmap2, MovingAI, fleet, trace), 60 s each"
bash "$root/scripts/fuzz.sh" 60
