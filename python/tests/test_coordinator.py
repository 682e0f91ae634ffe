"""The step API (mrpp.Coordinator): a simulation replayed through it plans exactly what
`mrpp simulate` planned; positions, goals and plans by hand; bad input; the GIL."""

import json
import re
import threading
import time

import pytest

import mrpp
from support import CLOCKHOUSE, ascii_map, cli, write_ascii_map

PLANNERS = [p.name for p in mrpp.planners()]
PLAN_LINE = re.compile(rb'^\{"type":"plan","t":[^,}]+(.*)\}$')


def replay(trace: bytes, farm: mrpp.Map, planner: str) -> int:
    """Feeds a trace's events into a Coordinator in a Python loop, as a fleet's own loop
    would: start nodes, departures, arrivals and tasks; at every plan event it plans and
    must release what the simulator released, with the same trace fields byte for byte.
    Returns how many plan events it checked."""
    lines = trace.splitlines()
    header = json.loads(lines[0])
    robots = header["robots"]
    fleet = [{k: r[k] for k in ("name", "speed", "width", "type", "attributes")} for r in robots]
    coord = mrpp.Coordinator(farm, planner, fleet=fleet)
    for r in robots:
        coord.update(r["name"], at_node=r["start"], time=0)
    released = {r["name"]: [] for r in robots}  # carried forward, as the viewer does
    plans = 0
    for raw in lines[1:-1]:
        e = json.loads(raw)
        kind, t = e["type"], e["t"]
        if kind == "task":
            coord.set_goal(e["robot"], e["goal"], t)
            s = coord.state(e["robot"])
            assert (s.at, s.optimal_length) == (e["start"], e["optimal"]), raw
        elif kind == "depart":
            coord.update(e["robot"], on_edge=(e["from"], e["to"]), time=t)
        elif kind == "arrive":
            coord.update(e["robot"], at_node=e["node"], time=t)
        elif kind == "complete":
            coord.clear_goal(e["robot"])  # a new task event follows when there is a free goal
        elif kind == "plan":
            plan = coord.plan(t)
            match = PLAN_LINE.match(raw)
            assert match, raw
            assert plan.trace_fields.encode() == match.group(1), f"plan at t={t}"
            released.update(e.get("fragments", {}))
            assert plan.released == released, f"plan at t={t}"
            assert plan.critical == e.get("critical", [])
            assert plan.deferrals == e.get("deferrals", {})
            assert [[d.kind, list(d.robots), d.resolution or "none"] for d in plan.deadlocks] \
                == [[d["kind"], d["robots"], d["resolution"]] for d in e.get("deadlocks", [])]
            plans += 1
        else:
            assert kind == "collision" and planner == "naive", raw
    return plans


@pytest.mark.parametrize("planner", PLANNERS)
@pytest.mark.parametrize("where", ["default", "clockhouse"])
def test_a_simulation_replayed_through_the_step_api_plans_as_mrpp_simulate(
        tmp_path, where, planner):
    trace_file = tmp_path / "run.jsonl"
    args = ["simulate", "--planner", planner, "--robots", 10, "--duration", 3600, "--seed", 1,
            "--trace", trace_file]
    if where == "clockhouse":
        args += ["--map", CLOCKHOUSE]
    cli(*args)
    trace = trace_file.read_bytes()
    farm = mrpp.load_map(CLOCKHOUSE) if where == "clockhouse" else mrpp.default_map()
    plans = replay(trace, farm, planner)
    assert plans == json.loads(trace.splitlines()[-1])["plan_calls"]
    assert plans > 3000


@pytest.mark.parametrize("planner", ["fragment-space-time", "pbs", "pp-task-start"])
def test_a_mixed_fleet_replays_too(tmp_path, planner):
    fleet = tmp_path / "fleet.yaml"
    fleet.write_text("""
- {name: slow0, speed: 0.5, type: tractor}
- {name: slow1, speed: 0.5, type: tractor}
- {name: fast0, speed: 1.2}
- {name: fast1, speed: 1.2}
- {name: picker, speed: 0.8, attributes: [small]}
- {name: plain}
""")
    trace_file = tmp_path / "run.jsonl"
    cli("simulate", "--planner", planner, "--fleet", fleet, "--map", CLOCKHOUSE,
        "--duration", 300, "--seed", 3, "--trace", trace_file)
    assert replay(trace_file.read_bytes(), mrpp.load_map(CLOCKHOUSE), planner) > 100


