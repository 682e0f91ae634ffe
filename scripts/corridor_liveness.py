#!/usr/bin/env python3
"""Liveness table for docs/results.md ("Corridor Planner") from experiment trials.csv files: per
map and fleet, the worst trial's longest time without progress and longest task open (the larger
of longest_task_s and oldest_open_task_s), and how many trials stay inside both limits (no robot
600 s without progress, no task open over 1800 s). Corridor rows only.

Usage: scripts/corridor_liveness.py OUT/*/trials.csv
"""
import collections
import csv
import sys

STUCK_LIMIT_S, TASK_LIMIT_S = 600.0, 1800.0

print("| map | fleet: longest without progress / longest task open (s); trials inside both limits |")
print("|---|---|")
for path in sys.argv[1:]:
    rows = [r for r in csv.DictReader(open(path)) if r["planner"] == "corridor"]
    if not rows:
        continue
    cells = collections.defaultdict(list)
    for r in rows:
        task = max(float(r["longest_task_s"]), float(r["oldest_open_task_s"]))
        cells[int(r["robots"])].append((float(r["longest_stuck_s"]), task))
    parts = []
    for fleet in sorted(cells):
        c = cells[fleet]
        inside = sum(1 for s, t in c if s <= STUCK_LIMIT_S and t <= TASK_LIMIT_S)
        parts.append(f"{fleet}: {max(s for s, _ in c):.0f} / {max(t for _, t in c):.0f}; {inside} of {len(c)}")
    print(f"| {rows[0]['map']} | " + " · ".join(parts) + " |")
