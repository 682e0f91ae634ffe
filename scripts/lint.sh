#!/usr/bin/env bash
# clang-tidy-14 over every source file of src/ and apps/ (and, through them, the headers of
# include/mrpp, src and apps), with the checks in .clang-tidy and the compile flags of the build's
# compile_commands.json. Any finding fails the run. Two files at a time (the machine's two cores;
# MRPP_LINT_JOBS overrides). Usage: scripts/lint.sh [BUILD_DIR] [extra cmake args...]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
dir=${1:-$root/build}
shift || true
bash "$root/scripts/setup.sh"

# Configure only, with scripts/test.sh's options, so that its build reuses this tree; configuring
# writes compile_commands.json and the generated headers (mrpp/core/version.hpp).
cmake -S "$root" -B "$dir" -DCMAKE_BUILD_TYPE=Release -DMRPP_BUILD_PYTHON=ON "$@" >/dev/null

cd "$root"
start=$(date +%s)
mapfile -t sources < <(find src apps -name '*.cpp' | sort)
log=$(mktemp)
trap 'rm -f "$log"' EXIT
status=0
printf '%s\n' "${sources[@]}" |
  xargs -P "${MRPP_LINT_JOBS:-2}" -n 1 clang-tidy-14 -p "$dir" --quiet --warnings-as-errors='*' \
    >"$log" 2>&1 || status=$?
# clang-tidy prints "N warnings generated" for diagnostics it suppressed (system headers): noise.
grep -v -E '^[0-9]+ warnings? (and [0-9]+ errors? )?generated\.$' "$log" || true
echo "lint: clang-tidy-14 on ${#sources[@]} files in $(($(date +%s) - start)) s" >&2
if [ "$status" -ne 0 ]; then
  echo "lint: clang-tidy-14 found problems (above)" >&2
  exit 1
fi
