"""The step API: a coordinator for your own loop or a real fleet (docs/python.md)."""

from __future__ import annotations

from typing import Any, Mapping, NamedTuple, Optional, Sequence, Union

from . import _core
from ._maps import Map, PathLike, _integer, _number, _text, as_map
from ._runs import FleetSpec, _fleet_choice, _param_text

RobotRef = Union[str, int]


class Deadlock(NamedTuple):
    """A deadlock the planner found: ``kind`` is ``'cycle'``, ``'stall'`` or ``'starved'``;
    ``resolution`` is ``'deferral'``, ``'priority'`` or None (nothing could be done yet)."""

    kind: str
    robots: tuple[str, ...]
    resolution: Optional[str]


class Plan(NamedTuple):
    """What one planning instance decided.

    released: robot name -> the nodes it may drive now, starting at the node it plans from
        (where it stands, or the end of the edge it is on); an empty list: it waits there.
    critical: the instance's critical points (Fragment Planners), else empty.
    deadlocks, deferrals (robot -> the side node it is sent to), prioritised (robots planned
        first): the planner's deadlock handling at this instance.
    trace_fields: the fields ``mrpp simulate --trace`` writes on this plan event, as JSON
        text (``,"fragments":{...}...``; fragments only of robots whose path changed since the
        previous plan).
    """

    time: float
    released: dict[str, list[str]]
    critical: list[str]
    deadlocks: list[Deadlock]
    deferrals: dict[str, str]
    prioritised: list[str]
    trace_fields: str


class RobotState(NamedTuple):
    """What the coordinator knows of one robot.

    at: its node, or the node it drives to while on an edge (None: not reported yet).
    leaving: while on an edge, the node it left (it holds both), else None.
    goal: its goal node or None; task_start_time: when that goal was set (s);
    optimal_length: the empty-map shortest route from where it was then (m).
    planned_for_task: some plan has released it a path since the goal was set.
    waiting_since: since when it has stood at its node with an unreached goal through planning
        instances (s), else None. arrival: on an edge, when it is expected at ``at`` (s).
    """

    name: str
    at: Optional[str]
    leaving: Optional[str]
    goal: Optional[str]
    task_start_time: float
    optimal_length: float
    planned_for_task: bool
    waiting_since: Optional[float]
    arrival: Optional[float]


def _optional_number(value: Any, what: str) -> Optional[float]:
    return None if value is None else _number(value, what)


