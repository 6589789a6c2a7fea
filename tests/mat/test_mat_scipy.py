#!/usr/bin/python3
"""solution.mat and sweep.mat read with scipy.io.loadmat: the fields docs/formats.md documents,
with their shapes and values, as a MATLAB user's script (or a Python one) would see them.

Run by CTest (tests/CMakeLists.txt, test mat_scipy_loadmat) as
    /usr/bin/python3 tests/mat/test_mat_scipy.py --cli BUILD/apps/jumpopt/jumpopt \
        --source . --work SCRATCH
It solves the paper's N = 15 max-height task and a three-point sweep with the CLI's --mat, then
runs every test_* function here (pytest-style: a plain assert each). Exits 77, which CTest
reports as skipped, when scipy is missing (Debian: apt-get install python3-scipy).
"""
import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import traceback

try:
    import numpy as np
    import scipy.io
except ImportError as error:
    print(f"SKIPPED: scipy.io.loadmat is not available ({error}); "
          "on Debian: apt-get install python3-scipy", file=sys.stderr)
    sys.exit(77)

SOLUTION_VARIABLES = ["format", "version", "robot", "task", "t", "q", "qd", "qdd", "tau",
                      "forces", "coordinates", "actuators", "constraint_rows", "feet_x",
                      "tau_coefficients", "summary", "design", "motors"]
SUMMARY_TEXT = ["status", "message", "solver_status", "objective_name", "height_metric",
                "motor_envelope"]
SUMMARY_NUMBERS = ["iterations", "solve_time_s", "objective", "constraint_violation",
                   "h_max_predicted", "h_max_simulated", "h_max_simulated_flight", "p", "z1", "T",
                   "simulated_stance_s", "max_constraint_drift_m", "best_start", "energy_J",
                   "electrical_energy_J", "simulated_energy_J", "flight_time_s"]
SWEEP_COLUMNS = ["value", "status", "objective", "energy", "eta", "T", "iterations", "time_s",
                 "simulated_apex", "index", "predicted_apex", "simulated_energy", "start",
                 "message"]
SWEEP_TEXT = {"status", "start", "message"}

# Filled by main(): the result folders the CLI wrote.
FOLDERS = {}


def load(name):
    """The default loadmat view (structs as 1x1 record arrays, cells as object arrays)."""
    return scipy.io.loadmat(os.path.join(FOLDERS[name], name + ".mat"))


def text(char):
    """A char array as str ('' loads as an empty array)."""
    return str(char[0]) if char.size else ""


def names(cell):
    """A 1xn cell of char as a list of str."""
    return [text(item) for item in cell.ravel()]


def solution_json():
    with open(os.path.join(FOLDERS["solution"], "solution.json"), encoding="utf-8") as f:
        return json.load(f)


def field(struct, name):
    return struct[name][0, 0]


def test_solution_has_every_documented_variable():
    m = load("solution")
    assert [k for k in m if not k.startswith("__")] == SOLUTION_VARIABLES
    assert text(m["format"]) == "jumpopt-solution-mat"
    assert m["version"].shape == (1, 1) and m["version"][0, 0] == 1
    assert m["__header__"].startswith(b"MATLAB 5.0 MAT-file")


def test_trajectory_matrices_are_samples_by_names():
    m, s = load("solution"), solution_json()
    n = len(s["knots"]["t"])
    coordinates, actuators, rows = s["coordinates"], s["actuators"], s["constraint_rows"]
    assert m["t"].shape == (n, 1)
    for key in ["q", "qd", "qdd"]:
        assert m[key].shape == (n, len(coordinates)), key
    assert m["tau"].shape == (n, len(actuators))
    assert m["forces"].shape == (n, len(rows))
    assert names(m["coordinates"]) == coordinates
    assert names(m["actuators"]) == actuators
    assert names(m["constraint_rows"]) == rows
    assert m["coordinates"].shape == (1, len(coordinates))


def test_trajectory_values_equal_solution_json():
    m, s = load("solution"), solution_json()
    knots = s["knots"]
    assert np.array_equal(m["t"][:, 0], np.array(knots["t"]))
    for column, name in enumerate(s["coordinates"]):
        assert np.array_equal(m["q"][:, column], np.array(knots["q"][name])), name
        assert np.array_equal(m["qd"][:, column], np.array(knots["qd"][name])), name
    for column, name in enumerate(s["actuators"]):
        assert np.array_equal(m["tau"][:, column], np.array(knots["tau"][name])), name
    for column, name in enumerate(s["constraint_rows"]):
        assert np.array_equal(m["forces"][:, column], np.array(knots["force"][name])), name


