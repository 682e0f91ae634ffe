#!/usr/bin/env python3
"""Liveness of one run from its trace (mrpp-trace/1): the longest a robot went without getting
closer to its goal (the best route distance to the goal over the map in the header, measured at
every arrival, not improved), and the longest a task stayed open (given -> completed, or -> the
end of the run). Prints one line; exit 1 when either exceeds the limits (default 600 s, 1800 s).

Usage: scripts/trace_liveness.py TRACE [NO_PROGRESS_LIMIT_S] [TASK_AGE_LIMIT_S]
"""
import heapq
import json
import sys

path = sys.argv[1]
no_progress_limit = float(sys.argv[2]) if len(sys.argv) > 2 else 600.0
task_age_limit = float(sys.argv[3]) if len(sys.argv) > 3 else 1800.0
lines = open(path)
header = json.loads(next(lines))
into = {}  # node -> [(from, length)]: reverse edges, for distances to a goal
for e in header["map"]["edges"]:
    into.setdefault(e["to"], []).append((e["from"], e["length"]))
dist_cache = {}


def dist_to(goal):
    if goal not in dist_cache:
        d = {goal: 0.0}
        q = [(0.0, goal)]
        while q:
            du, u = heapq.heappop(q)
            if du > d[u]:
                continue
            for v, w in into.get(u, []):
                if du + w < d.get(v, float("inf")):
                    d[v] = du + w
                    heapq.heappush(q, (du + w, v))
        dist_cache[goal] = d
    return dist_cache[goal]


duration = header["duration"]
task = {}  # robot -> (goal, given at, best distance, last improvement time)
longest_no_progress = (0.0, None)
longest_task = (0.0, None)
last_t = 0.0
for line in lines:
    ev = json.loads(line)
    t = ev.get("t", last_t)
    last_t = t
    kind = ev["type"]
    if kind == "task":
        task[ev["robot"]] = [ev["goal"], t, dist_to(ev["goal"]).get(ev["start"], 0.0), t]
    elif kind == "arrive" and ev["robot"] in task:
        s = task[ev["robot"]]
        d = dist_to(s[0]).get(ev["node"], float("inf"))
        if d < s[2] - 1e-9:
            if t - s[3] > longest_no_progress[0]:
                longest_no_progress = (t - s[3], ev["robot"])
            s[2], s[3] = d, t
    elif kind == "complete" and ev["robot"] in task:
        s = task.pop(ev["robot"])
        if t - s[1] > longest_task[0]:
            longest_task = (t - s[1], ev["robot"])
for robot, s in task.items():  # still open at the end
    if duration - s[3] > longest_no_progress[0]:
        longest_no_progress = (duration - s[3], robot)
    if duration - s[1] > longest_task[0]:
        longest_task = (duration - s[1], robot)
ok = longest_no_progress[0] <= no_progress_limit and longest_task[0] <= task_age_limit
print(f"{path}: longest without progress {longest_no_progress[0]:.0f} s ({longest_no_progress[1]}), "
      f"longest task open {longest_task[0]:.0f} s ({longest_task[1]}): {'ok' if ok else 'EXCEEDED'}")
sys.exit(0 if ok else 1)
