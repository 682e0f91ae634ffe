"""Planners, simulations and experiments."""

from __future__ import annotations

import json
import os
from typing import Any, Callable, Iterable, Mapping, NamedTuple, Optional, Sequence, Union

from . import _core
from ._files import refuse_input, write_file
from ._maps import Map, PathLike, _integer, _number, _text, as_map


class PlannerParam(NamedTuple):
    """One planner parameter: ``type`` is ``'int'``, ``'float'``, ``'bool'`` or ``'choice'``;
    ``default`` is a value of that type; ``choices`` lists a choice's values (else empty)."""

    name: str
    type: str
    default: Union[int, float, bool, str]
    choices: tuple[str, ...]
    description: str


class PlannerInfo(NamedTuple):
    """A registered planner: its registry name (what :func:`simulate` takes), the paper's
    label, a one-line description and its parameters (see ``mrpp planners``)."""

    name: str
    label: str
    description: str
    params: tuple[PlannerParam, ...]


def _typed_default(kind: str, text: str) -> Union[int, float, bool, str]:
    if kind == "int":
        return int(text)
    if kind == "float":
        return float(text)
    if kind == "bool":
        return text == "true"
    return text


def planners() -> list[PlannerInfo]:
    """Every registered planner with its parameters, in the paper's order."""
    return [
        PlannerInfo(
            name,
            label,
            description,
            tuple(
                PlannerParam(p, kind, _typed_default(kind, default), tuple(choices), text)
                for p, kind, default, choices, text in params
            ),
        )
        for name, label, description, params in _core.planners()
    ]


def _param_text(name: str, value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, str)):
        return str(value)
    if isinstance(value, float):
        return repr(value)
    raise TypeError(
        f"planner parameter {name!r} must be a bool, int, float or str, not {type(value).__name__}"
    )


def _seed(value: Any, what: str = "seed") -> int:
    seed = _integer(value, what)
    if not 0 <= seed < 2**64:
        raise _core.ConfigError(f"{what} must be an integer from 0 to 2^64-1, got {seed}")
    return seed


FleetSpec = Union[Sequence[Mapping[str, Any]], PathLike]

# The noise settings by keyword: the CLI's noise options (docs/noise.md), `--delay-p` as
# ``delay_p``, and the library's scripted failures. Keyword -> NoiseConfig member.
_NOISE_KEYS = {
    "delay_p": "delay_p",
    "delay_factor": "delay_factor",
    "delay_pause": "delay_pause_s",
    "speed_noise": "speed_noise",
    "dwell": "dwell_s",
    "dwell_random": "dwell_random_s",
    "breakdown_rate": "breakdown_rate",
    "repair_time": "repair_mean_s",
    "permanent_share": "permanent_share",
}


def _noise(noise: Optional[Mapping[str, Any]]) -> Any:
    config = _core.NoiseConfig()
    if noise is None:
        return config
    if not isinstance(noise, Mapping):
        raise TypeError(
            f"noise must be a dict of noise settings or None, not {type(noise).__name__}")
    for key, value in noise.items():
        if key == "fail_at":
            if not isinstance(value, Mapping):
                raise TypeError("noise: fail_at must be a dict robot name -> time (s)")
            config.fail_at = {
                _text(r, "noise: fail_at robot"): _number(t, f"noise: fail_at[{r!r}]")
                for r, t in value.items()
            }
        elif key in _NOISE_KEYS:
            setattr(config, _NOISE_KEYS[key], _number(value, f"noise: {key}"))
        else:
            known = ", ".join(list(_NOISE_KEYS) + ["fail_at"])
            raise _core.ConfigError(f"noise: unknown setting {key!r} (known: {known})")
    config.validate()
    return config


def _fleet_choice(
    robots: Optional[int], fleet: Optional[FleetSpec], speed: float, width: float
) -> Any:
    choice = _core.FleetChoice()
    if fleet is None:
        choice.robots = 10 if robots is None else _integer(robots, "robots")
        choice.speed = _number(speed, "speed")
        choice.width = _number(width, "width")
        return choice
    if robots is not None:
        raise _core.ConfigError("give robots or fleet, not both")
    if isinstance(fleet, (str, os.PathLike)):
        choice.file = os.fspath(fleet)
        return choice
    if isinstance(fleet, Mapping) or not isinstance(fleet, Iterable):
        raise TypeError("fleet must be a list of robot dicts or the path of a fleet file")
    robots_list = list(fleet)
    for i, r in enumerate(robots_list, 1):
        if not isinstance(r, Mapping):
            raise TypeError(f"fleet: robot #{i} must be a dict, not {type(r).__name__}")
    # The library's fleet reader checks it, with the messages a fleet file gets.
    choice.text = json.dumps([dict(r) for r in robots_list])
    return choice