def test_summary_struct_holds_the_json_scalars():
    m, s = load("solution"), solution_json()
    summary = m["summary"]
    assert summary.shape == (1, 1)
    assert list(summary.dtype.names) == SUMMARY_TEXT + SUMMARY_NUMBERS
    assert text(field(summary, "status")) == s["summary"]["status"] == "solved"
    for name in SUMMARY_NUMBERS:
        assert field(summary, name).shape == (1, 1), name
    # Every field but flight_time_s (the gait's) is solution.json's summary field of that name,
    # a null there being NaN here; numbers exactly (their 8 bytes are copied).
    for name in SUMMARY_TEXT[:-1]:
        assert text(field(summary, name)) == s["summary"][name], name
    assert text(field(summary, "motor_envelope")) == s["motor_envelope"]
    for name in SUMMARY_NUMBERS[:-1]:
        value, expected = field(summary, name)[0, 0], s["summary"][name]
        if expected is None:
            assert math.isnan(value), name
        else:
            assert value == expected, name
    # A single jump has no flight time of a gait: NaN, as a null would be.
    assert math.isnan(field(summary, "flight_time_s")[0, 0])


def test_design_motors_and_torque_polynomial():
    m, s = load("solution"), solution_json()
    design = m["design"]
    assert list(design.dtype.names) == ["gear_ratio", "gear_ratio_names", "gear_ratio_free",
                                        "link_lengths", "link_lengths_names", "link_lengths_free"]
    gears = s["design"]["gear_ratio"]
    assert names(field(design, "gear_ratio_names")) == sorted(gears)
    assert field(design, "gear_ratio").shape == (1, len(gears))
    assert field(design, "gear_ratio_free").dtype == np.uint8
    motors = m["motors"]
    assert names(field(motors, "names")) == s["actuators"]
    assert field(motors, "tau_peak").shape == (1, len(s["actuators"]))
    coefficients = s["tau_polynomial"]["coefficients"]
    terms = len(next(iter(coefficients.values())))
    assert m["tau_coefficients"].shape == (len(s["actuators"]), terms)
    for row, name in enumerate(s["actuators"]):
        assert np.array_equal(m["tau_coefficients"][row], np.array(coefficients[name])), name


def test_sweep_is_a_struct_of_columns_with_the_csv_names():
    m = load("sweep")
    assert text(m["format"]) == "jumpopt-sweep-mat"
    assert text(m["parameter"]) == "guide_friction"
    assert names(m["columns"]) == SWEEP_COLUMNS
    sweep = m["sweep"]
    assert list(sweep.dtype.names) == SWEEP_COLUMNS
    with open(os.path.join(FOLDERS["sweep"], "sweep.csv"), encoding="utf-8") as f:
        lines = [line for line in f.read().splitlines() if not line.startswith("#")]
    assert lines[0] == ",".join(SWEEP_COLUMNS)
    rows = len(lines) - 1
    assert rows == 3
    for name in SWEEP_COLUMNS:
        assert field(sweep, name).shape == (rows, 1), name
        assert (field(sweep, name).dtype == object) == (name in SWEEP_TEXT), name
    assert [text(v) for v in field(sweep, "status")[:, 0]] == ["solved"] * 3
    assert np.allclose(field(sweep, "value")[:, 0], [0.0, 0.2, 0.4], rtol=0, atol=1e-12)


def run_cli(cli, arguments, log):
    with open(log, "w", encoding="utf-8") as out:
        code = subprocess.call([cli] + arguments, stdout=out, stderr=subprocess.STDOUT)
    if code != 0:
        with open(log, encoding="utf-8") as f:
            sys.exit(f"jumpopt {' '.join(arguments)} failed ({code}):\n{f.read()}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cli", required=True)
    parser.add_argument("--source", required=True)
    parser.add_argument("--work", required=True)
    args = parser.parse_args()
    shutil.rmtree(args.work, ignore_errors=True)
    os.makedirs(args.work)
    task = os.path.join(args.source, "examples", "tasks", "single_leg_max_height.yaml")
    FOLDERS["solution"] = os.path.join(args.work, "solve")
    FOLDERS["sweep"] = os.path.join(args.work, "sweep")
    run_cli(args.cli, ["solve", task, "-o", FOLDERS["solution"], "--no-report", "--mat"],
            os.path.join(args.work, "solve.log"))
    run_cli(args.cli, ["sweep", task, "--vary", "guide_friction=0:0.4:0.2", "--knots", "10",
                       "-o", FOLDERS["sweep"], "--no-verify", "--no-report", "--mat"],
            os.path.join(args.work, "sweep.log"))
    tests = [(name, f) for name, f in sorted(globals().items()) if name.startswith("test_")]
    failed = 0
    for name, test in tests:
        try:
            test()
            print(f"PASSED {name}")
        except Exception:  # a failed assert, or a field that is not there
            failed += 1
            print(f"FAILED {name}\n{traceback.format_exc()}")
    print(f"{len(tests) - failed} passed, {failed} failed (scipy {scipy.__version__})")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
