#!/usr/bin/python3
"""Draw a tmap2 topological map to a PNG: nodes as dots, edges as segments coloured by action.

Usage: /usr/bin/python3 scripts/draw_map.py MAP.tmap2 OUT.png [--title TEXT] [--labels]
       [--zoom XMIN XMAX YMIN YMAX]

Needs Debian's python3-yaml and python3-matplotlib (apt-get install python3-yaml
python3-matplotlib). Reads only what it draws: node names, positions, tags and the edges'
target node and action.
"""

import argparse
import sys

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.patches  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
import yaml  # noqa: E402

ACTION_COLOURS = {"row_traversal": "tab:green", "move_base": "tab:blue"}
OTHER_COLOUR = "tab:gray"
TAG_COLOURS = {"packhouse": "tab:red", "road": "tab:orange", "headland": "tab:blue",
               "row": "tab:green"}


def load(path):
    try:
        loader = yaml.CSafeLoader
    except AttributeError:
        loader = yaml.SafeLoader
    with open(path, encoding="utf-8") as f:
        doc = yaml.load(f, Loader=loader)
    if not isinstance(doc, dict) or not isinstance(doc.get("nodes"), list):
        raise ValueError(f"{path}: not a tmap2 map (no 'nodes' list)")
    nodes = {}
    edges = []
    for item in doc["nodes"]:
        node = item["node"]
        pos = node["pose"]["position"]
        tags = (item.get("meta") or {}).get("tag") or []
        if isinstance(tags, str):
            tags = [tags]
        nodes[node["name"]] = (float(pos["x"]), float(pos["y"]), list(tags))
        for e in node.get("edges") or []:
            edges.append((node["name"], e["node"], e.get("action", "move_base")))
    return doc.get("name", path), nodes, edges


def segments_by_action(nodes, edges):
    by_action = {}
    seen = set()
    for a, b, action in edges:
        key = (min(a, b), max(a, b), action)
        if key in seen or a not in nodes or b not in nodes:
            continue  # draw each two-way pair once; skip edges to unknown nodes
        seen.add(key)
        by_action.setdefault(action, []).append(
            [(nodes[a][0], nodes[a][1]), (nodes[b][0], nodes[b][1])])
    return by_action


def node_colour(tags):
    for tag, c in TAG_COLOURS.items():
        if tag in tags:
            return c
    return "black"


def draw_panel(ax, nodes, by_action, limits=None, labels=False):
    for action, segments in sorted(by_action.items()):
        ax.add_collection(LineCollection(segments, colors=ACTION_COLOURS.get(action, OTHER_COLOUR),
                                         linewidths=0.8, label=f"{action} ({len(segments)})"))
    shown = {n: p for n, p in nodes.items()
             if limits is None or (limits[0] <= p[0] <= limits[1] and limits[2] <= p[1] <= limits[3])}
    ax.scatter([p[0] for p in shown.values()], [p[1] for p in shown.values()],
               s=4 if limits is None else 12, c=[node_colour(p[2]) for p in shown.values()],
               zorder=3)
    for n, (x, y, tags) in shown.items():
        if labels or "packhouse" in tags:
            ax.annotate(n, (x, y), textcoords="offset points", xytext=(3, 3), fontsize=6,
                        rotation=45 if labels else 0)
    ax.set_aspect("equal")
    if limits is None:
        ax.autoscale()
    else:
        ax.set_xlim(limits[0], limits[1])
        ax.set_ylim(limits[2], limits[3])
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")


def draw(path, out, title=None, labels=False, zoom=None):
    name, nodes, edges = load(path)
    by_action = segments_by_action(nodes, edges)
    panels = 1 if zoom is None else 2
    fig, axes = plt.subplots(1, panels, figsize=(6.0 if panels == 1 else 13.0, 10.0), squeeze=False,
                             gridspec_kw={"width_ratios": [1.0, 2.6][:panels]})
    draw_panel(axes[0][0], nodes, by_action, labels=labels and zoom is None)
    axes[0][0].legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8)
    axes[0][0].set_title("whole map", fontsize=10)
    if zoom is not None:
        x0, x1, y0, y1 = zoom
        axes[0][0].add_patch(matplotlib.patches.Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False,
                                                          edgecolor="tab:red", linewidth=0.8))
        draw_panel(axes[0][1], nodes, by_action, limits=zoom, labels=labels)
        axes[0][1].set_title(f"detail: x {x0:g}..{x1:g} m, y {y0:g}..{y1:g} m", fontsize=10)
    fig.suptitle(title or f"{name}: {len(nodes)} nodes, {len(edges)} directed edges", fontsize=11)
    fig.tight_layout()
    fig.savefig(out, dpi=150)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("map", help="tmap2 file")
    ap.add_argument("out", help="PNG to write")
    ap.add_argument("--title", help="plot title (default: the map name and its size)")
    ap.add_argument("--labels", action="store_true",
                    help="label every node with its name (only in the detail panel with --zoom)")
    ap.add_argument("--zoom", nargs=4, type=float, metavar=("XMIN", "XMAX", "YMIN", "YMAX"),
                    help="add a detail panel of this window (metres)")
    args = ap.parse_args(argv)
    try:
        draw(args.map, args.out, args.title, args.labels, args.zoom)
    except (OSError, ValueError, KeyError, yaml.YAMLError) as e:
        print(f"draw_map: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
