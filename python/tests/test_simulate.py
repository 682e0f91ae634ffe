"""mrpp.simulate against `mrpp simulate`: metrics, traces byte for byte, fleets, errors, GIL."""

import json
import os
import threading
import time

import pytest

import mrpp
from support import (CLOCKHOUSE, RISEHOLME, check_trace, cli, cli_error, without_timing,
                     write_ascii_map)

RUNS = [  # (map, planner, robots, duration, seed, extra CLI args, params)
    (None, "fragment-space-time", 10, 900, 1, [], {}),
    (CLOCKHOUSE, "pp-name", 8, 600, 4, [], {}),
    (RISEHOLME, "pbs", 6, 600, 2, ["--param", "search=lifo"], {"search": "lifo"}),
    (None, "naive", 12, 300, 7, [], {}),
    (CLOCKHOUSE, "fragment-space-only", 5, 600, 3,
     ["--param", "deferral=false", "--param", "stall_timeout_s=30.5"],
     {"deferral": False, "stall_timeout_s": 30.5}),
]


def cli_run(tmp_path, m, planner, robots, duration, seed, extra):
    args = ["simulate", "--planner", planner, "--robots", robots, "--duration", duration,
            "--seed", seed, "--trace", tmp_path / "cli.jsonl",
            "--metrics-json", tmp_path / "cli.json", *extra]
    if m is not None:
        args += ["--map", m]
    cli(*args)
    return json.loads((tmp_path / "cli.json").read_text()), (tmp_path / "cli.jsonl").read_bytes()


@pytest.mark.parametrize("run", RUNS, ids=lambda r: r[1])
def test_simulate_is_mrpp_simulate(tmp_path, run):
    m, planner, robots, duration, seed, extra, params = run
    ref_metrics, ref_trace = cli_run(tmp_path, m, planner, robots, duration, seed, extra)
    report = check_trace(ref_trace)
    the_map = mrpp.load_map(m) if m is not None else None

    # trace=path: the same bytes in the file.
    metrics = mrpp.simulate(the_map, planner, robots=robots, duration=duration, seed=seed,
                            params=params, trace=tmp_path / "py.jsonl")
    assert (tmp_path / "py.jsonl").read_bytes() == ref_trace
    # The metrics are --metrics-json's (the same keys in the same order; timing aside).
    assert list(metrics) == list(ref_metrics)
    assert without_timing(metrics) == without_timing(ref_metrics)
    assert metrics["throughput"] == report["throughput"]
    assert metrics["plan_calls"] == report["plan_calls"]

    # trace=True: the events, as dicts; no trace: the same metrics.
    metrics2, events = mrpp.simulate(the_map, planner, robots=robots, duration=duration,
                                     seed=seed, params=params, trace=True)
    assert events == [json.loads(line) for line in ref_trace.splitlines()]
    assert events[0]["type"] == "header" and events[-1]["type"] == "summary"
    assert without_timing(metrics2) == without_timing(metrics)
    assert without_timing(mrpp.simulate(the_map, planner, robots=robots, duration=duration,
                                        seed=seed, params=params)) == without_timing(metrics)


def test_map_may_be_a_path_and_defaults_are_the_cli_s(tmp_path):
    ref_metrics, ref_trace = cli_run(tmp_path, None, "fragment-space-time", 10, 3600, 1, [])
    metrics, events = mrpp.simulate(trace=True)
    assert without_timing(metrics) == without_timing(ref_metrics)
    assert [json.dumps(e) for e in events] == [json.dumps(json.loads(l))
                                                for l in ref_trace.splitlines()]
    by_path, _ = mrpp.simulate(str(RISEHOLME), "pp-name", robots=4, duration=200, trace=True)
    by_map = mrpp.simulate(mrpp.load_map(RISEHOLME), "pp-name", robots=4, duration=200)
    assert without_timing(by_path) == without_timing(by_map)