def test_replay_catches_a_different_run(tmp_path):
    # The replay is a real check: a PP run's events fed to PBS do not give PP's plans.
    trace_file = tmp_path / "run.jsonl"
    cli("simulate", "--planner", "pp-name", "--robots", 10, "--duration", 120,
        "--trace", trace_file)
    with pytest.raises(AssertionError):
        replay(trace_file.read_bytes(), mrpp.default_map(), "pbs")


CORRIDOR = """
a1---a2---a3---a4
     |    |
     b2---b3
"""


@pytest.fixture
def corridor(tmp_path):
    """The corridor a1..a4 with a side row b2-b3 for pickers only."""
    data = json.loads(ascii_map("corridor", CORRIDOR))
    for n in data["nodes"]:
        for e in n["node"]["edges"]:
            if "b" in n["node"]["name"] + e["node"]:
                e["restrictions_planning"] = "picker"
    path = tmp_path / "corridor.tmap2"
    path.write_text(json.dumps(data))
    return mrpp.load_map(path)


def test_positions_goals_and_released_nodes_by_hand(corridor):
    coord = mrpp.Coordinator(corridor, "pp-name", fleet=[{"name": "r0", "type": "picker"},
                                                          {"name": "r1"}])
    assert coord.robots == ("r0", "r1") and coord.planner == "pp-name"
    assert coord.map is corridor
    coord.update("r0", at_node="a1", time=0.0)
    coord.update(1, at_node="a4", time=0.0)
    coord.set_goal("r0", "b3", 0.0)
    plan = coord.plan(0.0)
    assert plan.released["r0"][0] == "a1" and plan.released["r0"][-1] == "b3"
    assert plan.released["r1"] == []
    state = coord.state("r0")
    assert state.goal == "b3" and state.planned_for_task and state.optimal_length == 14.0  # 5 + 4 + 5 m
    # On its way along a1 -> a2 it plans from a2.
    coord.update("r0", on_edge=("a1", "a2"), time=0.5, remaining=4.0)
    state = coord.state(0)
    assert (state.at, state.leaving, state.arrival) == ("a2", "a1", 4.5)
    assert coord.plan(1.0).released["r0"][0] == "a2"
    coord.update("r0", at_node="a2", time=4.5)
    coord.set_goal("r0", None, 4.5)
    assert coord.state("r0").goal is None
    assert coord.plan(5.0).released["r0"] == []


def test_a_robot_standing_through_instances_is_waiting(corridor):
    coord = mrpp.Coordinator(corridor, "pp-name", fleet=[{"name": "solo", "start": "a1"}])
    assert coord.state("solo").at == "a1"
    coord.set_goal("solo", "a4", 0)
    coord.plan(0)
    assert coord.state("solo").waiting_since is None
    coord.plan(1)  # it did not leave
    assert coord.state("solo").waiting_since == 0.0
    coord.update("solo", on_edge=("a1", "a2"), time=1.5)
    assert coord.state("solo").waiting_since is None


@pytest.mark.parametrize("call, error, message", [
    (lambda c: c.update("r7", at_node="a1", time=0), mrpp.UnknownNameError,
     "no robot named 'r7' (robots: r0, r1)"),
    (lambda c: c.update(5, at_node="a1", time=0), mrpp.UnknownNameError,
     "no robot number 5 (the fleet has 2 robots)"),
    (lambda c: c.update("r0", at_node="zz", time=0), mrpp.UnknownNameError,
     "map 'corridor': no node named 'zz'"),
    (lambda c: c.update("r0", on_edge=("a1", "a3"), time=0), mrpp.UnknownNameError,
     "robot 'r0': map 'corridor' has no edge 'a1' -> 'a3'"),
    (lambda c: c.update("r1", on_edge=("a2", "b2"), time=0), mrpp.ConfigError,
     "robot 'r1' (type 'default', width 0 m) may not use edge 'a2' -> 'b2'"),
    (lambda c: c.update("r0", at_node="a1", on_edge=("a1", "a2"), time=0), mrpp.ConfigError,
     "give at_node or on_edge (not both)"),
    (lambda c: c.update("r0", time=0), mrpp.ConfigError, "give at_node or on_edge (not both)"),
    (lambda c: c.update("r0", at_node="a1", time=0, remaining=2), mrpp.ConfigError,
     "remaining and remaining_length go with on_edge only"),
    (lambda c: c.update("r0", on_edge=("a1", "a2"), time=0, remaining=-1), mrpp.ConfigError,
     "robot 'r0': remaining time must be a non-negative number, got -1"),
    (lambda c: c.update("r0", at_node="a1", time=float("nan")), mrpp.ConfigError,
     "time must be a non-negative number of seconds, got nan"),
    (lambda c: c.set_goal("r0", "a4", 0), mrpp.ConfigError,
     "robot 'r0' has no position yet: report where it is first"),
    (lambda c: c.plan(0), mrpp.ConfigError,
     "robot 'r0' has no position yet: report where it is first"),
])
def test_bad_input_raises_one_line_errors(corridor, call, error, message):
    coord = mrpp.Coordinator(corridor, "fragment-space-time",
                             fleet=[{"name": "r0", "type": "picker"}, {"name": "r1"}])
    with pytest.raises(error) as info:
        call(coord)
    assert str(info.value) == message