class Coordinator:
    """Plans for a fleet step by step: you report where the robots are and what they must do,
    it runs the planner when asked, as the simulator does at each planning instance.

    map: a :class:`Map`, a map file's path, or None for the default map.
    planner: a registry name (see :func:`planners`); params: its parameters by name.
    robots: that many identical robots (default 10) of ``speed`` m/s and ``width`` m, named
        r0, r1, ...; or fleet: a list of robot dicts or a fleet file, as for :func:`simulate`.
        Robots with a ``start`` stand there at time 0; report the others with :meth:`update`
        before the first :meth:`plan`.

    Robots are named by their names or their index in :attr:`robots`. Times are seconds on
    one clock of your choosing that never runs backwards between plans. The planner keeps
    state from plan to plan (lifelong planning), so call :meth:`plan` whenever something
    changes (a robot arrives at a node, gets a goal) and about once a second while some robot
    waits. Bad input raises :class:`ConfigError` / :class:`UnknownNameError` with a one-line
    message; :meth:`plan` runs without the GIL.
    """

    def __init__(
        self,
        map: Union[Map, PathLike, None] = None,
        planner: str = "fragment-space-time",
        *,
        robots: Optional[int] = None,
        fleet: Optional[FleetSpec] = None,
        speed: float = 0.8,
        width: float = 0.0,
        params: Optional[Mapping[str, Any]] = None,
    ) -> None:
        self._map = as_map(map)
        choice = _fleet_choice(robots, fleet, speed, width)
        given = {}
        for name, value in (params or {}).items():
            given[_text(name, "planner parameter name")] = _param_text(name, value)
        self._core = _core.Coordinator(self._map._handle, _text(planner, "planner"), choice, given)
        self._robots: tuple[str, ...] = tuple(self._core.robots())

    @property
    def map(self) -> Map:
        """The map it plans on."""
        return self._map

    @property
    def planner(self) -> str:
        """The planner's registry name."""
        return str(self._core.planner())

    @property
    def robots(self) -> tuple[str, ...]:
        """The robots' names, in fleet order (the index :meth:`update` etc. also accept)."""
        return self._robots

    def _robot(self, robot: RobotRef) -> str:
        if isinstance(robot, str):
            return robot
        index = _integer(robot, "robot")
        if not 0 <= index < len(self._robots):
            raise _core.UnknownNameError(
                f"no robot number {index} (the fleet has {len(self._robots)} robots)"
            )
        return self._robots[index]

    def update(
        self,
        robot: RobotRef,
        *,
        at_node: Optional[str] = None,
        on_edge: Optional[Sequence[str]] = None,
        time: float,
        remaining: Optional[float] = None,
        remaining_length: Optional[float] = None,
    ) -> None:
        """Reports where a robot is at ``time`` (s).

        at_node: it stands at that node; or
        on_edge: ``(a, b)``, it drives along the map edge a -> b (it must be allowed to), holding
            both nodes; it plans from b. remaining: seconds until it reaches b;
            remaining_length: metres to go. Neither given: it has just left a (the whole edge
            ahead, at its speed within the edge's limit); one given: the other follows at that
            pace. Between reports, progress is taken as linear in time.

        Standing at the same node as at the last report keeps its waiting clock (see
        :attr:`RobotState.waiting_since`); planners use it to find deadlocks.
        """
        name = self._robot(robot)
        t = _number(time, "time")
        if (at_node is None) == (on_edge is None):
            raise _core.ConfigError("give at_node or on_edge (not both)")
        if at_node is not None:
            if remaining is not None or remaining_length is not None:
                raise _core.ConfigError("remaining and remaining_length go with on_edge only")
            self._core.update_at_node(name, _text(at_node, "at_node"), t)
            return
        try:
            if isinstance(on_edge, str):
                raise TypeError
            a, b = on_edge
        except (TypeError, ValueError):
            raise TypeError("on_edge must be a pair of node names (a, b)") from None
        self._core.update_on_edge(
            name,
            _text(a, "on_edge node"),
            _text(b, "on_edge node"),
            t,
            _optional_number(remaining, "remaining"),
            _optional_number(remaining_length, "remaining_length"),
        )

    def set_goal(self, robot: RobotRef, node: Optional[str], time: float) -> None:
        """Gives a robot a new task at ``time`` (s): reach ``node``, another node it can reach
        from where it is (on its permissible edges). None clears its goal (see
        :meth:`clear_goal`)."""
        name = self._robot(robot)
        t = _number(time, "time")
        if node is None:
            self._core.clear_goal(name)
            return
        self._core.set_goal(name, _text(node, "node"), t)

    def clear_goal(self, robot: RobotRef) -> None:
        """The robot has no task: it stays where it is unless a planner moves it aside."""
        self._core.clear_goal(self._robot(robot))

    def plan(self, time: float) -> Plan:
        """Runs one planning instance at ``time`` (s) over every robot's reported state and
        returns the :class:`Plan`; every robot must have a position. Drive each robot along its
        ``released`` nodes, report its progress with :meth:`update`, and plan again."""
        t = _number(time, "time")
        released, critical, deadlocks, deferrals, prioritised, fields = self._core.plan(t)
        return Plan(
            t,
            released,
            critical,
            [Deadlock(kind, tuple(robots), resolution or None) for kind, robots, resolution in deadlocks],
            deferrals,
            prioritised,
            fields,
        )

    def state(self, robot: RobotRef) -> RobotState:
        """What the coordinator knows of one robot."""
        name = self._robot(robot)
        return RobotState(name, *self._core.state(name))

    def __repr__(self) -> str:
        return f"<mrpp.Coordinator {self.planner} on {self._map.name!r}, {len(self._robots)} robots>"