def test_same_seed_same_trace_other_seed_other_trace(tmp_path):
    runs = [mrpp.simulate(None, "pbs", robots=6, duration=600, seed=s, trace=tmp_path / f"{i}")
            for i, s in enumerate([5, 5, 6])]
    a, b, c = (tmp_path / n for n in "012")
    assert a.read_bytes() == b.read_bytes() != c.read_bytes()
    for p in (a, c):
        check_trace(p.read_bytes())
    assert without_timing(runs[0]) == without_timing(runs[1])


def test_trace_timing_adds_wall_times():
    metrics, events = mrpp.simulate(None, "pp-name", robots=5, duration=120, trace=True,
                                    trace_timing=True)
    plans = [e for e in events if e["type"] == "plan"]
    assert plans and all("wall_us" in e for e in plans)
    assert "plan_wall_us_p50" in events[-1]
    _, plain = mrpp.simulate(None, "pp-name", robots=5, duration=120, trace=True)
    assert not any("wall_us" in e for e in plain)


def test_fleet_of_dicts_and_fleet_file(tmp_path):
    fleet = [
        {"name": "big", "speed": 0.5, "width": 0.0, "start": "t0-r0-c0"},
        {"name": "fast", "speed": 1.2, "type": "default", "attributes": ["picker"]},
        {"name": "plain"},
    ]
    metrics, events = mrpp.simulate(None, "fragment-space-time", fleet=fleet, duration=600,
                                     seed=2, trace=True)
    robots = events[0]["robots"]
    assert [r["name"] for r in robots] == ["big", "fast", "plain"]
    assert [r["speed"] for r in robots] == [0.5, 1.2, 0.8]
    assert robots[0]["start"] == "t0-r0-c0"
    assert len(metrics["tasks_per_robot"]) == 3
    (tmp_path / "fleet.json").write_text(json.dumps(fleet))
    cli("simulate", "--fleet", tmp_path / "fleet.json", "--duration", 600, "--seed", 2,
        "--trace", tmp_path / "cli.jsonl")
    ref = (tmp_path / "cli.jsonl").read_bytes()
    check_trace(ref)
    assert events == [json.loads(l) for l in ref.splitlines()]
    from_file = mrpp.simulate(None, fleet=tmp_path / "fleet.json", duration=600, seed=2)
    assert without_timing(from_file) == without_timing(metrics)


def test_uniform_fleet_speed_and_width(tmp_path):
    cli("simulate", "--robots", 3, "--speed", 0.4, "--width", 0.5, "--duration", 300,
        "--trace", tmp_path / "cli.jsonl")
    mrpp.simulate(None, robots=3, speed=0.4, width=0.5, duration=300,
                  trace=tmp_path / "py.jsonl")
    assert (tmp_path / "py.jsonl").read_bytes() == (tmp_path / "cli.jsonl").read_bytes()
    assert {r["speed"] for r in json.loads((tmp_path / "py.jsonl").read_bytes()
                                           .splitlines()[0])["robots"]} == {0.4}


def test_replan_interval_is_the_cli_s(tmp_path):
    cli("simulate", "--robots", 6, "--duration", 600, "--replan-interval", 2.5,
        "--planner", "pp-task-start", "--trace", tmp_path / "cli.jsonl")
    mrpp.simulate(None, "pp-task-start", robots=6, duration=600, replan_interval=2.5,
                  trace=tmp_path / "py.jsonl")
    assert (tmp_path / "py.jsonl").read_bytes() == (tmp_path / "cli.jsonl").read_bytes()


BAD_RUNS = [  # (python keyword arguments, the CLI flags of the same run)
    (dict(planner="nope"), ["--planner", "nope"]),
    (dict(params={"speed_up": 1}), ["--param", "speed_up=1"]),
    (dict(params={"deferral": "maybe"}), ["--param", "deferral=maybe"]),
    (dict(params={"max_attempts": 2.5}, planner="pbs"),
     ["--planner", "pbs", "--param", "max_attempts=2.5"]),
    (dict(robots=300), ["--robots", 300]),
    (dict(fleet=[{"name": "a", "start": "nowhere"}]), "fleet"),
    (dict(fleet=[{"name": "a"}, {"name": "a"}]), "fleet"),
    (dict(fleet=[{"name": "a", "speed": -1}]), "fleet"),
    (dict(fleet=[{"name": "a", "start": "t0-r0-c0"}, {"name": "b", "start": "t0-r0-c0"}]),
     "fleet"),
    (dict(fleet=[{"name": "a", "speed": "fast"}], map=RISEHOLME), "fleet"),
]


