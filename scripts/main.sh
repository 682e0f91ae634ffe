#!/usr/bin/env bash
# Sets up, builds and runs the main job: the paper's evaluation (Section IV) on the embedded
# default farm: all eight planners (the paper's seven and the Corridor Planner), fleets of 5 to
# 10 robots, one simulated hour, seeds 1-3.
# Prints Table II and writes out/experiment/{trials.csv,summary.md,summary.json,fig_*.png,svg}.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh" "$root/build"
"$root/build/mrpp" experiment --planners all --robots 5-10 --duration 3600 --seeds 1-3 \
  --out "$root/out/experiment" "$@"
