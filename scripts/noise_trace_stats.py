#!/usr/bin/python3
"""Why throughput moved under noise, read from traces: per trace, the completed tasks, their
mean optimal and executed length (m), the metres of completed tasks (sum of optimal), the
distance driven for them, waiting share, deadlocks and deferrals, and the noise summary.

usage: scripts/noise_trace_stats.py TRACE.jsonl...
"""
import json
import sys

for path in sys.argv[1:]:
    with open(path) as f:
        ev = [json.loads(line) for line in f]
    summary = ev[-1]
    done = [e for e in ev if e["type"] == "complete"]
    plans = [e for e in ev if e["type"] == "plan"]
    opt = sum(e["optimal"] for e in done)
    exe = sum(e["executed"] for e in done)
    n = max(len(done), 1)
    noise = summary.get("noise", {})
    print(f"{path}: tasks {summary['throughput']}, mean optimal {opt / n:.1f} m, "
          f"mean executed {exe / n:.1f} m, task metres {opt:.0f}, driven for them {exe:.0f} m, "
          f"waiting share {summary['waiting_share']:.3f}, "
          f"deadlocks {sum(len(e.get('deadlocks', [])) for e in plans)}, "
          f"deferrals {sum(len(e.get('deferrals', {})) for e in plans)}, "
          f"delay time {noise.get('delay_time_s', 0):.0f} s, "
          f"late waits {noise.get('late_wait_s', 0):.0f} s")