@pytest.mark.parametrize("kwargs,flags", BAD_RUNS)
def test_bad_runs_raise_the_cli_s_message_and_write_nothing(tmp_path, kwargs, flags):
    kwargs = dict(kwargs)
    the_map = kwargs.pop("map", None)
    if flags == "fleet":
        (tmp_path / "fleet").write_text(json.dumps(kwargs["fleet"]))
        flags = ["--fleet", tmp_path / "fleet"]
    if the_map is not None:
        flags = [*flags, "--map", the_map]
    message = cli_error("simulate", "--duration", 60, *flags, "--trace", tmp_path / "cli")
    with pytest.raises(mrpp.Error) as e:
        mrpp.simulate(the_map, **{"duration": 60, **kwargs}, trace=tmp_path / "py")
    # A fleet given as a list is named 'fleet' where the CLI names the file.
    assert str(e.value) == message.replace(str(tmp_path / "fleet"), "fleet")
    assert sorted(os.listdir(tmp_path)) == (["fleet"] if "fleet" in kwargs else [])


def test_error_classes_of_bad_runs():
    with pytest.raises(mrpp.UnknownNameError):
        mrpp.simulate(None, "nope")
    with pytest.raises(mrpp.UnknownNameError, match="start node 'nowhere'"):
        mrpp.simulate(None, fleet=[{"name": "a", "start": "nowhere"}])
    with pytest.raises(mrpp.ConfigError, match="has no parameter 'speed_up'"):
        mrpp.simulate(None, params={"speed_up": 1})
    with pytest.raises(mrpp.ConfigError, match="do not fit map"):
        mrpp.simulate(None, robots=300)


@pytest.mark.parametrize("kwargs,message", [
    (dict(duration=0), "duration must be a positive number of seconds, got 0"),
    (dict(duration=-5), "duration must be a positive number of seconds, got -5"),
    (dict(replan_interval=0), "replan interval must be positive"),
    (dict(robots=0), "robots must be at least 1, got 0"),
    (dict(speed=0), "speed must be a positive number of m/s, got 0"),
    (dict(width=-1), "width must be a non-negative number of metres, got -1"),
    (dict(seed=-1), "seed must be an integer from 0 to 2^64-1, got -1"),
    (dict(robots=3, fleet=[{"name": "a"}]), "give robots or fleet, not both"),
    (dict(fleet=[]), "fleet: the fleet has no robots"),
    (dict(fleet=[{"speed": 1}]), "fleet: robot #1 has no name"),
])
def test_bad_values_are_config_errors(kwargs, message):
    with pytest.raises(mrpp.ConfigError) as e:
        mrpp.simulate(None, **kwargs)
    assert str(e.value) == message


def test_fleet_file_errors(tmp_path):
    with pytest.raises(mrpp.FileError) as e:
        mrpp.simulate(None, fleet=tmp_path / "missing.yaml")
    assert str(e.value) == cli_error("simulate", "--fleet", tmp_path / "missing.yaml")
    (tmp_path / "bad.yaml").write_text("- name: [a\n")
    with pytest.raises(mrpp.ConfigError) as e:
        mrpp.simulate(None, fleet=tmp_path / "bad.yaml")
    assert str(e.value) == cli_error("simulate", "--fleet", tmp_path / "bad.yaml")


@pytest.mark.parametrize("kwargs", [
    dict(planner=3), dict(robots="ten"), dict(robots=2.0), dict(duration="long"),
    dict(seed=1.5), dict(params={"deferral": None}), dict(params={3: "x"}),
    dict(fleet={"name": "a"}), dict(fleet=[["a"]]), dict(fleet=5), dict(trace=3),
    dict(trace_timing="yes"), dict(map=3),
])
def test_wrong_types_are_type_errors(kwargs):
    with pytest.raises(TypeError):
        mrpp.simulate(**{"duration": 10, **kwargs})


