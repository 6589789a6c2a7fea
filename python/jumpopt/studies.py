"""The library's studies as functions: solve, simulate, search, sweep and report, each the same
library call as its `jumpopt` command, with keyword arguments for the command's flags."""

import json
import os
import shutil
import tempfile

import numpy

from . import _jumpopt
from ._jumpopt import Result, Robot
from .task import as_task


def _as_robot(robot):
    if isinstance(robot, Robot):
        return robot
    if isinstance(robot, (str, os.PathLike)):
        return Robot.load(os.fspath(robot))
    raise TypeError(f"expected a jumpopt.Robot or a robot file path, got {type(robot).__name__}")


def solve(task, starts=None, verify=True, *, processes=None, threads=0, print_level=None,
          warm_start=None):
    """Solves a task and verifies its plan by simulation, as ``jumpopt solve`` does.

    ``task``: a jumpopt.Task, a task file path or a dict of task fields. ``starts``: the
    multistart's starts (None: the task's); ``verify``: simulate the optimized torque open loop
    to the apex (``result.simulation``); ``processes``/``threads``: workers for the starts (None
    and 0: the task's and all cores, as the CLI's defaults); ``print_level``: IPOPT's output
    (0-12); ``warm_start``: a previous solution.json to start from (a sequence: its
    sequence.json).

    Returns a jumpopt.Result, also when the solve fails (see ``result.status``). Raises
    InputError for a task or an argument the transcription rejects. Releases the GIL while it
    solves.

    A task of two or more phases (a contact sequence) is solved by solve_sequence(), with
    ``starts``, ``print_level`` and ``warm_start``; the single jump's other arguments do not
    apply to it.
    """
    handle = as_task(task)._handle
    warm = os.fspath(warm_start) if warm_start is not None else ""
    if _jumpopt._is_sequence(handle):
        if processes is not None or threads != 0:
            raise ValueError("a sequence task takes starts, print_level and warm_start only "
                             "(no processes or threads)")
        return _jumpopt._solve_sequence(handle, starts, print_level, warm)
    return _jumpopt._solve(handle, starts, verify, processes, threads, print_level, warm)


def solve_sequence(task, starts=None, *, print_level=None, warm_start=None):
    """Solves a task of two or more phases (a contact sequence), as ``jumpopt solve`` does.

    ``starts``: the multistart's guesses, flying at 0.5, 1.0, 1.5, ... m/s (None: the task's
    ``starts``); ``print_level``: IPOPT's output (0-12); ``warm_start``: a previous
    sequence.json of the same phases and knot counts, the first start's point instead of its
    guess (``jumpopt solve --warm-start``). Returns a jumpopt.SequenceResult, also
    when the solve fails (see ``result.status``); its arrays have one row per knot of the whole
    sequence and ``result.phase`` says each knot's phase. The simulator's check of a sequence is
    not run yet. Raises InputError for a task the transcription rejects.
    """
    warm = os.fspath(warm_start) if warm_start is not None else ""
    return _jumpopt._solve_sequence(as_task(task)._handle, starts, print_level, warm)


def simulate(robot, *, p=None, z1=None, q=None, seed=None, torque="max", flight="zero", kp=10.0,
             kd=0.3, until="apex", time_limit=2.0, rtol=1e-8, friction=None):
    """Simulates a robot from a static start, as ``jumpopt simulate`` does.

    The start: the foot at ``p`` on the ground and the body at height ``z1`` [m] by inverse
    kinematics from ``seed`` (joint angles [rad]; defaults: the paper's p = 7.75 cm, z1 = 3 cm and
    the single leg's seed), or the coordinates ``q`` at rest. ``torque``: "max" (the motors'
    limit pushing up), "zero" or a CSV file: torque samples (t, one column per actuator) or
    a solution folder's torque.csv (the plan's polynomial, replayed as the verification does);
    ``flight``: "zero" or "pd" (``kp``, ``kd`` toward the start posture); ``until``: "takeoff",
    "apex", "jumps:N" or "time:T"; ``friction``: d_f on the body's z rail [N].

    Returns a jumpopt.Simulation (a run that stopped early is one too: see its ``status``).
    """
    args = _jumpopt._SimulateArgs()
    args.p, args.z1, args.q, args.friction = p, z1, q, friction
    args.seed = [] if seed is None else [float(v) for v in seed]
    args.torque = os.fspath(torque)
    args.flight, args.until = flight, until
    args.kp, args.kd, args.time_limit, args.rtol = kp, kd, time_limit, rtol
    return _jumpopt._simulate(_as_robot(robot), args)