def test_bad_goals_and_positions(tmp_path):
    farm = mrpp.load_map(write_ascii_map(tmp_path, "two", "a---b---c\n\nd---e"))
    coord = mrpp.Coordinator(farm, "pp-name", robots=2)
    coord.update("r0", at_node="a", time=0)
    coord.update("r1", at_node="a", time=0)
    with pytest.raises(mrpp.ConfigError, match="^robot 'r0' cannot reach goal 'e' from 'a'$"):
        coord.set_goal("r0", "e", 0)
    with pytest.raises(mrpp.ConfigError, match="^robot 'r0' is already at goal 'a'$"):
        coord.set_goal("r0", "a", 0)
    with pytest.raises(mrpp.ConfigError, match="^robots 'r0' and 'r1' both hold node 'a'$"):
        coord.plan(0)
    coord.update("r1", at_node="c", time=0)
    coord.plan(3)
    with pytest.raises(mrpp.ConfigError,
                       match=r"^planning time 2 is before the previous planning time 3$"):
        coord.plan(2)


def test_bad_configurations_are_the_simulator_s(corridor):
    with pytest.raises(mrpp.UnknownNameError, match="^unknown planner 'fp'"):
        mrpp.Coordinator(corridor, "fp", robots=1)
    with pytest.raises(mrpp.ConfigError, match="^robot 'r0' cannot reach goal 'b2' from 'a1'$"):
        c = mrpp.Coordinator(corridor, "pbs", fleet=[{"name": "r0", "start": "a1"}])
        c.set_goal("r0", "b2", 0)
    with pytest.raises(mrpp.UnknownNameError,
                       match="^robot 'x': start node 'zz' is not on map 'corridor'$"):
        mrpp.Coordinator(corridor, fleet=[{"name": "x", "start": "zz"}])
    with pytest.raises(mrpp.ConfigError):
        mrpp.Coordinator(corridor, "pp-name", robots=1, params={"no_such": 1})
    for bad_edge in ("a1", ("a1",), 7):
        with pytest.raises(TypeError, match=r"^on_edge must be a pair of node names \(a, b\)$"):
            mrpp.Coordinator(corridor, robots=1).update("r0", on_edge=bad_edge, time=0)
    with pytest.raises(TypeError):
        mrpp.Coordinator(corridor, robots=1).update("r0", at_node="a1", time="now")


def test_plan_releases_the_gil():
    # A big instance: 150 robots on a large generated farm, every one with a far goal.
    farm = mrpp.generate_polytunnel(tunnels=10, rows_per_tunnel=12, nodes_per_row=12)
    nodes = [n.name for n in farm.nodes]
    coord = mrpp.Coordinator(farm, "pbs", robots=150)
    for i in range(150):
        coord.update(i, at_node=nodes[i], time=0)
        coord.set_goal(i, nodes[-1 - i], 0)
    span, samples = {}, []

    def worker():
        span["start"] = time.perf_counter()
        k = 0  # the robots stand still: every instance plans them all again
        while k < 20 or time.perf_counter() - span["start"] < 0.3:  # long enough to sample
            coord.plan(k)
            k += 1
        span["end"] = time.perf_counter()

    t = threading.Thread(target=worker)
    t.start()
    while t.is_alive():
        samples.append(time.perf_counter())
    t.join()
    a, b = span["start"], span["end"]
    lo, hi = a + 0.4 * (b - a), a + 0.6 * (b - a)
    assert sum(lo <= s <= hi for s in samples) > 100
