"""Shared helpers of the Python tests: the CLI, tiny ASCII maps and the trace validator."""

from __future__ import annotations

import json
import os
import re
import subprocess
from pathlib import Path
from typing import Optional

import mrpp_trace_check

SOURCE_DIR = Path(os.environ["MRPP_SOURCE_DIR"])
MRPP_BINARY = os.environ["MRPP_BINARY"]
CLOCKHOUSE = SOURCE_DIR / "data/maps/clockhouse_transportation_rowtagged.tmap2"
RISEHOLME = SOURCE_DIR / "data/maps/riseholme.tmap2"
MAZE = SOURCE_DIR / "data/maps/maze-32-32-2.map"


def cli(*args: object, check: bool = True) -> subprocess.CompletedProcess:
    """Runs the mrpp binary of this build; ``check``: it must exit 0."""
    r = subprocess.run(
        [MRPP_BINARY, *map(str, args)], capture_output=True, text=True, timeout=900
    )
    if check and r.returncode != 0:
        raise AssertionError(f"mrpp {' '.join(map(str, args))} failed: {r.stderr}")
    return r


def cli_error(*args: object) -> str:
    """The one error line of a CLI run that must fail with exit 2 (without 'mrpp: ')."""
    r = cli(*args, check=False)
    assert r.returncode == 2, (r.returncode, r.stderr)
    lines = r.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("mrpp: "), r.stderr
    return lines[0][len("mrpp: ") :]


_NAME = re.compile(r"[A-Za-z0-9_]")


def ascii_map(name: str, picture: str) -> str:
    """A tiny map drawn in ASCII, as tmap2 text (the convention of tests/support/ascii_map.hpp).

    Nodes are runs of letters, digits and '_', at x = column of their first character, y =
    -2 * line (metres). '-' runs join the nodes left and right both ways; a run ending in '>'
    (or starting with '<') is one way. '|' runs join the nodes above and below both ways.
    Every edge has max_speed 1 m/s and the straight-line length.
    """
    lines = picture.strip("\n").splitlines()

    def at(li: int, c: int) -> str:
        return lines[li][c] if 0 <= li < len(lines) and 0 <= c < len(lines[li]) else " "

    def node_at(li: int, c: int) -> Optional[str]:
        if not _NAME.match(at(li, c)):
            return None
        b = c
        while b > 0 and _NAME.match(at(li, b - 1)):
            b -= 1
        e = c
        while _NAME.match(at(li, e + 1)):
            e += 1
        return lines[li][b : e + 1]

    poses: dict[str, tuple[float, float]] = {}
    edges: list[tuple[str, str]] = []
    for li, line in enumerate(lines):
        for c, ch in enumerate(line):
            if _NAME.match(ch) and (c == 0 or not _NAME.match(line[c - 1])):
                poses[node_at(li, c)] = (float(c), -2.0 * li)
            if ch in "-<" and c > 0 and _NAME.match(line[c - 1]):
                e = c
                while e < len(line) and line[e] in "-<>":
                    e += 1
                left, right = node_at(li, c - 1), node_at(li, e)
                assert right, f"dangling '-' run in line {li}"
                if line[e - 1] != "<" and ch != "<":
                    edges.append((left, right))
                if line[e - 1] != ">":
                    edges.append((right, left))
            if ch == "|" and li > 0 and node_at(li - 1, c):
                e = li
                while at(e, c) == "|":
                    e += 1
                top, bottom = node_at(li - 1, c), node_at(e, c)
                assert bottom, f"dangling '|' run in column {c}"
                edges += [(top, bottom), (bottom, top)]
    nodes = []
    for n, (x, y) in poses.items():
        out = [{"node": b, "edge_id": f"{a}_{b}", "properties": {"max_speed": 1.0}}
               for a, b in edges if a == n]
        nodes.append({"node": {"name": n, "pose": {"position": {"x": x, "y": y}}, "edges": out}})
    return json.dumps({"name": name, "nodes": nodes}, indent=1)


def write_ascii_map(folder: Path, name: str, picture: str) -> Path:
    path = folder / f"{name}.tmap2"
    path.write_text(ascii_map(name, picture))
    return path


def check_trace(data: bytes) -> dict:
    """The independent validator's verdict; fails the test on any violation."""
    report = mrpp_trace_check.validate(data.decode())
    assert report["violations"] == [], "\n".join(report["violations"][:20])
    return report


def without_timing(metrics: dict) -> dict:
    """Metrics without the wall-clock fields, which differ from run to run."""
    return {k: v for k, v in metrics.items() if not k.startswith("plan_wall_us")}
