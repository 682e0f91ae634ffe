"""mrpp.experiment against `mrpp trial` / `mrpp experiment`, and to_dataframe."""

import csv
import json
import re
import sys

import pytest

import mrpp
from support import CLOCKHOUSE, SOURCE_DIR, cli, cli_error

TIMING = ("wall_s", "plan_us_p50", "plan_us_p95")


def untimed(trial):
    return {k: v for k, v in trial.items() if k not in TIMING}


def test_experiment_trials_are_mrpp_trial_s(tmp_path):
    trials = mrpp.experiment(CLOCKHOUSE, ["pp-name", "fragment-space-time"], [4, 7], "2-3",
                             duration=600, speed=0.7, jobs=2)
    cells = [(p, r, s) for p in ("pp-name", "fragment-space-time") for r in (4, 7)
             for s in (2, 3)]
    assert [(t["planner"], t["robots"], t["seed"]) for t in trials] == cells
    for t, (p, r, s) in zip(trials, cells):
        out = tmp_path / f"{p}-{r}-{s}.json"
        cli("trial", "--map", CLOCKHOUSE, "--planner", p, "--robots", r, "--seed", s,
            "--duration", 600, "--speed", 0.7, "--out", out)
        ref = json.loads(out.read_text())
        assert (ref.pop("format"), ref.pop("version")) == ("mrpp-trial", 3)
        assert untimed(t) == untimed(ref)
        assert set(t) == set(ref)
    # The records' keys are the trials.csv columns, in order.
    cli("experiment", "--map", CLOCKHOUSE, "--planners", "pp-name", "--robots", 4,
        "--seeds", 2, "--duration", 600, "--speed", 0.7, "--jobs", 1, "--no-plots",
        "--out", tmp_path / "exp")
    with open(tmp_path / "exp" / "trials.csv") as f:
        header = next(csv.reader(f))
    assert list(trials[0]) == header


def test_jobs_and_spellings_do_not_change_the_trials():
    a = mrpp.experiment(None, "pbs,naive", "5-6", "1,4", duration=300, jobs=1)
    b = mrpp.experiment(mrpp.default_map(), ["pbs", "naive"], range(5, 7), [1, 4],
                        duration=300, jobs=3)
    assert [untimed(t) for t in a] == [untimed(t) for t in b]
    assert len(a) == 8
    one = mrpp.experiment(None, "naive", 5, 4, duration=300, jobs=1)
    assert [untimed(t) for t in one] == [untimed(a[5])]


def test_all_planners_and_defaults():
    trials = mrpp.experiment(robots=3, seeds=1, duration=60, jobs=2)
    assert [t["planner"] for t in trials] == [p.name for p in mrpp.planners()]
    assert {t["duration_s"] for t in trials} == {60.0}
    assert {t["map"] for t in trials} == {"polytunnel_farm"}


def test_a_trial_without_tasks_has_no_poe():
    [t] = mrpp.experiment(None, "pp-name", 5, 1, duration=5, jobs=1)
    assert t["throughput"] == 0 and t["poe_task"] is None and t["poe_avg"] is None


def test_progress_is_reported_after_every_trial():
    calls = []
    mrpp.experiment(None, "naive", "3-4", "1-3", duration=60, jobs=2,
                    progress=lambda done, total: calls.append((done, total)))
    assert calls == [(i, 6) for i in range(1, 7)]


def test_a_failing_progress_callback_is_raised_after_the_trials():
    def progress(done, total):
        raise RuntimeError(f"stop at {done}")

    with pytest.raises(RuntimeError, match="stop at 1"):
        mrpp.experiment(None, "naive", 3, "1-4", duration=60, jobs=2, progress=progress)


@pytest.mark.parametrize("kwargs,flags", [
    (dict(planners="nope"), {"--planners": "nope"}),
    (dict(planners="naive,nope"), {"--planners": "naive,nope"}),
    (dict(robots=300), {"--robots": 300}),
    (dict(robots=0), {"--robots": 0}),
    (dict(seeds="1-x"), {"--seeds": "1-x"}),
    (dict(robots="7-5"), {"--robots": "7-5"}),
])
def test_bad_grids_raise_the_cli_s_message(tmp_path, kwargs, flags):
    with pytest.raises(mrpp.Error) as e:
        mrpp.experiment(None, **{"planners": "naive", "robots": 3, "seeds": 1,
                                 "duration": 60, "jobs": 1, **kwargs})
    args = {"--planners": "naive", "--robots": 3, "--seeds": 1, "--duration": 60, **flags}
    message = cli_error("experiment", *[x for kv in args.items() for x in kv], "--jobs", 1,
                        "--no-plots", "--out", tmp_path / "o")
    # Number lists are named after the keyword, not the flag.
    assert str(e.value) == message.replace("--robots ", "robots ").replace("--seeds ", "seeds ")
    assert not (tmp_path / "o").exists()