def search(robot, *, metric="body", p=(0.0, 0.2, 0.0025), z1=(0.03, 0.30, 0.0025), friction=0.0,
           calibrate_to=None, threads=0, rtol=1e-8, resolution=1e-4, seed=()):
    """The paper's Fig. 7 grid search, as ``jumpopt search`` does: maximum-torque jumps from
    every start posture of the grid (``p``, ``z1``: (start, stop, step) [m], stop included),
    the best refined to ``resolution``; ``metric``: "body" (eq. 11) or "com" (eq. 10);
    ``friction``: d_f [N]; ``calibrate_to``: a height [m] to calibrate d_f to; ``threads``: 0
    for all cores. Returns a jumpopt.SearchResult."""
    return _jumpopt._search(_as_robot(robot), metric, list(p), list(z1), friction, calibrate_to,
                            threads, rtol, resolution, [float(v) for v in seed])


def sweep(task, parameter, values, *, progress=None, output=None, resume=False, overwrite=False,
          retry_failed=False, processes=1, cold=False, verify=True, multipliers=True,
          starts=None, print_level=None, simulation_files=False):
    """Solves a task at every value of a parameter, each point warm-started from its finished
    neighbour, as ``jumpopt sweep TASK --vary PARAMETER=V1,V2,...`` does.

    ``parameter``: a name of ``task.parameters`` (goal_height, guide_friction, gear_ratio, ...);
    ``values``: the values in run order. ``progress``: called after every point with a dict
    (the row's fields, and done, total, elapsed_s). ``output``: the sweep's folder (sweep.csv,
    sweep_summary.json, points/; None: a temporary one, removed afterwards); ``resume``: keep the
    finished points of the same sweep there (``retry_failed``: solve its failed ones again);
    ``overwrite``: discard what is there. ``processes``: worker processes (1: in this process;
    0: one per core). ``cold``, ``verify``, ``multipliers`` (warm starts with the neighbour's
    multipliers), ``starts``, ``print_level``, ``simulation_files``: as the CLI's flags.

    Returns the rows (one dict per finished point, in index order: value, status, objective,
    energy, eta, T, iterations, time_s, simulated_apex, predicted_apex, simulated_energy, start,
    message, index). Ctrl-C (KeyboardInterrupt) or an exception of ``progress`` stops the sweep
    after its current point, with its files written; the exception is then raised, and the same
    call with ``resume=True`` finishes the sweep.
    """
    if resume and overwrite:
        raise ValueError("sweep: resume and overwrite exclude each other")
    if output is None and (resume or overwrite):
        raise ValueError("sweep: resume and overwrite need an output folder")
    args = _jumpopt._SweepArgs()
    args.parameter = parameter
    args.values = [float(v) for v in numpy.atleast_1d(values)]
    args.progress = progress
    args.existing = "resume" if resume else "overwrite" if overwrite else "refuse"
    args.retry_failed, args.processes, args.cold = retry_failed, processes, cold
    args.verify, args.multipliers, args.simulation_files = verify, multipliers, simulation_files
    args.starts, args.print_level = starts, print_level
    handle = as_task(task)._handle
    temporary = tempfile.mkdtemp(prefix="jumpopt-sweep-") if output is None else None
    try:
        args.output = temporary or os.fspath(output)
        run = _jumpopt._sweep(handle, args)
    finally:
        if temporary:
            shutil.rmtree(temporary, ignore_errors=True)
    if run["worker_failure"]:
        raise RuntimeError(f"{run['worker_failure']}; call sweep again with resume=True")
    return run["rows"]


