"""bench/python_vs_cli.py and bench/python_step_cost.py keep working (a smoke run; its timings are not judged here)."""

import re
import subprocess
import sys
from pathlib import Path

import mrpp
from support import SOURCE_DIR


def test_the_benchmark_runs_both_and_compares_the_same_run():
    build = Path(mrpp.__file__).resolve().parent.parent.parent
    out = subprocess.run(
        [sys.executable, str(SOURCE_DIR / "bench/python_vs_cli.py"), "--build", str(build),
         "--repeats", "2", "--duration", "120", "--robots", "5"],
        capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    assert "same metrics: yes" in out.stdout
    for what in ("CPU, whole run", "wall, simulation alone"):
        assert re.search(rf"^{what}.*CLI +[0-9.]+ s +module +[0-9.]+ s +ratio [0-9.]+$",
                         out.stdout, re.M), out.stdout


def test_the_step_cost_benchmark_replays_a_run():
    build = Path(mrpp.__file__).resolve().parent.parent.parent
    out = subprocess.run(
        [sys.executable, str(SOURCE_DIR / "bench/python_step_cost.py"), "--build", str(build),
         "--duration", "120", "--robots", "5"],
        capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    assert re.search(r"^median Coordinator.plan\(\) from Python [0-9.]+ us, planner in mrpp "
                     r"simulate [0-9.]+ us, difference -?[0-9.]+ us$", out.stdout, re.M), out.stdout