def test_bad_grid_values():
    with pytest.raises(mrpp.ConfigError, match="--jobs must be at least 1"):
        mrpp.experiment(None, "naive", 3, 1, duration=60, jobs=0)
    with pytest.raises(mrpp.ConfigError, match="seeds '-1': '-1' is out of range \\(from 0 to"):
        mrpp.experiment(None, "naive", 3, -1, duration=60, jobs=1)
    with pytest.raises(mrpp.ConfigError, match="experiment: no seeds given"):
        mrpp.experiment(None, "naive", 3, [], duration=60, jobs=1)
    with pytest.raises(mrpp.ConfigError, match="out of range"):
        mrpp.experiment(None, "naive", 2**40, 1, duration=60, jobs=1)
    with pytest.raises(mrpp.ConfigError, match="experiment: duration must be positive"):
        mrpp.experiment(None, "naive", 3, 1, duration=0, jobs=1)
    with pytest.raises(mrpp.ConfigError, match="speed must be positive"):
        mrpp.experiment(None, "naive", 3, 1, duration=60, speed=-1, jobs=1)
    for kwargs in (dict(robots=True), dict(robots=2.5), dict(seeds=[1.5]), dict(planners=5),
                   dict(planners=["naive", 5]), dict(jobs="2"), dict(progress=5),
                   dict(map=5)):
        with pytest.raises(TypeError):
            mrpp.experiment(**{"planners": "naive", "robots": 3, "seeds": 1, "duration": 60,
                               "jobs": 1, **kwargs})


def test_to_dataframe_has_a_row_per_trial_in_column_order():
    import pandas  # a test dependency only (scripts/setup.sh); mrpp itself never imports it
    trials = mrpp.experiment(None, "pp-name,naive", "3-4", 1, duration=60, jobs=2)
    df = mrpp.to_dataframe(trials)
    assert isinstance(df, pandas.DataFrame)
    assert list(df.columns) == list(trials[0])
    assert len(df) == 4
    assert df["planner"].tolist() == [t["planner"] for t in trials]
    assert df["throughput"].tolist() == [t["throughput"] for t in trials]
    # Trials without tasks have no POE: missing in the frame.
    assert df["poe_avg"].isna().tolist() == [t["poe_avg"] is None for t in trials]
    assert list(mrpp.to_dataframe([]).columns) == []
    with pytest.raises(TypeError):
        mrpp.to_dataframe(5)
    with pytest.raises((TypeError, ValueError)):
        mrpp.to_dataframe([5])


def test_pandas_is_needed_only_by_to_dataframe(monkeypatch):
    monkeypatch.setitem(sys.modules, "pandas", None)
    with pytest.raises(ImportError, match="needs pandas"):
        mrpp.to_dataframe([{"a": 1}])
    assert mrpp.experiment(None, "naive", 3, 1, duration=30, jobs=1)[0]["robots"] == 3


def test_trial_fields_are_the_columns_and_the_documented_table():
    fields = mrpp.trial_fields()
    assert [f["name"] for f in fields] == mrpp._core.trial_columns()
    for f in fields:
        assert f["type"] in {"text", "count", "seed", "number", "ratio", "signed_ratio"}
        assert f["aggregation"] in {"key", "mean_ci", "mean", "sum", "max", "trials_above_0"}
        assert f["description"]
    by_name = {f["name"]: f for f in fields}
    assert by_name["robots_stuck_at_end"]["group_name"] == "runs_stuck_at_end"
    assert by_name["oldest_open_task_s"]["aggregation"] == "max"
    # docs/experiments.md lists the same columns, in the same order.
    doc = (SOURCE_DIR / "docs/experiments.md").read_text()
    table = doc.split("## trials.csv", 1)[1].split("\n\n")
    rows = next(block for block in table if block.startswith("| Column |"))
    documented = re.findall(r"^\| `([a-z0-9_]+)` \|", rows, re.M)
    assert documented == [f["name"] for f in fields]