def design_study(task, *, vary=(), sample=0, box=(), seed=1, method="lhs", points=None,
                 pareto=None, output=None, resume=False, overwrite=False, processes=1,
                 cold=False, verify=True, starts=None, shard=None):
    """Solves a task file at every point of a design study, as ``jumpopt study`` does
    (docs/studies.md): a grid of the ``vary`` axes ("NAME=START:STOP:STEP" or "NAME=V1,V2,..."),
    or ``sample`` points of the ``box`` sides ("NAME=LO:HI", ``seed``, ``method`` "lhs" or
    "sobol"), or the ``points`` CSV file. ``task``: a Task loaded from a file (its Task.set
    changes are kept) or a path. ``pareto``: "COL:max|min,COL:max|min" marks the front.
    ``output``: the study's folder (None: a temporary one, removed afterwards); ``resume``,
    ``overwrite``, ``processes``, ``cold``, ``verify``, ``starts``, ``shard`` ("i/n"): as the
    CLI's flags.

    Returns the rows of study.csv, one dict per finished point in index order: index,
    parameters (a dict by name), status, verification, objective, energy, eta, T,
    predicted_apex, simulated_apex, iterations, time_s, starts, objective_min, objective_max,
    pareto, start, message. Ctrl-C stops the study after its current point (the files written);
    the same call with ``resume=True`` finishes it.
    """
    if resume and overwrite:
        raise ValueError("design_study: resume and overwrite exclude each other")
    if output is None and (resume or overwrite):
        raise ValueError("design_study: resume and overwrite need an output folder")
    args = _jumpopt._DesignStudyArgs()
    args.vary, args.box, args.sample, args.seed = list(vary), list(box), int(sample), int(seed)
    args.method, args.points = method, os.fspath(points) if points else ""
    args.pareto, args.shard = pareto or "", shard or ""
    args.existing = "resume" if resume else "overwrite" if overwrite else "refuse"
    args.processes, args.cold, args.verify, args.starts = processes, cold, verify, starts
    handle = as_task(task)._handle
    temporary = tempfile.mkdtemp(prefix="jumpopt-study-") if output is None else None
    try:
        args.output = temporary or os.fspath(output)
        return _jumpopt._design_study(handle, args)
    finally:
        if temporary:
            shutil.rmtree(temporary, ignore_errors=True)


def read_sweep(output):
    """The rows of a sweep's folder (its sweep.csv), as sweep() returns them."""
    return _jumpopt._read_sweep_csv(os.path.join(os.fspath(output), "sweep.csv"))[1]


def report(dir, robot=None, png=True):
    """Builds DIR/report.html (and DIR/figures/) from the result files in DIR, as ``jumpopt
    report DIR`` does; ``robot``: the robot file to draw (None: DIR/robot.yaml). Returns a dict:
    html (the page), figures (the files written), notes (what could not be shown, and why).
    Raises InputError for a folder without results, GnuplotMissing without gnuplot."""
    return _jumpopt._report(os.fspath(dir), os.fspath(robot) if robot else "", png)


def _summary(result):
    """solution.json's summary: status, iterations, objective, h_max_predicted,
    h_max_simulated, p, z1, T, energy_J, ... (the file's names and units)."""
    return json.loads(result.solution_json)["summary"]


def _data(result):
    """solution.json's whole content as Python objects."""
    return json.loads(result.solution_json)


def _torque(result, t):
    """tau at times ``t`` [s] (a number or an array), shape (len(t), actuators): the torque
    polynomial tau(t) = sum_i c_i (t/T)^i, or with one torque per knot the linear
    interpolation of the knots (what the verification replays)."""
    times = numpy.atleast_1d(numpy.asarray(t, dtype=float))
    coefficients = result.tau_coefficients
    if coefficients.size:
        powers = (times[:, None] / result.duration) ** numpy.arange(coefficients.shape[1])
        return powers @ coefficients.T
    knots, tau = result.t, result.tau
    return numpy.column_stack([numpy.interp(times, knots, tau[:, a]) for a in range(tau.shape[1])])


Result.summary = property(_summary)
Result.data = property(_data)
Result.torque = _torque
