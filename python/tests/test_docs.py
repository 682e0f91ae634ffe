"""docs/python.md: its Python code runs as written, from the repository root's point of view."""

import re
import subprocess
import sys

from support import SOURCE_DIR

DOC = SOURCE_DIR / "docs/python.md"


def code_blocks():
    return re.findall(r"^```python\n(.*?)^```$", DOC.read_text(), re.M | re.S)


def test_the_worked_example_runs_and_draws_its_figure(tmp_path):
    blocks = code_blocks()
    assert len(blocks) == 6
    # Run where the relative data/ path resolves, writing only into tmp_path.
    (tmp_path / "data").symlink_to(SOURCE_DIR / "data")
    (tmp_path / "example.py").write_text("\n".join(blocks))
    r = subprocess.run([sys.executable, "example.py"], cwd=tmp_path, capture_output=True,
                       text=True, timeout=900)
    assert r.returncode == 0, r.stderr
    png = (tmp_path / "clockhouse_throughput.png").read_bytes()
    assert png.startswith(b"\x89PNG\r\n\x1a\n") and len(png) > 10_000
    lines = r.stdout.splitlines()
    assert lines[0].startswith("<mrpp.Map 'clockhouse_transportation'")
    assert re.fullmatch(r"\d+ tasks; \d+ trace events; \d+ departures", lines[1])
    trace = (tmp_path / "clockhouse.jsonl").read_bytes()
    from support import check_trace

    check_trace(trace)
    assert re.fullmatch(r"\d+ nodes, [0-9.]+ m, [0-9.]+ s", lines[2])
    assert re.fullmatch(r"\(\d+, 2\) \(\d+, 2\)", lines[3])
    assert "fragment-space-time" in r.stdout and "pp-name" in r.stdout
    # Execution noise: the same seed and noise twice (asserted in the block), and its cost.
    noise_line = r"delay-p=0\.05,\S* - \d+ delays, \d+ s lost; \d+ breakdowns in the trace"
    assert any(re.fullmatch(noise_line, line) for line in lines), r.stdout
    paired = [line for line in lines if line.startswith("clockhouse_transportation")]
    assert len(paired) == 6 and sum("@delay-p=0.2" in line for line in paired) == 2, paired
    # The step API's toy executor brings every robot to its goal.
    assert re.fullmatch(r"3 of 3 robots at their goals by t = \d+ s after \d+ plans", lines[-1])
