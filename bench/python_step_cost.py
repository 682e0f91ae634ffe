#!/usr/bin/python3
"""What a Coordinator.plan() call costs from Python, against the planner's own time.

    /usr/bin/python3 bench/python_step_cost.py [--build build] [--map FILE] [--planner NAME]
        [--robots N] [--duration S] [--seed N]

Runs `mrpp simulate --trace-timing` once, then replays its trace into an mrpp.Coordinator (as
python/tests/test_coordinator.py does) and times every plan() call around it. Prints the
median of those calls against the median of the trace's wall_us (the planner alone, inside
the simulator): the difference is what the step API adds per planning instance (views, plan
checks, trace fields, the GIL and the conversion to Python).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--build", default=str(ROOT / "build"), help="build folder (default: build)")
    ap.add_argument("--map", default=str(ROOT / "data/maps/clockhouse_transportation_rowtagged.tmap2"))
    ap.add_argument("--planner", default="fragment-space-time")
    ap.add_argument("--robots", type=int, default=10)
    ap.add_argument("--duration", type=float, default=3600.0)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    sys.path.insert(0, os.path.join(a.build, "python"))
    import mrpp

    with tempfile.TemporaryDirectory() as tmp:
        trace_path = Path(tmp) / "run.jsonl"
        subprocess.run(
            [os.path.join(a.build, "mrpp"), "simulate", "--map", a.map, "--planner", a.planner,
             "--robots", str(a.robots), "--duration", str(a.duration), "--seed", str(a.seed),
             "--trace", str(trace_path), "--trace-timing"],
            check=True, stdout=subprocess.DEVNULL)
        lines = trace_path.read_bytes().splitlines()

    coord = mrpp.Coordinator(mrpp.load_map(a.map), a.planner, robots=a.robots)
    for r in json.loads(lines[0])["robots"]:
        coord.update(r["name"], at_node=r["start"], time=0)
    step_us, planner_us = [], []
    for raw in lines[1:-1]:
        e = json.loads(raw)
        kind, t = e["type"], e["t"]
        if kind == "task":
            coord.set_goal(e["robot"], e["goal"], t)
        elif kind == "depart":
            coord.update(e["robot"], on_edge=(e["from"], e["to"]), time=t)
        elif kind == "arrive":
            coord.update(e["robot"], at_node=e["node"], time=t)
        elif kind == "complete":
            coord.clear_goal(e["robot"])
        elif kind == "plan":
            start = time.perf_counter()
            coord.plan(t)
            step_us.append((time.perf_counter() - start) * 1e6)
            planner_us.append(e["wall_us"])
    step, planner = statistics.median(step_us), statistics.median(planner_us)
    print(f"{len(step_us)} planning instances ({a.planner}, {a.robots} robots)")
    print(f"median Coordinator.plan() from Python {step:.1f} us, planner in mrpp simulate "
          f"{planner:.1f} us, difference {step - planner:.1f} us")
    return 0


if __name__ == "__main__":
    sys.exit(main())
