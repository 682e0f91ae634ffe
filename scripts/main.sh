#!/usr/bin/env bash
# Sets up, builds and runs the main job: the paper's evaluation on the embedded default map.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh" "$root/build"
"$root/build/mrpp" map info
