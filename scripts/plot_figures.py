#!/usr/bin/python3
"""Redraw the three figures of the paper's Section IV from trials.csv alone.

Usage: /usr/bin/python3 scripts/plot_figures.py TRIALS_CSV OUT_DIR

Writes, as PNG and SVG, into OUT_DIR:
  fig_throughput_vs_poe     total throughput vs POE_avg, one marker per planner and fleet size
  fig_poe_distribution      box plot of POE_avg per planner (all fleet sizes pooled)
  fig_throughput_vs_robots  throughput vs fleet size per planner, mean with 95% CI error bars

Only the standard library and matplotlib (Debian: python3-matplotlib) are used.
Exit codes: 0 done, 1 bad input, 2 bad usage, 3 matplotlib missing.
"""

import csv
import math
import os
import sys

# Registry name, paper label, colour, marker. Paper order. Keep equal to
# include/mrpp/experiment/planner_names.hpp.
PLANNERS = [
    ("naive", "Naive", "#555555", "*"),
    ("pp-name", "PP (name)", "#1f77b4", "o"),
    ("pp-shortest-route", "PP (shortest route)", "#17becf", "s"),
    ("pp-task-start", "PP (task start time)", "#9467bd", "D"),
    ("pbs", "PBS", "#d62728", "v"),
    ("fragment-space-only", "FP (space-only)", "#ff7f0e", "^"),
    ("fragment-space-time", "FP (space-time)", "#2ca02c", "P"),
]
EXTRA_COLOURS = ["#8c564b", "#e377c2", "#bcbd22", "#7f7f7f", "#aec7e8", "#ffbb78"]
EXTRA_MARKERS = ["X", "h", "<", ">", "p", "d"]

# Student t 0.975 quantiles, df 1..30; beyond, the normal value. Same table as aggregate.cpp.
T95 = [12.7062047, 4.3026527, 3.1824463, 2.7764451, 2.5705818, 2.4469119, 2.3646243,
       2.3060041, 2.2621572, 2.2281389, 2.2009852, 2.1788128, 2.1603687, 2.1447867,
       2.1314495, 2.1199053, 2.1098156, 2.1009220, 2.0930241, 2.0859634, 2.0796138,
       2.0738731, 2.0686576, 2.0638986, 2.0595386, 2.0555294, 2.0518305, 2.0484071,
       2.0452296, 2.0422725]
Z95 = 1.959964

# The columns the figures use and the type each must have; every other column of trials.csv
# (the table in docs/experiments.md) is read too, typed by its values, for whoever extends this.
REQUIRED = {"map": str, "planner": str, "robots": int, "seed": int, "duration_s": float,
            "throughput": int, "poe_avg": float}
FIGURES = ["fig_throughput_vs_poe", "fig_poe_distribution", "fig_throughput_vs_robots"]


class InputError(Exception):
    pass


def t95(df):
    if df < 1:
        return float("nan")
    return T95[df - 1] if df <= len(T95) else Z95


def mean_ci(values):
    """Mean and 95% CI half-width (None when fewer than two values)."""
    n = len(values)
    m = sum(values) / n
    if n < 2:
        return m, None
    sd = math.sqrt(sum((v - m) ** 2 for v in values) / (n - 1))
    return m, t95(n - 1) * sd / math.sqrt(n)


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


def planner_styles(names):
    """Paper order first, unknown planners after (alphabetically); name -> (label, colour, marker)."""
    known = [p for p in PLANNERS if p[0] in names]
    extra = sorted(n for n in names if n not in {p[0] for p in PLANNERS})
    styles = [(p[0], p[1], p[2], p[3]) for p in known]
    for i, n in enumerate(extra):
        styles.append((n, n, EXTRA_COLOURS[i % len(EXTRA_COLOURS)],
                       EXTRA_MARKERS[i % len(EXTRA_MARKERS)]))
    return styles