def simulate(
    map: Union[Map, PathLike, None] = None,
    planner: str = "fragment-space-time",
    *,
    robots: Optional[int] = None,
    fleet: Optional[FleetSpec] = None,
    speed: float = 0.8,
    width: float = 0.0,
    duration: float = 3600.0,
    seed: int = 1,
    replan_interval: float = 1.0,
    params: Optional[Mapping[str, Any]] = None,
    trace: Union[None, bool, PathLike] = None,
    trace_timing: bool = False,
    noise: Optional[Mapping[str, Any]] = None,
) -> Any:
    """Runs one lifelong simulation (as ``mrpp simulate``) and returns its metrics.

    map: a :class:`Map`, a map file's path, or None for the default map.
    planner: a registry name (see :func:`planners`).
    robots: that many identical robots (default 10) of ``speed`` m/s and ``width`` m, named
        r0, r1, ...; or
    fleet: a list of robot dicts (``name``, and optionally ``speed``, ``width``, ``type``,
        ``attributes``, ``start``), or the path of a fleet file (YAML/JSON), as ``--fleet``.
    duration: simulated seconds. seed: random seed of starts and tasks (the same seed gives
        the same run, byte for byte). replan_interval: seconds between planning instances
        while a robot waits.
    params: planner parameters by name, e.g. ``{'deferral': False}`` (``--param``).
    trace: None (no trace); a path: the ``mrpp-trace/1`` JSON Lines trace is written there,
        byte for byte what ``mrpp simulate --trace`` writes (the file appears when the run is
        done, never half-written); True: the trace events come back as a list of dicts.
    trace_timing: record planning compute times in the trace (``--trace-timing``; the trace
        then differs from run to run).
    noise: execution noise (docs/noise.md), a dict of the CLI's noise options by keyword:
        ``delay_p``, ``delay_factor``, ``delay_pause``, ``speed_noise``, ``dwell``,
        ``dwell_random``, ``breakdown_rate``, ``repair_time``, ``permanent_share``, and
        ``fail_at`` (robot name -> time it fails for good, s). Seeded like the run: the same
        seed and noise give the same result. None or ``{}``: no noise.

    Returns the summary dict ``mrpp simulate --metrics-json`` writes (``throughput``,
    ``poe_task``, ``poe_avg``, ``collisions``, ``plan_calls``, ``plan_wall_us_*``,
    ``waiting_share``, ``tasks_per_robot``, ...; with noise on, ``noise``: what it cost, the
    trace summary's noise object plus its ``label``); with ``trace=True`` the pair
    ``(metrics, events)``. Raises :class:`ConfigError` / :class:`UnknownNameError` /
    :class:`MapError` with the CLI's messages. The simulation runs without the GIL, so other
    Python threads (or simulations) run meanwhile.
    """
    the_map = as_map(map)
    choice = _fleet_choice(robots, fleet, speed, width)
    given = {}
    for name, value in (params or {}).items():
        given[_text(name, "planner parameter name")] = _param_text(name, value)
    trace_path: Optional[str] = None
    if trace is not None and not isinstance(trace, bool):
        if not isinstance(trace, (str, os.PathLike)):
            raise TypeError("trace must be None, True or a path")
        trace_path = os.fspath(trace)
        refuse_input(trace_path, [the_map.source, choice.file], "the trace")
    if not isinstance(trace_timing, bool):
        raise TypeError("trace_timing must be True or False")
    noise_config = _noise(noise)
    metrics_text, trace_bytes = _core.simulate(
        the_map._handle,
        _text(planner, "planner"),
        choice,
        _number(duration, "duration"),
        _seed(seed),
        _number(replan_interval, "replan_interval"),
        given,
        trace is not None and trace is not False,
        trace_timing,
        noise_config,
    )
    metrics = json.loads(metrics_text)
    if trace_path is not None:
        write_file(trace_path, trace_bytes)
    elif trace is True:
        return metrics, [json.loads(line) for line in trace_bytes.splitlines()]
    return metrics


_MAX_ROBOTS = 10_000  # the CLI's --robots limit


def _number_list(value: Any, what: str, lowest: int, highest: int = 2**63 - 1) -> list[int]:
    # Every form goes through the library's list parser, so range errors read as the CLI's.
    if isinstance(value, bool):
        raise TypeError(f"{what} must be an int, a str such as '5-10' or a list of ints")
    if isinstance(value, int):
        value = str(value)
    elif not isinstance(value, str) and isinstance(value, Iterable):
        numbers = [str(_integer(v, what)) for v in value]
        if not numbers:
            return []
        value = ",".join(numbers)
    if isinstance(value, str):
        return list(_core.parse_number_list(value, what, lowest, highest))
    raise TypeError(f"{what} must be an int, a str such as '5-10' or a list of ints")


