#!/usr/bin/env python3
"""Tables for docs/results.md ("Corridor Planner") from experiment trials.csv files: mean
throughput (tasks/h over seeds) per planner and fleet, the Corridor Planner against FP space-time,
the best of PP/PBS and Naive, its POE_avg, and the saturation check (each fleet step keeps at least
97 % of the best throughput so far).

Usage: scripts/corridor_table.py OUT/*/trials.csv
"""
import collections
import csv
import statistics
import sys

PAPER_BEST = ["pp-name", "pp-shortest-route", "pp-task-start", "pbs"]

for path in sys.argv[1:]:
    rows = list(csv.DictReader(open(path)))
    if not rows:
        continue
    tp = collections.defaultdict(list)
    poe = collections.defaultdict(list)
    stuck = collections.defaultdict(int)
    coll = collections.defaultdict(int)
    for r in rows:
        k = (r["planner"], int(r["robots"]))
        tp[k].append(float(r["throughput"]))
        poe[k].append(float(r["poe_avg"]))
        stuck[k] += int(r["robots_stuck_at_end"])
        if r["planner"] != "naive":
            coll[r["planner"]] += sum(int(r[c]) for c in ("collisions_node", "collisions_edge", "collisions_crossing"))
    planners = sorted({p for p, _ in tp}, key=lambda p: (p != "corridor", p))
    fleets = sorted({f for _, f in tp})
    mean = lambda k: statistics.mean(tp[k]) if k in tp else float("nan")
    print(f"\n#### {rows[0]['map']} ({len(rows)} trials, seeds {sorted({int(r['seed']) for r in rows})})\n")
    print("| planner | " + " | ".join(str(f) for f in fleets) + " |")
    print("|---|" + "---|" * len(fleets))
    for p in planners:
        print(f"| {p} | " + " | ".join(f"{mean((p, f)):.1f}" for f in fleets) + " |")
    if "corridor" not in planners:
        continue
    def ratio_row(name, other):
        cells = []
        for f in fleets:
            o = other(f)
            cells.append(f"{mean(('corridor', f)) / o:.2f}" if o and o == o else "-")
        print(f"| {name} | " + " | ".join(cells) + " |")
    ratio_row("corridor / FP space-time", lambda f: mean(("fragment-space-time", f)))
    ratio_row("corridor / best PP, PBS",
              lambda f: max((mean((p, f)) for p in PAPER_BEST if (p, f) in tp), default=None))
    if any(p == "naive" for p in planners):
        ratio_row("corridor / Naive", lambda f: mean(("naive", f)))
    print("| corridor POE_avg | " + " | ".join(f"{statistics.mean(poe[('corridor', f)]):.3f}" for f in fleets) + " |")
    print("| corridor robots stuck at end (sum over seeds) | " + " | ".join(str(stuck[('corridor', f)]) for f in fleets) + " |")
    best, steps = 0.0, []
    for f in fleets:
        t = mean(("corridor", f))
        if best > 0:
            steps.append(f"{f}: {t / best:.0%}")
        best = max(best, t)
    print(f"\nSaturation (corridor throughput at each fleet as a share of the best at smaller fleets): {', '.join(steps)}")
    print(f"Collisions, non-naive planners: {dict(coll)}")
