"""Maps: loading, generating and reading topological maps."""

from __future__ import annotations

import inspect
import json
import numbers
import operator
import os
from typing import Any, NamedTuple, Optional, Union

from . import _core
from ._files import refuse_input

PathLike = Union[str, "os.PathLike[str]"]


class Node(NamedTuple):
    """A map node: its name, its pose in metres and its tags (e.g. ``('row',)``)."""

    name: str
    x: float
    y: float
    tags: tuple[str, ...]


class Edge(NamedTuple):
    """A directed map edge, ``from_`` -> ``to`` (``from`` is a Python keyword).

    ``length`` in metres, ``max_speed`` in m/s, ``envelope_width`` the widest robot footprint
    that fits (metres, ``inf`` when unlimited), ``action`` the LCAS action name and
    ``restriction`` the planning restriction expression (``'True'``: every robot).
    """

    from_: str
    to: str
    length: float
    max_speed: float
    envelope_width: float
    action: str
    restriction: str


class Route(NamedTuple):
    """A route on the empty map: node names from start to goal, metres and seconds."""

    nodes: list[str]
    length: float
    time: float


class Map:
    """A topological map (read-only): nodes, directed edges and their constraints.

    Get one from :func:`load_map`, :func:`default_map` or :func:`generate_polytunnel`. A map is
    immutable and may be shared by any number of simulations, also at once.
    """

    __slots__ = ("_handle", "_nodes", "_edges")

    def __init__(self, handle: Any) -> None:
        if not isinstance(handle, _core.MapHandle):
            raise TypeError(
                "Map() is not built directly: use mrpp.load_map(), mrpp.default_map() "
                "or mrpp.generate_polytunnel()"
            )
        self._handle = handle
        self._nodes: Optional[tuple[Node, ...]] = None
        self._edges: Optional[tuple[Edge, ...]] = None

    @property
    def name(self) -> str:
        """The map's name (from the file, or the generator's ``name``)."""
        return self._handle.name

    @property
    def source(self) -> Optional[str]:
        """The file the map was read from; None for the default or a generated map."""
        return self._handle.source or None

    @property
    def nodes(self) -> list[Node]:
        """Every node, as :class:`Node` records, in the map's order."""
        if self._nodes is None:
            self._nodes = tuple(Node(n, x, y, tags) for n, x, y, tags in self._handle.nodes())
        return list(self._nodes)

    @property
    def edges(self) -> list[Edge]:
        """Every directed edge, as :class:`Edge` records (a two-way path is two edges)."""
        if self._edges is None:
            self._edges = tuple(Edge(*e) for e in self._handle.edges())
        return list(self._edges)

    def node(self, name: str) -> Node:
        """The node called ``name``; raises :class:`UnknownNameError` if there is none."""
        n, x, y, tags = self._handle.node(_text(name, "node name"))
        return Node(n, x, y, tags)

    def info(self) -> dict[str, Any]:
        """The map's statistics: exactly what ``mrpp map info --json`` prints, as a dict.

        Keys include ``nodes``, ``directed_edges``, ``undirected_length_m``,
        ``degree_histogram`` (degree as text -> node count), ``corridors``,
        ``articulation_points``, ``crossing_pairs`` and ``weak_components``.
        """
        return json.loads(self._handle.info_json())

    def shortest_route(
        self, a: str, b: str, speed: Optional[float] = None, *, by: str = "distance"
    ) -> Optional[Route]:
        """The shortest route from node ``a`` to node ``b`` on the empty map.

        ``by='distance'`` (the default) minimises metres, ``by='time'`` seconds. ``speed`` is
        the robot's speed in m/s; None means only the edges' speed limits bound it. The
        route's ``time`` is its travel time at that speed. Returns None when ``b`` cannot be
        reached from ``a`` (as ``mrpp route`` with ``--by``/``--speed``). Raises
        :class:`UnknownNameError` for a node the map does not have and :class:`ConfigError`
        for a bad ``speed`` or ``by``.
        """
        if speed is not None:
            speed = _number(speed, "speed")
        r = self._handle.shortest_route(
            _text(a, "node name"), _text(b, "node name"), speed, _text(by, "by")
        )
        if r is None:
            return None
        nodes, length, time = r
        return Route(nodes, length, time)

    def write_tmap2(self, path: PathLike) -> None:
        """Writes the map as an LCAS tmap2 file that :func:`load_map` reads back unchanged.

        The file appears all at once (written beside it, then renamed into place). Writing
        over the file the map was read from is refused (:class:`ConfigError`): inputs are
        never overwritten.
        """
        path = os.fspath(path)
        refuse_input(path, [self.source], "write_tmap2")
        self._handle.write_tmap2(path)

    def to_numpy(self) -> dict[str, Any]:
        """The map as numpy arrays (needs numpy; the rest of mrpp does not).

        Returns ``{'xy': (N, 2) float64 node poses, 'edge_index': (E, 2) int64 node indices
        (into :attr:`nodes`) of each edge's from and to, 'length': (E,) float64 metres,
        'max_speed': (E,) float64 m/s}``, in the order of :attr:`nodes` and :attr:`edges`.
        """
        try:
            import numpy
        except ImportError as e:
            raise ImportError("Map.to_numpy() needs numpy (Debian: python3-numpy)") from e
        cols = self._handle.columns()

        def column(key: str, dtype: Any, width: int) -> Any:
            a = numpy.frombuffer(cols[key], dtype=dtype).copy()
            return a.reshape(-1, width) if width > 1 else a

        return {
            "xy": column("xy", numpy.float64, 2),
            "edge_index": column("edge_index", numpy.int64, 2),
            "length": column("length", numpy.float64, 1),
            "max_speed": column("max_speed", numpy.float64, 1),
        }

    def __repr__(self) -> str:
        return (
            f"<mrpp.Map {self.name!r}: {self._handle.node_count()} nodes, "
            f"{self._handle.edge_count()} directed edges>"
        )


