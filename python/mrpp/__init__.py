"""mrpp: multi-robot route planning on the topological maps of farms, from Python.

The library behind the ``mrpp`` command, for notebooks and Python/ROS coordinators::

    import mrpp
    farm = mrpp.load_map("data/maps/clockhouse_transportation_rowtagged.tmap2")
    metrics = mrpp.simulate(farm, "fragment-space-time", robots=10, duration=3600, seed=1)
    print(metrics["throughput"])

Maps: :func:`load_map`, :func:`default_map`, :func:`generate_polytunnel` give a :class:`Map`.
Runs: :func:`planners`, :func:`simulate`, :func:`experiment`, :func:`to_dataframe`.
Your own loop or a real fleet: :class:`Coordinator` (``update``, ``set_goal``, ``plan``).
Errors: every bad input raises a subclass of :class:`Error` with the CLI's one-line message.
See docs/python.md.
"""

from . import _core
from ._coordinator import Coordinator, Deadlock, Plan, RobotState
from ._maps import Edge, Map, Node, Route, default_map, generate_polytunnel, load_map
from ._runs import (PlannerInfo, PlannerParam, experiment, planners, simulate, to_dataframe,
                    trial_fields)

__version__: str = _core.__version__

Error = _core.Error
Error.__doc__ = "Base of every error mrpp raises for bad input; str(e) is the CLI's message."
MapError = _core.MapError
MapError.__doc__ = "A map file or generator parameter set that cannot be turned into a map."
ConfigError = _core.ConfigError
ConfigError.__doc__ = "A bad configuration value: fleet, duration, planner parameter, ..."
UnknownNameError = _core.UnknownNameError
UnknownNameError.__doc__ = "A name (node, planner, robot) that does not exist."
FileError = _core.FileError
FileError.__doc__ = "A file that cannot be read or written (missing, unreadable, a folder, ...)."

__all__ = [
    "ConfigError",
    "Coordinator",
    "Deadlock",
    "Edge",
    "Error",
    "FileError",
    "Map",
    "MapError",
    "Node",
    "Plan",
    "PlannerInfo",
    "PlannerParam",
    "RobotState",
    "Route",
    "UnknownNameError",
    "default_map",
    "experiment",
    "generate_polytunnel",
    "load_map",
    "planners",
    "simulate",
    "to_dataframe",
    "trial_fields",
]

# help(mrpp.Map) and tracebacks show the public names.
for _name in __all__:
    try:
        globals()[_name].__module__ = __name__
    except (AttributeError, TypeError):
        pass
del _name
