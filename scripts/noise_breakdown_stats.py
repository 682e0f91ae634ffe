#!/usr/bin/python3
"""Where breakdowns cost more than the time robots stood broken, read from traces: tasks cut off
by a robot broken for good.

usage: scripts/noise_breakdown_stats.py TRACE.jsonl...

A permanently broken robot stays on its node until the end. A robot whose goal can no longer be
reached from where it stands without passing a node held by a robot broken for good (the map's
edges, breadth-first) is *cut off*: it waits for a way that never opens. Per trace this prints
the permanent failures (robot, time, node), the tasks that were cut off (given cut off, or cut
off later) and the robot-time robots spent cut off, as a share of the run's robot-time, beside
the time robots stood broken.
"""
import collections
import json
import sys


def reachable(adj, src, dst, blocked):
    if src == dst:
        return True
    if src in blocked or dst in blocked:
        return False
    seen = {src}
    todo = collections.deque([src])
    while todo:
        n = todo.popleft()
        for m in adj[n]:
            if m in seen or m in blocked:
                continue
            if m == dst:
                return True
            seen.add(m)
            todo.append(m)
    return False


def stats(path):
    with open(path) as f:
        ev = [json.loads(line) for line in f]
    head, summary = ev[0], ev[-1]
    adj = collections.defaultdict(list)
    for e in head["map"]["edges"]:
        adj[e["from"]].append(e["to"])
    end = head["duration"]
    robots = {r["name"]: r for r in head["robots"]}
    pos = {name: r["start"] for name, r in robots.items()}
    goal, cut_since = {}, {}
    blocked, failures = set(), []
    cut_tasks, cut_time = 0, 0.0

    def check(robot, t):
        nonlocal cut_tasks
        if robot not in goal or robot in cut_since:
            return
        if not reachable(adj, pos[robot], goal[robot], blocked - {pos[robot]}):
            cut_since[robot] = t
            cut_tasks += 1

    for e in ev[1:-1]:
        kind, t = e["type"], e.get("t", 0.0)
        if kind == "task":
            goal[e["robot"]] = e["goal"]
            check(e["robot"], t)
        elif kind == "arrive":
            pos[e["robot"]] = e["node"]
        elif kind in ("complete", "breakdown"):
            r = e["robot"]
            if r in cut_since:  # a way opened after all (or it broke down itself)
                cut_time += t - cut_since.pop(r)
            goal.pop(r, None)
            if kind == "breakdown" and e["permanent"]:
                blocked.add(e["node"])
                failures.append((r, round(t), e["node"]))
                for other in list(goal):
                    check(other, t)
    for r, since in cut_since.items():
        cut_time += end - since
    robot_s = len(robots) * end
    noise = summary.get("noise", {})
    print(f"{path}: tasks {summary['throughput']}, permanent failures {failures}, "
          f"tasks cut off {cut_tasks}, robot-time cut off {cut_time:.0f} s "
          f"({100 * cut_time / robot_s:.1f} %), robot-time broken "
          f"{noise.get('repair_time_s', 0):.0f} s "
          f"({100 * noise.get('repair_time_s', 0) / robot_s:.1f} %), "
          f"robots stuck at end {summary['robots_stuck_at_end']}")


for p in sys.argv[1:]:
    stats(p)