def load_map(path: PathLike, *, default_max_speed: float = 1.0) -> Map:
    """Reads a map file: LCAS tmap2 (``.tmap2``, ``.yaml``, ``.yml``) or MovingAI (``.map``).

    ``default_max_speed`` (m/s) is the speed limit of edges whose file gives none. Raises
    :class:`MapError` naming the file and what is wrong with it (the message of
    ``mrpp map info FILE``).
    """
    return Map(_core.load_map(os.fspath(path), _number(default_max_speed, "default_max_speed")))


def default_map() -> Map:
    """The embedded default map: a 414-node polytunnel farm modelled on the paper's
    (``generate_polytunnel()`` with every default)."""
    return Map(_core.default_map())


_POLYTUNNEL_DEFAULTS = _core.polytunnel_defaults()


def generate_polytunnel(**params: Any) -> Map:
    """A generated polytunnel farm (docs/polytunnel.md); every knob is a keyword argument.

    The names are those of ``mrpp map generate polytunnel``'s flags with underscores; an
    argument left out takes the default map's value:

    {params}

    Raises :class:`MapError` for a value out of range (``'polytunnel generator: tunnels must be
    at least 1 (got 0)'``) and TypeError for an unknown keyword or a value of the wrong type.
    """
    given: dict[str, Any] = {}
    for key, value in params.items():
        if key not in _POLYTUNNEL_DEFAULTS:
            raise TypeError(f"generate_polytunnel() got an unexpected keyword argument {key!r}")
        default = _POLYTUNNEL_DEFAULTS[key]
        if isinstance(default, bool):
            if not isinstance(value, bool):
                raise TypeError(f"generate_polytunnel(): {key} must be True or False")
        elif isinstance(default, int):
            value = _integer(value, key)
        elif isinstance(default, float):
            value = _number(value, key)
        else:
            value = _text(value, key)
        given[key] = value
    return Map(_core.generate_polytunnel(given))


# The knobs and their defaults come from the library; help() and inspect show them.
generate_polytunnel.__doc__ = (generate_polytunnel.__doc__ or "").replace(
    "{params}",
    "\n    ".join(f"{k} = {v!r}" for k, v in _POLYTUNNEL_DEFAULTS.items()),
)
setattr(
    generate_polytunnel,
    "__signature__",
    inspect.Signature(
        [
            inspect.Parameter(k, inspect.Parameter.KEYWORD_ONLY, default=v)
            for k, v in _POLYTUNNEL_DEFAULTS.items()
        ],
        return_annotation=Map,
    ),
)


def as_map(map: Union[Map, PathLike, None]) -> Map:
    """A Map, a map file's path, or None (the default map) as a Map."""
    if map is None:
        return default_map()
    if isinstance(map, Map):
        return map
    if isinstance(map, (str, os.PathLike)):
        return load_map(map)
    raise TypeError(f"map must be an mrpp.Map, a path or None, not {type(map).__name__}")


def _text(value: Any, what: str) -> str:
    if not isinstance(value, str):
        raise TypeError(f"{what} must be a str, not {type(value).__name__}")
    return value


def _integer(value: Any, what: str) -> int:
    if isinstance(value, bool):
        raise TypeError(f"{what} must be an int, not bool")
    try:
        return operator.index(value)
    except TypeError:
        raise TypeError(f"{what} must be an int, not {type(value).__name__}") from None


def _number(value: Any, what: str) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{what} must be a number, not {type(value).__name__}")
    return float(value)
