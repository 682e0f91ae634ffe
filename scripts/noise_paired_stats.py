#!/usr/bin/python3
"""Is a throughput loss under noise more than the run-to-run divergence any perturbation causes?

usage: scripts/noise_paired_stats.py LABEL_SUBSTRING EXPERIMENT_DIR...

Pairs every noise.csv row whose noise label contains LABEL_SUBSTRING with the row of the same
map, planner, fleet size and seed without noise ("none", from any of the folders), and prints
per (map, label, planner): the pooled loss 1 - sum(noisy) / sum(without noise), and the paired
per-trial differences (noisy - without noise, tasks): mean, standard deviation, a 95 % interval
of the mean (t distribution), and how many trials lost, gained or tied.

A control run whose delays cost (almost) nothing (`--delay-p 0.01 --delay-pause 0.01`: the same
hits, 0.01 s each) shows how far throughput moves only because the run takes another course.
"""
import collections
import csv
import math
import os
import sys

# Two-sided 95 % t quantiles by degrees of freedom (normal beyond the table).
T95 = {1: 12.71, 2: 4.30, 3: 3.18, 4: 2.78, 5: 2.57, 6: 2.45, 7: 2.36, 8: 2.31, 9: 2.26,
       10: 2.23, 12: 2.18, 15: 2.13, 20: 2.09, 25: 2.06, 29: 2.05, 30: 2.04, 40: 2.02, 60: 2.00}


def t95(df):
    best = 1.96
    for k in sorted(T95):
        if k <= df:
            best = T95[k]
    return best


def main():
    needle, dirs = sys.argv[1], sys.argv[2:]
    rows = []
    for d in dirs:
        with open(os.path.join(d, "noise.csv"), newline="") as f:
            rows += list(csv.DictReader(f))
    key = lambda r: (r["map"], r["planner"], r["robots"], r["seed"], r["duration_s"])  # noqa
    base = {key(r): int(r["throughput"]) for r in rows if r["noise"] == "none"}
    groups = collections.OrderedDict()
    for r in rows:
        if r["noise"] == "none" or needle not in r["noise"] or key(r) not in base:
            continue
        groups.setdefault((r["map"], r["noise"], r["planner"]), []).append(
            (int(r["throughput"]), base[key(r)]))
    print("| map | noise | planner | trials | loss (pooled) | mean diff (tasks) | sd | "
          "95 % interval of the mean | lost / gained / tied |")
    print("|---|---|---|---|---|---|---|---|---|")
    for (m, label, planner), pairs in groups.items():
        diffs = [a - b for a, b in pairs]
        n = len(diffs)
        mean = sum(diffs) / n
        sd = math.sqrt(sum((d - mean) ** 2 for d in diffs) / (n - 1)) if n > 1 else 0.0
        half = t95(n - 1) * sd / math.sqrt(n) if n > 1 else float("nan")
        noisy, quiet = sum(a for a, _ in pairs), sum(b for _, b in pairs)
        loss = 1 - noisy / quiet if quiet else float("nan")
        lost = sum(d < 0 for d in diffs)
        gained = sum(d > 0 for d in diffs)
        print(f"| {m} | {label} | {planner} | {n} | {100 * loss:.1f} % | {mean:+.2f} | "
              f"{sd:.2f} | [{mean - half:+.2f}, {mean + half:+.2f}] | "
              f"{lost} / {gained} / {n - lost - gained} |")


if __name__ == "__main__":
    main()