def _planner_list(value: Any) -> list[str]:
    if isinstance(value, str):
        if value == "all":
            return [p.name for p in planners()]
        return value.split(",")
    if isinstance(value, Iterable):
        return [_text(p, "planner") for p in value]
    raise TypeError("planners must be 'all', a comma list or a list of planner names")


def _trial_record(raw: dict[str, Any], columns: Sequence[str]) -> dict[str, Any]:
    # The trials.csv columns first, in their order; anything newer after them.
    record = {k: raw[k] for k in columns if k in raw}
    for k, v in raw.items():
        if k not in record and k not in ("format", "version"):
            record[k] = v
    return record


def experiment(
    map: Union[Map, PathLike, None] = None,
    planners: Union[str, Iterable[str]] = "all",
    robots: Union[int, str, Iterable[int]] = "5-10",
    seeds: Union[int, str, Iterable[int]] = "1-3",
    *,
    duration: float = 3600.0,
    speed: float = 0.8,
    jobs: Optional[int] = None,
    progress: Optional[Callable[[int, int], Any]] = None,
    noise: Union[None, Mapping[str, Any], Sequence[Mapping[str, Any]]] = None,
) -> list[dict[str, Any]]:
    """Runs the evaluation grid (as ``mrpp experiment``): every planner x fleet size x seed.

    map: a :class:`Map`, a map file's path, or None for the default map.
    planners: ``'all'``, a comma list or a list of registry names.
    robots, seeds: an int, a text such as ``'5-10'`` or ``'1,3,5'``, or a list of ints.
    duration: simulated seconds per trial; speed: every robot's speed, m/s.
    jobs: trials run at once, on threads without the GIL (default: every core).
    progress: called as ``progress(done, total)`` after each trial (from a worker thread);
        its first exception is raised once the trials are done.
    noise: execution noise as :func:`simulate` takes it, or a list of such dicts: a grid axis
        (outermost), as ``--delay-p 0,0.01`` is. A trial with noise has ``map`` "MAP@LABEL" and
        is paired with the same seed without noise (``throughput_without_noise``,
        ``throughput_loss``; the grid's noise-off level if it has one, else an extra run).

    Returns one dict per trial, in grid order (noise level, planners as given, fleet size, seed):
    the fields of a trials.csv row (``map``, ``planner``, ``robots``, ``seed``,
    ``throughput``, ``poe_task``, ``poe_avg``, ``collisions_*``, ...; docs/experiments.md) in
    column order; POE values are None for a trial that completed no task. Pass the list to
    :func:`to_dataframe` for a pandas DataFrame.
    """
    the_map = as_map(map)
    if jobs is None:
        jobs = os.cpu_count() or 1
    jobs = _integer(jobs, "jobs")
    if progress is not None and not callable(progress):
        raise TypeError("progress must be callable or None")
    seed_list = [_seed(s, "seeds") for s in _number_list(seeds, "seeds", 0)]
    robot_list = _number_list(robots, "robots", 1, _MAX_ROBOTS)
    if noise is None or isinstance(noise, Mapping):
        levels = [_noise(noise)]
    elif isinstance(noise, Iterable) and not isinstance(noise, (str, bytes)):
        levels = [_noise(n) for n in noise]
        if not levels:
            raise _core.ConfigError("noise: an empty list of noise levels")
    else:
        raise TypeError("noise must be a dict, a list of dicts or None")
    text = _core.experiment(
        the_map._handle,
        _planner_list(planners),
        robot_list,
        seed_list,
        _number(duration, "duration"),
        _number(speed, "speed"),
        jobs,
        progress,
        levels,
    )
    columns = _core.trial_columns()
    return [_trial_record(t, columns) for t in json.loads(text)]


def trial_fields() -> list[dict[str, str]]:
    """The fields of a trial record, in trials.csv column order: one dict each with ``name``,
    ``type`` (text, count, seed, number, ratio, signed_ratio: a ratio that may be negative),
    ``aggregation`` (how ``mrpp aggregate`` combines a group's trials: key, mean_ci, mean, sum,
    max, trials_above_0), ``description`` and ``group_name`` (the key in summary.json's
    groups). The same table the library writes trials.csv, trial JSON and summaries from."""
    return json.loads(_core.trial_fields())


def to_dataframe(trials: Iterable[Mapping[str, Any]]) -> Any:
    """The trials of :func:`experiment` as a pandas DataFrame, one row per trial.

    pandas is imported only here and is not a dependency of mrpp (Debian: python3-pandas).
    Columns are in trials.csv order.
    """
    try:
        import pandas
    except ImportError as e:
        raise ImportError("mrpp.to_dataframe() needs pandas (Debian: python3-pandas)") from e
    rows = [dict(t) for t in trials]
    columns: list[str] = []
    for row in rows:
        columns.extend(k for k in row if k not in columns)
    return pandas.DataFrame.from_records(rows, columns=columns or None)
