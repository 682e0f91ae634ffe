#!/usr/bin/env python3
"""Throughput against fleet size (to 60 robots and beyond if measured) for the Corridor Planner
evaluation: one line per map (and planner, with --all-planners), the mean over seeds of tasks per
hour from experiment trials.csv files, with the 97 % saturation band of each corridor curve's
best-so-far drawn as a dotted line.

Usage: scripts/corridor_figure.py OUT.png OUT/*/trials.csv [--all-planners]
"""
import collections
import csv
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(argv):
    if len(argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    out, paths = argv[1], [p for p in argv[2:] if not p.startswith("--")]
    every = "--all-planners" in argv
    fig, ax = plt.subplots(figsize=(8, 5))
    # Ten colours repeat from the eleventh line on: a marker of its own keeps each line apart.
    markers = "osD^vP*Xhp<>"
    drawn = 0
    for path in paths:
        try:
            rows = list(csv.DictReader(open(path)))
        except OSError as e:
            print(f"corridor_figure: cannot read {path}: {e}", file=sys.stderr)
            return 2
        if not rows:
            continue
        tp = collections.defaultdict(list)
        for r in rows:
            if every or r["planner"] == "corridor":
                tp[(r["planner"], int(r["robots"]))].append(float(r["throughput"]))
        hours = float(rows[0]["duration_s"]) / 3600.0
        for planner in sorted({p for p, _ in tp}):
            fleets = sorted(f for p, f in tp if p == planner)
            means = [statistics.mean(tp[(planner, f)]) / hours for f in fleets]
            label = rows[0]["map"] if planner == "corridor" else f"{rows[0]['map']} ({planner})"
            (line,) = ax.plot(fleets, means, marker=markers[drawn % len(markers)], label=label)
            drawn += 1
            if planner == "corridor":
                best = [max(means[: i + 1]) * 0.97 for i in range(len(means))]
                ax.plot(fleets, best, linestyle=":", color=line.get_color(), linewidth=1)
    ax.set_xlabel("robots")
    ax.set_ylabel("tasks per hour (mean over seeds)")
    ax.set_title("Corridor Planner: throughput against fleet size (dotted: 97 % of best so far)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
