#!/usr/bin/python3
"""The Python module's simulate() against `mrpp simulate`: the same run, timed both ways.

    /usr/bin/python3 bench/python_vs_cli.py [--build build] [--map FILE] [--planner NAME]
        [--robots N] [--duration S] [--seed N] [--repeats K]

Each repeat runs the CLI (a process: start-up, map loading, the simulation, the metrics file)
and the module (load_map + simulate in this process), alternating which goes first. It prints
the medians of
  * CPU time of the whole run: the CLI process (user + sys) against load_map + simulate here;
  * wall time of the simulation alone: the CLI's own "wall time" line against simulate();
and their ratios (module / CLI). The binding converts only the configuration and the result,
never an event, so both ratios should be close to 1. Both runs must report the same metrics.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import resource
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
    ap.add_argument("--robots", type=int, default=20)
    ap.add_argument("--duration", type=float, default=4 * 3600.0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--repeats", type=int, default=11)
    a = ap.parse_args()

    build = Path(a.build).resolve()
    sys.path.insert(0, str(build / "python"))
    import mrpp

    binary = build / "mrpp"
    run = ["simulate", "--map", a.map, "--planner", a.planner, "--robots", str(a.robots),
           "--duration", str(a.duration), "--seed", str(a.seed)]

    def untimed(m: dict) -> dict:
        return {k: v for k, v in m.items() if not k.startswith("plan_wall_us")}

    cli_cpu, cli_sim, py_cpu, py_sim = [], [], [], []
    same = True
    with tempfile.TemporaryDirectory() as tmp:
        metrics_file = os.path.join(tmp, "metrics.json")

        def time_cli() -> dict:
            before = resource.getrusage(resource.RUSAGE_CHILDREN)
            out = subprocess.run([str(binary), *run, "--metrics-json", metrics_file],
                                 capture_output=True, text=True, check=True).stdout
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
            cli_cpu.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
            cli_sim.append(float(re.search(r"^wall time\s+([0-9.]+) s", out, re.M).group(1)))
            with open(metrics_file) as f:
                return json.load(f)

        def time_module() -> dict:
            cpu = time.process_time()
            farm = mrpp.load_map(a.map)
            wall = time.perf_counter()
            metrics = mrpp.simulate(farm, a.planner, robots=a.robots, duration=a.duration,
                                    seed=a.seed)
            py_sim.append(time.perf_counter() - wall)
            py_cpu.append(time.process_time() - cpu)
            return metrics

        for i in range(a.repeats):
            first, second = (time_cli, time_module) if i % 2 == 0 else (time_module, time_cli)
            x, y = first(), second()
            same = same and untimed(x) == untimed(y)

    def line(what: str, cli: list[float], py: list[float]) -> None:
        c, p = statistics.median(cli), statistics.median(py)
        print(f"{what:<34} CLI {c:9.4f} s   module {p:9.4f} s   ratio {p / c:.3f}")

    print(f"run: {' '.join(run)}  ({a.repeats} repeats, medians)")
    line("CPU, whole run (process / load+sim)", cli_cpu, py_cpu)
    line("wall, simulation alone", cli_sim, py_sim)
    print(f"same metrics: {'yes' if same else 'NO'}")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
