"""Execution noise from Python: mrpp.simulate / mrpp.experiment take the CLI's noise options."""

import json

import pytest

import mrpp
from support import CLOCKHOUSE, check_trace, cli, without_timing

NOISE = {"delay_p": 0.05, "delay_factor": 3, "dwell": 5, "dwell_random": 10,
         "breakdown_rate": 4, "repair_time": 60, "permanent_share": 0.3}
CLI_NOISE = ["--delay-p", "0.05", "--delay-factor", "3", "--dwell", "5", "--dwell-random", "10",
             "--breakdown-rate", "4", "--repair-time", "60", "--permanent-share", "0.3"]


def run(noise, seed=3, planner="fragment-space-time"):
    return mrpp.simulate(CLOCKHOUSE, planner, robots=6, duration=900, seed=seed, noise=noise,
                         trace=True)


def counts(events):
    kinds = ("delay", "dwell", "breakdown", "repair")
    return {k: sum(e["type"] == k for e in events) for k in kinds}


def test_same_seed_and_noise_give_the_same_run():
    a_metrics, a_events = run(NOISE)
    b_metrics, b_events = run(dict(NOISE))
    assert a_events == b_events
    assert without_timing(a_metrics) == without_timing(b_metrics)
    # The noise happened, and the metrics say what it cost, event for event.
    n = a_metrics["noise"]
    seen = counts(a_events)
    assert n["delays"] == seen["delay"] > 0
    assert n["dwells"] == seen["dwell"] > 0
    assert n["breakdowns"] == seen["breakdown"] > 0
    assert n["label"].startswith("delay-p=0.05")


def test_different_noise_or_seed_gives_a_different_run():
    _, base = run(NOISE)
    for other in ({**NOISE, "delay_p": 0.2}, {**NOISE, "dwell": 30},
                  {**NOISE, "breakdown_rate": 0}):
        metrics, events = run(other)
        assert events != base, other
    _, other_seed = run(NOISE, seed=4)
    assert other_seed != base
    # More delays cost more delay time (the same seed, the same delay draws and more hits).
    few, _ = run({"delay_p": 0.01})
    many, _ = run({"delay_p": 0.2})
    assert many["noise"]["delays"] > few["noise"]["delays"]
    assert many["noise"]["delay_time_s"] > few["noise"]["delay_time_s"]


def test_no_noise_is_the_run_without_the_argument():
    plain_metrics, plain = mrpp.simulate(CLOCKHOUSE, "pp-name", robots=6, duration=600, seed=2,
                                         trace=True)
    for off in (None, {}, {"delay_p": 0, "dwell": 0}):
        metrics, events = mrpp.simulate(CLOCKHOUSE, "pp-name", robots=6, duration=600, seed=2,
                                        trace=True, noise=off)
        assert events == plain
        assert "noise" not in metrics
        assert without_timing(metrics) == without_timing(plain_metrics)


def test_noisy_trace_is_mrpp_simulate_s_and_valid(tmp_path):
    path = tmp_path / "py.jsonl"
    mrpp.simulate(CLOCKHOUSE, "pbs", robots=6, duration=600, seed=5, noise=NOISE, trace=path)
    cli("simulate", "--map", CLOCKHOUSE, "--planner", "pbs", "--robots", 6, "--duration", 600,
        "--seed", 5, *CLI_NOISE, "--trace", tmp_path / "cli.jsonl")
    assert path.read_bytes() == (tmp_path / "cli.jsonl").read_bytes()
    report = check_trace(path.read_bytes())
    assert report["violations"] == []
    events = [json.loads(line) for line in path.read_bytes().splitlines()]
    assert not any(e["type"] == "collision" for e in events)


def test_fail_at_scripts_a_permanent_failure():
    metrics, events = mrpp.simulate(CLOCKHOUSE, "fragment-space-time", robots=4, duration=600,
                                    seed=1, noise={"fail_at": {"r2": 30.0}}, trace=True)
    broken = [e for e in events if e["type"] == "breakdown"]
    # At 30 s, or on reaching the end of the edge it is on then.
    assert [(e["robot"], e["permanent"]) for e in broken] == [("r2", True)]
    assert 30.0 <= broken[0]["t"] < 60.0
    assert metrics["noise"]["permanent_failures"] == 1


def test_experiment_noise_levels_are_paired_with_the_run_without_noise():
    levels = [{"delay_p": 0.2, "dwell": 10}, {}]
    trials = mrpp.experiment(None, ["pp-name", "fragment-space-time"], robots=[4], seeds=[1, 2],
                             duration=600, jobs=2, noise=levels)
    assert len(trials) == 8
    noisy, quiet = trials[:4], trials[4:]
    for n, q in zip(noisy, quiet):
        assert n["map"] == q["map"] + "@delay-p=0.2,factor=3,dwell=10"
        assert (n["planner"], n["seed"]) == (q["planner"], q["seed"])
        assert n["throughput_without_noise"] == q["throughput"]
        assert n["throughput_loss"] == pytest.approx(1 - n["throughput"] / q["throughput"])
        assert n["delay_time_s"] > 0
        assert q["throughput_without_noise"] == q["throughput"]
        assert q["throughput_loss"] == 0 and q["delay_time_s"] == 0
    # One level alone pairs itself (an extra run per cell): the same numbers.
    alone = mrpp.experiment(None, ["pp-name", "fragment-space-time"], robots=[4], seeds=[1, 2],
                            duration=600, jobs=2, noise=levels[0])
    timing = ("wall_s", "plan_us_p50", "plan_us_p95")  # wall clock, differs from run to run
    assert [{k: v for k, v in t.items() if k not in timing} for t in alone] == \
        [{k: v for k, v in t.items() if k not in timing} for t in noisy]


@pytest.mark.parametrize("noise, error, message", [
    ({"delay_p": 2}, mrpp.ConfigError, "--delay-p"),
    ({"delay": 0.1}, mrpp.ConfigError, "unknown setting 'delay'"),
    ({"repair_time": 0}, mrpp.ConfigError, "--repair-time"),
    ({"fail_at": {"nobody": 5}}, mrpp.UnknownNameError, "nobody"),
    ({"dwell": "long"}, TypeError, "dwell"),
    ([{"delay_p": 0.1}], TypeError, "noise"),
])
def test_bad_noise_is_refused(noise, error, message):
    with pytest.raises(error, match=message):
        mrpp.simulate(CLOCKHOUSE, "pp-name", robots=3, duration=60, noise=noise)
