#!/usr/bin/python3
"""Redraw the three figures of the paper's Section IV from summary.json and trials.csv.

Usage: /usr/bin/python3 scripts/plot_figures.py SUMMARY_JSON TRIALS_CSV OUT_DIR

Every statistic drawn (means, 95% CIs), every planner's label and its place in the paper's
order come from summary.json, which `mrpp aggregate` / `mrpp experiment` compute once in C++;
trials.csv is read only for the per-trial points. Nothing statistical is computed here.

Writes, as PNG and SVG, into OUT_DIR:
  fig_throughput_vs_poe     total throughput vs POE_avg, one marker per planner and fleet size
  fig_poe_distribution      box plot of POE_avg per planner (all fleet sizes pooled)
  fig_throughput_vs_robots  throughput vs fleet size per planner, mean with 95% CI error bars

Only the standard library and matplotlib (Debian: python3-matplotlib) are used.
Exit codes: 0 done, 1 bad input, 2 bad usage, 3 matplotlib missing.
"""

import csv
import json
import math
import os
import sys

# Colour and marker by the planner's rank in summary.json's "planners" (the registry's order:
# the paper's seven, then the Corridor Planner, then unregistered names).
COLOURS = ["#555555", "#1f77b4", "#17becf", "#9467bd", "#d62728", "#ff7f0e", "#2ca02c",
           "#8c564b", "#e377c2", "#bcbd22", "#7f7f7f", "#aec7e8", "#ffbb78"]
MARKERS = ["*", "o", "s", "D", "v", "^", "P", "X", "h", "<", ">", "p", "d"]

# The columns the figures use and the type each must have; every other column of trials.csv
# (the table in docs/experiments.md) is read too, typed by its values, for whoever extends this.
REQUIRED = {"map": str, "planner": str, "robots": int, "seed": int, "duration_s": float,
            "throughput": int, "poe_avg": float}
FIGURES = ["fig_throughput_vs_poe", "fig_poe_distribution", "fig_throughput_vs_robots"]


class InputError(Exception):
    pass


def typed(text):
    """A CSV value as int, float (``nan`` included) or, failing both, the text itself."""
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def read_trials(path):
    """Every row of trials.csv as a dict of all its columns (names from the header)."""
    try:
        f = open(path, newline="", encoding="utf-8-sig")
    except OSError as e:
        raise InputError("%s: cannot open: %s" % (path, e.strerror))
    with f:
        reader = csv.DictReader(f)
        missing = [c for c in REQUIRED if c not in (reader.fieldnames or [])]
        if missing:
            raise InputError("%s: line 1: missing column(s) %s" % (path, ", ".join(missing)))
        trials = []
        for row in reader:
            line = reader.line_num
            if None in row or None in row.values():
                raise InputError("%s: line %d: wrong number of columns" % (path, line))
            trial = {k: typed(v) for k, v in row.items()}
            for name, kind in REQUIRED.items():
                try:
                    trial[name] = kind(row[name])
                except (TypeError, ValueError) as e:
                    raise InputError("%s: line %d: column %s: %s" % (path, line, name, e))
            trials.append(trial)
    if not trials:
        raise InputError("%s: no trials" % path)
    return trials


def read_summary(path):
    """summary.json: the planners (name, label, rank) and the group statistics by
    (map, planner, robots)."""
    try:
        with open(path, encoding="utf-8") as f:
            summary = json.load(f)
    except OSError as e:
        raise InputError("%s: cannot open: %s" % (path, e.strerror))
    except ValueError as e:
        raise InputError("%s: not JSON: %s" % (path, e))
    if summary.get("format") != "mrpp-summary":
        raise InputError("%s: not an mrpp summary (no \"format\": \"mrpp-summary\")" % path)
    try:
        styles = [(p["name"], p["label"], COLOURS[p["rank"] % len(COLOURS)],
                   MARKERS[p["rank"] % len(MARKERS)]) for p in summary["planners"]]
        groups = {(g["map"], g["planner"], g["robots"]): g for g in summary["groups"]}
        maps = list(summary["totals"]["maps"])
        durations = list(summary["totals"]["durations_s"])
    except (KeyError, TypeError) as e:
        raise InputError("%s: missing or malformed key %s" % (path, e))
    return styles, groups, maps, durations


