#!/usr/bin/python3
"""Throughput under execution noise, paired against the same seed without noise.

usage: scripts/noise_figure.py OUT_PNG EXPERIMENT_DIR...

Each EXPERIMENT_DIR is the --out folder of an `mrpp experiment` run with noise; its noise.csv
holds one row per trial. A trial with noise is paired with the trial of the same map, planner,
fleet size and seed without noise (delay_p 0 and no other noise: the row labelled "none" of the
same folder, or of another folder given). Prints Markdown tables (loss per planner; for delay
runs at p = 0.01 the share of robot-time lost to delays, and a flag where the throughput loss
exceeds twice that share) and draws relative throughput against delay probability, one panel per
map.
"""
import collections
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_rows(dirs):
    rows = []
    for d in dirs:
        with open(os.path.join(d, "noise.csv"), newline="") as f:
            for r in csv.DictReader(f):
                for k in ("delay_p", "duration_s", "delay_time_s", "dwell_time_s",
                          "repair_time_s", "late_wait_s"):
                    r[k] = float(r[k])
                for k in ("robots", "seed", "throughput", "collisions", "delays", "dwells",
                          "breakdowns", "permanent_failures", "tasks_lost"):
                    r[k] = int(r[k])
                rows.append(r)
    return rows


def main():
    out_png, dirs = sys.argv[1], sys.argv[2:]
    rows = read_rows(dirs)
    key = lambda r: (r["map"], r["planner"], r["robots"], r["seed"], r["duration_s"])  # noqa
    base = {key(r): r for r in rows if r["noise"] == "none"}
    # Per (map, noise label, planner): sums over the paired trials.
    agg = collections.OrderedDict()
    for r in rows:
        if r["noise"] == "none" or key(r) not in base:
            continue
        a = agg.setdefault((r["map"], r["noise"], r["delay_p"], r["planner"]),
                           collections.Counter())
        b = base[key(r)]
        a["trials"] += 1
        a["base"] += b["throughput"]
        a["noisy"] += r["throughput"]
        a["robot_s"] += r["robots"] * r["duration_s"]
        a["ratio"] += r["throughput"] / b["throughput"] if b["throughput"] else 1.0
        for k in ("delay_time_s", "dwell_time_s", "repair_time_s", "late_wait_s", "tasks_lost",
                  "collisions", "breakdowns"):
            a[k] += r[k]

    print("| map | noise | planner | trials | tasks without noise | with noise | loss | "
          "robot-time lost to delays | dwell + broken | waiting for late robots | tasks lost |"
          " collisions | flag |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for (m, label, p, planner), a in agg.items():
        loss = 1.0 - a["noisy"] / a["base"] if a["base"] else 0.0
        delay_share = a["delay_time_s"] / a["robot_s"]
        other_share = (a["dwell_time_s"] + a["repair_time_s"]) / a["robot_s"]
        flag = ""
        if p > 0 and loss > 2.0 * delay_share + other_share:
            flag = f"loss {loss / max(delay_share + other_share, 1e-9):.1f}x time lost"
        print(f"| {m} | {label} | {planner} | {a['trials']} | {a['base']} | {a['noisy']} | "
              f"{100 * loss:.1f} % | {100 * delay_share:.2f} % | {100 * other_share:.2f} % | "
              f"{a['late_wait_s']:.0f} s | {a['tasks_lost']} | {a['collisions']} | {flag} |")

    # Pivot: pooled throughput with noise / without, per map and planner, one column per delay
    # probability of the delay-only runs.
    def delay_only(label):
        return label.startswith("delay-p") and all(
            w not in label for w in ("dwell", "breakdowns", "speed", "pause"))
    pivot = collections.OrderedDict()
    for (m, label, p, planner), a in agg.items():
        if delay_only(label) and a["base"]:
            pivot.setdefault((m, planner), {})[p] = a["noisy"] / a["base"]
    ps = sorted({p for cells in pivot.values() for p in cells})
    if ps:
        print()
        print("| map | planner | " + " | ".join(f"p = {p:g}" for p in ps) + " |")
        print("|---|---|" + "---|" * len(ps))
        for (m, planner), cells in pivot.items():
            print(f"| {m} | {planner} | " +
                  " | ".join(f"{cells[p]:.3f}" if p in cells else "" for p in ps) + " |")

    # Figure: delay-only runs (label starts with delay-p and names nothing else but the factor).
    maps = sorted({m for (m, label, p, _) in agg if label.startswith("delay-p")})
    if not maps:
        return
    fig, axes = plt.subplots(1, len(maps), figsize=(6 * len(maps), 4.2), squeeze=False)
    for ax, m in zip(axes[0], maps):
        series = collections.defaultdict(dict)
        for (mm, label, p, planner), a in agg.items():
            if mm == m and delay_only(label):
                series[planner][p] = a["ratio"] / a["trials"]
        for planner, pts in sorted(series.items()):
            xs = [0.0] + sorted(pts)
            ys = [1.0] + [pts[x] for x in sorted(pts)]
            ax.plot(xs, ys, marker="o", label=planner)
        ax.set_xscale("symlog", linthresh=0.001)
        ax.set_xlabel("per-traversal delay probability p")
        ax.set_ylabel("throughput / same seed without noise (mean)")
        ax.set_title(m)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out_png, dpi=120)


if __name__ == "__main__":
    main()