def throughput_label(trials):
    durations = sorted({t["duration_s"] for t in trials})
    if len(durations) == 1:
        d = durations[0]
        if d % 3600 == 0:
            hours = int(d // 3600)
            return "Total task throughput (tasks per %s)" % ("hour" if hours == 1 else
                                                            "%d h trial" % hours)
        return "Total task throughput (tasks per %g s trial)" % d
    return "Total task throughput (tasks per trial)"


def grouped(trials, mp):
    """(planner, robots) -> list of trials on map mp."""
    groups = {}
    for t in trials:
        if t["map"] == mp:
            groups.setdefault((t["planner"], t["robots"]), []).append(t)
    return groups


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


def fig_throughput_vs_poe(plt, trials, maps, styles, out_dir):
    fig, axes = make_axes(plt, maps, 7.5, 5.0)
    for ax, mp in zip(axes, maps):
        groups = grouped(trials, mp)
        for name, label, colour, marker in styles:
            sizes = sorted(r for (p, r) in groups if p == name)
            if not sizes:
                continue
            # Individual trials, faint.
            xs = [t["poe_avg"] for r in sizes for t in groups[(name, r)]
                  if not math.isnan(t["poe_avg"])]
            ys = [t["throughput"] for r in sizes for t in groups[(name, r)]
                  if not math.isnan(t["poe_avg"])]
            ax.scatter(xs, ys, s=14, color=colour, marker=marker, alpha=0.25, linewidths=0)
            # Means per fleet size, joined in fleet-size order, marker size by fleet size.
            mx, my, ms = [], [], []
            for r in sizes:
                poes = [t["poe_avg"] for t in groups[(name, r)] if not math.isnan(t["poe_avg"])]
                if not poes:
                    continue
                mx.append(sum(poes) / len(poes))
                my.append(sum(t["throughput"] for t in groups[(name, r)]) / len(groups[(name, r)]))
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
    axes[0].set_ylabel(throughput_label(trials))
    # Legend markers of one size (the plotted ones grow with the fleet size).
    from matplotlib.lines import Line2D
    present = {t["planner"] for t in trials if not math.isnan(t["poe_avg"])}
    proxies = {label: Line2D([], [], color=colour, marker=marker, linestyle="", markersize=8)
               for name, label, colour, marker in styles if name in present}
    legend_below(fig, axes, 4, proxies)
    fig.text(0.99, 0.01, "numbers: fleet size; large markers: mean over seeds; faint: trials",
             ha="right", va="bottom", fontsize=7, color="#555555")
    fig.tight_layout()
    save(fig, out_dir, "fig_throughput_vs_poe")
    plt.close(fig)


def fig_poe_distribution(plt, trials, maps, styles, out_dir):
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


def fig_throughput_vs_robots(plt, trials, maps, styles, out_dir):
    fig, axes = make_axes(plt, maps, 7.5, 5.0)
    n_styles = len(styles)
    for ax, mp in zip(axes, maps):
        groups = grouped(trials, mp)
        all_sizes = sorted({r for (_, r) in groups})
        for k, (name, label, colour, marker) in enumerate(styles):
            sizes = sorted(r for (p, r) in groups if p == name)
            if not sizes:
                continue
            # Small horizontal offsets keep overlapping error bars apart.
            dx = 0.06 * (k - (n_styles - 1) / 2.0)
            xs, ys, es = [], [], []
            for r in sizes:
                m, ci = mean_ci([t["throughput"] for t in groups[(name, r)]])
                xs.append(r + dx)
                ys.append(m)
                es.append(0.0 if ci is None else ci)
            ax.errorbar(xs, ys, yerr=es, color=colour, marker=marker, markersize=6,
                        linewidth=1.4, capsize=3, elinewidth=1.0, label=label)
        ax.set_xticks(all_sizes)
        ax.set_xlabel("Fleet size (robots)")
        ax.grid(True, alpha=0.3)
        title(fig, ax, "Total throughput vs fleet size", maps, mp)
    axes[0].set_ylabel(throughput_label(trials))
    axes[0].set_ylim(bottom=0)
    legend_below(fig, axes, 4)
    fig.text(0.99, 0.01, "mean over seeds, error bars: 95% CI (Student t)", ha="right",
             va="bottom", fontsize=7, color="#555555")
    fig.tight_layout()
    save(fig, out_dir, "fig_throughput_vs_robots")
    plt.close(fig)


def main(argv):
    if len(argv) != 3 or argv[1] in ("-h", "--help"):
        print("usage: /usr/bin/python3 plot_figures.py TRIALS_CSV OUT_DIR", file=sys.stderr)
        return 2
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        print("plot_figures.py: matplotlib is not installed for %s (apt-get install -y "
              "python3-matplotlib): %s" % (sys.executable, e), file=sys.stderr)
        return 3
    csv_path, out_dir = argv[1], argv[2]
    try:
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
    maps = sorted({t["map"] for t in trials})
    styles = planner_styles({t["planner"] for t in trials})
    fig_throughput_vs_poe(plt, trials, maps, styles, out_dir)
    fig_poe_distribution(plt, trials, maps, styles, out_dir)
    fig_throughput_vs_robots(plt, trials, maps, styles, out_dir)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