def throughput_label(durations):
    durations = sorted(set(durations))
    if len(durations) == 1:
        d = durations[0]
        if d % 3600 == 0:
            hours = int(d // 3600)
            return "Total task throughput (tasks per %s)" % ("hour" if hours == 1 else
                                                            "%d h trial" % hours)
        return "Total task throughput (tasks per %g s trial)" % d
    return "Total task throughput (tasks per trial)"


def sizes_of(groups, mp, name):
    return sorted(r for (m, p, r) in groups if m == mp and p == name)


def save(fig, out_dir, stem):
    for ext in ("png", "svg"):
        path = os.path.join(out_dir, "%s.%s" % (stem, ext))
        meta = {"Date": None} if ext == "svg" else {"Software": None}
        fig.savefig(path, dpi=150, bbox_inches="tight", metadata=meta)


def make_axes(plt, maps, width, height):
    fig, axes = plt.subplots(1, len(maps), figsize=(width * len(maps), height), squeeze=False,
                             sharey=True)
    return fig, list(axes[0])


def legend_below(fig, axes, ncol, handles=None):
    """One legend under all columns; `handles` (label -> artist) replaces the axes' own."""
    if handles is None:
        handles = {}
        for ax in axes:
            for h, label in zip(*ax.get_legend_handles_labels()):
                handles.setdefault(label, h)
    fig.legend(list(handles.values()), list(handles.keys()), loc="upper center",
               bbox_to_anchor=(0.5, 0.0), ncol=ncol, frameon=False)


def title(fig, ax, text, maps, mp):
    """One map: the figure's title on the axes. Several: one column per map."""
    if len(maps) == 1:
        ax.set_title(text)
    else:
        ax.set_title("map: %s" % mp)
        fig.suptitle(text)


def fig_throughput_vs_poe(plt, trials, summary, out_dir):
    styles, groups, maps, durations = summary
    fig, axes = make_axes(plt, maps, 7.5, 5.0)
    for ax, mp in zip(axes, maps):
        for name, label, colour, marker in styles:
            sizes = sizes_of(groups, mp, name)
            if not sizes:
                continue
            # Individual trials, faint.
            mine = [t for t in trials if t["map"] == mp and t["planner"] == name
                    and not math.isnan(t["poe_avg"])]
            ax.scatter([t["poe_avg"] for t in mine], [t["throughput"] for t in mine], s=14,
                       color=colour, marker=marker, alpha=0.25, linewidths=0)
            # Means per fleet size (summary.json), joined in fleet-size order, marker size by
            # fleet size.
            mx, my, ms = [], [], []
            for r in sizes:
                g = groups[(mp, name, r)]
                if g["poe_avg"]["mean"] is None:
                    continue
                mx.append(g["poe_avg"]["mean"])
                my.append(g["throughput"]["mean"])
                ms.append(r)
            if not mx:
                continue
            ax.plot(mx, my, color=colour, linewidth=1.0, alpha=0.6, zorder=2)
            ax.scatter(mx, my, s=[18 + 9 * r for r in ms], color=colour, marker=marker,
                       edgecolors="white", linewidths=0.6, label=label, zorder=3)
            for x, y, r in zip(mx, my, ms):
                ax.annotate(str(r), (x, y), xytext=(5, 4), textcoords="offset points",
                            fontsize=7, color=colour, zorder=4)
        ax.set_xlabel(r"Average path optimisation efficiency, POE$_{avg}$ (1 = optimal)")
        ax.grid(True, alpha=0.3)
        title(fig, ax, "Total throughput vs POE$_{avg}$", maps, mp)
    axes[0].set_ylabel(throughput_label(durations))
    # Legend markers of one size (the plotted ones grow with the fleet size).
    from matplotlib.lines import Line2D
    present = {p for (_, p, _), g in groups.items() if g["poe_avg"]["mean"] is not None}
    proxies = {label: Line2D([], [], color=colour, marker=marker, linestyle="", markersize=8)
               for name, label, colour, marker in styles if name in present}
    legend_below(fig, axes, 4, proxies)
    fig.text(0.99, 0.01, "numbers: fleet size; large markers: mean over seeds; faint: trials",
             ha="right", va="bottom", fontsize=7, color="#555555")
    fig.tight_layout()
    save(fig, out_dir, "fig_throughput_vs_poe")
    plt.close(fig)


def fig_poe_distribution(plt, trials, summary, out_dir):
    styles, _, maps, _ = summary
    fig, axes = make_axes(plt, maps, 7.5, 4.6)
    for ax, mp in zip(axes, maps):
        data, labels, colours = [], [], []
        for name, label, colour, _ in styles:
            vals = [t["poe_avg"] for t in trials
                    if t["map"] == mp and t["planner"] == name and not math.isnan(t["poe_avg"])]
            if vals:
                data.append(vals)
                labels.append(label)
                colours.append(colour)
        if not data:
            continue
        positions = list(range(1, len(data) + 1))
        box = ax.boxplot(data, positions=positions, widths=0.55, patch_artist=True,
                         showfliers=False, medianprops={"color": "black", "linewidth": 1.4})
        for patch, colour in zip(box["boxes"], colours):
            patch.set_facecolor(colour)
            patch.set_alpha(0.35)
            patch.set_edgecolor(colour)
        for i, (vals, colour) in enumerate(zip(data, colours)):
            # Deterministic jitter, so the figure is the same on every run.
            n = len(vals)
            xs = [positions[i] + (0.28 * ((k * 0.618034) % 1.0 - 0.5)) for k in range(n)]
            ax.scatter(xs, vals, s=12, color=colour, alpha=0.8, linewidths=0, zorder=3)
        ax.axhline(1.0, color="#888888", linestyle="--", linewidth=0.8, zorder=1)
        ax.set_xticks(positions)
        ax.set_xticklabels(labels, rotation=25, ha="right")
        ax.grid(True, axis="y", alpha=0.3)
        title(fig, ax, "Distribution of POE$_{avg}$ per planner (all fleet sizes)", maps, mp)
    axes[0].set_ylabel(r"POE$_{avg}$ (executed / optimal distance)")
    fig.tight_layout()
    save(fig, out_dir, "fig_poe_distribution")
    plt.close(fig)


def fig_throughput_vs_robots(plt, summary, out_dir):
    styles, groups, maps, durations = summary
    fig, axes = make_axes(plt, maps, 7.5, 5.0)
    n_styles = len(styles)
    for ax, mp in zip(axes, maps):
        all_sizes = sorted({r for (m, _, r) in groups if m == mp})
        for k, (name, label, colour, marker) in enumerate(styles):
            sizes = sizes_of(groups, mp, name)
            if not sizes:
                continue
            # Small horizontal offsets keep overlapping error bars apart.
            dx = 0.06 * (k - (n_styles - 1) / 2.0)
            stats = [groups[(mp, name, r)]["throughput"] for r in sizes]
            ax.errorbar([r + dx for r in sizes], [s["mean"] for s in stats],
                        yerr=[s["ci95"] or 0.0 for s in stats], color=colour, marker=marker,
                        markersize=6, linewidth=1.4, capsize=3, elinewidth=1.0, label=label)
        ax.set_xticks(all_sizes)
        ax.set_xlabel("Fleet size (robots)")
        ax.grid(True, alpha=0.3)
        title(fig, ax, "Total throughput vs fleet size", maps, mp)
    axes[0].set_ylabel(throughput_label(durations))
    axes[0].set_ylim(bottom=0)
    legend_below(fig, axes, 4)
    fig.text(0.99, 0.01, "mean over seeds, error bars: 95% CI (Student t)", ha="right",
             va="bottom", fontsize=7, color="#555555")
    fig.tight_layout()
    save(fig, out_dir, "fig_throughput_vs_robots")
    plt.close(fig)


def main(argv):
    if len(argv) != 4 or argv[1] in ("-h", "--help"):
        print("usage: /usr/bin/python3 plot_figures.py SUMMARY_JSON TRIALS_CSV OUT_DIR",
              file=sys.stderr)
        return 2
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        print("plot_figures.py: matplotlib is not installed for %s (apt-get install -y "
              "python3-matplotlib): %s" % (sys.executable, e), file=sys.stderr)
        return 3
    summary_path, csv_path, out_dir = argv[1], argv[2], argv[3]
    try:
        summary = read_summary(summary_path)
        trials = read_trials(csv_path)
    except InputError as e:
        print("plot_figures.py: %s" % e, file=sys.stderr)
        return 1
    if not os.path.isdir(out_dir):
        print("plot_figures.py: %s: not a directory" % out_dir, file=sys.stderr)
        return 1
    plt.rcParams.update({
        "font.size": 10,
        "axes.titlesize": 11,
        "axes.labelsize": 10,
        "legend.fontsize": 9,
        "svg.hashsalt": "mrpp",
    })
    fig_throughput_vs_poe(plt, trials, summary, out_dir)
    fig_poe_distribution(plt, trials, summary, out_dir)
    fig_throughput_vs_robots(plt, summary, out_dir)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