def test_trace_file_is_written_through_links_and_never_over_inputs(tmp_path):
    m = write_ascii_map(tmp_path, "ring", "a---b---c\n|       |\nd---e---f")
    the_map = mrpp.load_map(m)
    before = m.read_bytes()
    with pytest.raises(mrpp.ConfigError, match="would overwrite its input"):
        mrpp.simulate(the_map, robots=2, duration=30, trace=m)
    assert m.read_bytes() == before
    (tmp_path / "fleet.json").write_text('[{"name": "x"}]')
    with pytest.raises(mrpp.ConfigError, match="would overwrite its input"):
        mrpp.simulate(the_map, fleet=tmp_path / "fleet.json", trace=tmp_path / "fleet.json")
    # A symlink stays a link; the file it points to gets the trace.
    (tmp_path / "real.jsonl").write_text("old")
    (tmp_path / "link.jsonl").symlink_to(tmp_path / "real.jsonl")
    mrpp.simulate(the_map, robots=2, duration=30, trace=tmp_path / "link.jsonl")
    assert (tmp_path / "link.jsonl").is_symlink()
    check_trace((tmp_path / "real.jsonl").read_bytes())
    # A FIFO is written into, not replaced.
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    got = {}
    reader = threading.Thread(target=lambda: got.update(data=fifo.read_bytes()))
    reader.start()
    mrpp.simulate(the_map, robots=2, duration=30, trace=fifo)
    reader.join(60)
    assert fifo.is_fifo()
    check_trace(got["data"])
    assert got["data"] == (tmp_path / "real.jsonl").read_bytes()
    # A folder that does not exist: one error line, no file.
    with pytest.raises(mrpp.Error, match="cannot open for writing"):
        mrpp.simulate(the_map, robots=2, duration=30, trace=tmp_path / "no" / "t.jsonl")
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "fifo", "fleet.json", "link.jsonl", "real.jsonl", "ring.tmap2"]


def test_existing_trace_file_keeps_its_mode(tmp_path):
    t = tmp_path / "t.jsonl"
    t.write_text("old")
    t.chmod(0o640)
    mrpp.simulate(None, robots=2, duration=30, trace=t)
    assert t.stat().st_mode & 0o777 == 0o640
    check_trace(t.read_bytes())


def inside_window_samples(call):
    """Runs ``call`` in a thread; returns how many times the main thread ran Python code in
    the middle fifth of the call (0 if the call held the GIL all along)."""
    span = {}

    def worker():
        span["start"] = time.perf_counter()
        call()
        span["end"] = time.perf_counter()

    t = threading.Thread(target=worker)
    samples = []
    t.start()
    while t.is_alive():
        samples.append(time.perf_counter())
    t.join()
    a, b = span["start"], span["end"]
    lo, hi = a + 0.4 * (b - a), a + 0.6 * (b - a)
    return sum(lo <= s <= hi for s in samples), b - a


def test_the_gil_is_released_while_simulating():
    n, took = inside_window_samples(
        lambda: mrpp.simulate(None, "fragment-space-time", robots=20, duration=4 * 3600))
    assert took > 0.05, "the run must be long enough to see the main thread run meanwhile"
    assert n > 100, f"main thread ran {n} times during the middle of a {took:.2f} s run"


def test_the_gil_is_released_during_experiments():
    n, took = inside_window_samples(
        lambda: mrpp.experiment(None, "pbs", 20, "1-2", duration=2 * 3600, jobs=1))
    assert took > 0.05
    assert n > 100, f"main thread ran {n} times during the middle of a {took:.2f} s run"


def test_simulations_in_threads_match_serial_runs():
    seeds = [1, 2, 3, 4]
    serial = [without_timing(mrpp.simulate(None, "pbs", robots=8, duration=900, seed=s))
              for s in seeds]
    results = {}
    threads = [threading.Thread(target=lambda s=s: results.__setitem__(
        s, without_timing(mrpp.simulate(None, "pbs", robots=8, duration=900, seed=s))))
        for s in seeds]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert [results[s] for s in seeds] == serial
