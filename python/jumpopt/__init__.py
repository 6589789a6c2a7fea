"""jumpopt: optimal jumping trajectories for planar legged robots, from Python.

The same C++ library as the `jumpopt` command line: robots and their dynamics, task files,
the verified solve (direct collocation on IPOPT, then the plan simulated), simulations, the
paper's grid search, sweeps and HTML reports. Arrays are NumPy arrays, time-major (one row per
knot or sample). Quick start::

    import jumpopt
    task = jumpopt.Task.load("examples/tasks/single_leg_max_height.yaml")
    result = jumpopt.solve(task)
    print(result.status, result.summary["h_max_predicted"])
    t = numpy.linspace(0, result.duration, 200); tau = result.torque(t)

Bad input raises jumpopt.InputError (a ValueError naming the file and the field); a failed
solve is a Result with its status.
"""

from . import errors  # noqa: F401  (first: the extension raises its exceptions)
from ._jumpopt import Result, Robot, SearchResult, SequenceResult, Simulation
from .errors import GnuplotMissing, InputError
from .studies import (design_study, read_sweep, report, search, simulate, solve, solve_sequence,
                      sweep)
from .task import Task

__version__ = "0.1.0"

__all__ = [
    "GnuplotMissing",
    "InputError",
    "Result",
    "Robot",
    "SearchResult",
    "SequenceResult",
    "Simulation",
    "Task",
    "design_study",
    "read_sweep",
    "report",
    "search",
    "simulate",
    "solve",
    "solve_sequence",
    "sweep",
]
