# Type stubs of the mrpp package (docs/python.md). python/tests/test_stubs.py checks that the
# names and signatures here are those of the module.
import os
from typing import Any, Callable, Iterable, Literal, Mapping, NamedTuple, Optional, Sequence, Union, overload

_Path = Union[str, os.PathLike[str]]
_FleetSpec = Union[Sequence[Mapping[str, Any]], _Path]

__version__: str

class Error(Exception): ...
class MapError(Error): ...
class ConfigError(Error): ...
class UnknownNameError(Error): ...
class FileError(Error): ...

class Node(NamedTuple):
    name: str
    x: float
    y: float
    tags: tuple[str, ...]

class Edge(NamedTuple):
    from_: str
    to: str
    length: float
    max_speed: float
    envelope_width: float
    action: str
    restriction: str

class Route(NamedTuple):
    nodes: list[str]
    length: float
    time: float

class Map:
    @property
    def name(self) -> str: ...
    @property
    def source(self) -> Optional[str]: ...
    @property
    def nodes(self) -> list[Node]: ...
    @property
    def edges(self) -> list[Edge]: ...
    def node(self, name: str) -> Node: ...
    def info(self) -> dict[str, Any]: ...
    def shortest_route(
        self, a: str, b: str, speed: Optional[float] = None, *, by: Literal["distance", "time"] = "distance"
    ) -> Optional[Route]: ...
    def write_tmap2(self, path: _Path) -> None: ...
    def to_numpy(self) -> dict[str, Any]: ...

def load_map(path: _Path, *, default_max_speed: float = 1.0) -> Map: ...
def default_map() -> Map: ...
def generate_polytunnel(
    *,
    name: str = ...,
    tunnels: int = ...,
    rows_per_tunnel: int = ...,
    nodes_per_row: int = ...,
    row_length: float = ...,
    row_spacing: float = ...,
    tunnel_spacing: float = ...,
    row_ends: Literal["open", "dead-end"] = ...,
    headland_lanes: int = ...,
    headland_diagonals: bool = ...,
    headland_offset: float = ...,
    lane_spacing: float = ...,
    road_nodes: int = ...,
    road_length: float = ...,
    row_speed: float = ...,
    headland_speed: float = ...,
    road_speed: float = ...,
) -> Map: ...

class PlannerParam(NamedTuple):
    name: str
    type: Literal["int", "float", "bool", "choice"]
    default: Union[int, float, bool, str]
    choices: tuple[str, ...]
    description: str

class PlannerInfo(NamedTuple):
    name: str
    label: str
    description: str
    params: tuple[PlannerParam, ...]

def planners() -> list[PlannerInfo]: ...
@overload
def simulate(
    map: Union[Map, _Path, None] = None,
    planner: str = "fragment-space-time",
    *,
    robots: Optional[int] = None,
    fleet: Optional[_FleetSpec] = None,
    speed: float = 0.8,
    width: float = 0.0,
    duration: float = 3600.0,
    seed: int = 1,
    replan_interval: float = 1.0,
    params: Optional[Mapping[str, Any]] = None,
    trace: Literal[True],
    trace_timing: bool = False,
    noise: Optional[Mapping[str, Any]] = None,
) -> tuple[dict[str, Any], list[dict[str, Any]]]: ...
@overload
def simulate(
    map: Union[Map, _Path, None] = None,
    planner: str = "fragment-space-time",
    *,
    robots: Optional[int] = None,
    fleet: Optional[_FleetSpec] = None,
    speed: float = 0.8,
    width: float = 0.0,
    duration: float = 3600.0,
    seed: int = 1,
    replan_interval: float = 1.0,
    params: Optional[Mapping[str, Any]] = None,
    trace: Union[None, Literal[False], _Path] = None,
    trace_timing: bool = False,
    noise: Optional[Mapping[str, Any]] = None,
) -> dict[str, Any]: ...
def experiment(
    map: Union[Map, _Path, None] = None,
    planners: Union[str, Iterable[str]] = "all",
    robots: Union[int, str, Iterable[int]] = "5-10",
    seeds: Union[int, str, Iterable[int]] = "1-3",
    *,
    duration: float = 3600.0,
    speed: float = 0.8,
    jobs: Optional[int] = None,
    progress: Optional[Callable[[int, int], Any]] = None,
    noise: Union[None, Mapping[str, Any], Sequence[Mapping[str, Any]]] = None,
) -> list[dict[str, Any]]: ...
def to_dataframe(trials: Iterable[Mapping[str, Any]]) -> Any: ...
def trial_fields() -> list[dict[str, str]]: ...

# The step API.
_RobotRef = Union[str, int]

class Deadlock(NamedTuple):
    kind: str
    robots: tuple[str, ...]
    resolution: Optional[str]

class Plan(NamedTuple):
    time: float
    released: dict[str, list[str]]
    critical: list[str]
    deadlocks: list[Deadlock]
    deferrals: dict[str, str]
    prioritised: list[str]
    trace_fields: str

class RobotState(NamedTuple):
    name: str
    at: Optional[str]
    leaving: Optional[str]
    goal: Optional[str]
    task_start_time: float
    optimal_length: float
    planned_for_task: bool
    waiting_since: Optional[float]
    arrival: Optional[float]

class Coordinator:
    def __init__(
        self,
        map: Union[Map, _Path, None] = None,
        planner: str = "fragment-space-time",
        *,
        robots: Optional[int] = None,
        fleet: Optional[_FleetSpec] = None,
        speed: float = 0.8,
        width: float = 0.0,
        params: Optional[Mapping[str, Any]] = None,
    ) -> None: ...
    @property
    def map(self) -> Map: ...
    @property
    def planner(self) -> str: ...
    @property
    def robots(self) -> tuple[str, ...]: ...
    def update(
        self,
        robot: _RobotRef,
        *,
        at_node: Optional[str] = None,
        on_edge: Optional[Sequence[str]] = None,
        time: float,
        remaining: Optional[float] = None,
        remaining_length: Optional[float] = None,
    ) -> None: ...
    def set_goal(self, robot: _RobotRef, node: Optional[str], time: float) -> None: ...
    def clear_goal(self, robot: _RobotRef) -> None: ...
    def plan(self, time: float) -> Plan: ...
    def state(self, robot: _RobotRef) -> RobotState: ...
