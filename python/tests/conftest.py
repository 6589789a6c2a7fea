"""Shared fixtures of the jumpopt Python tests: where the sources and the CLI are (CTest sets
JUMPOPT_SOURCE_DIR and JUMPOPT_CLI, python/CMakeLists.txt), a runner for the CLI, and the
paper's max-height solve, solved once per session by the CLI and by Python."""

import json
import os
import pathlib
import subprocess

import pytest

import jumpopt

SOURCE_DIR = pathlib.Path(
    os.environ.get("JUMPOPT_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
CLI = os.environ.get("JUMPOPT_CLI", str(SOURCE_DIR / "build" / "apps" / "jumpopt" / "jumpopt"))
TASKS = SOURCE_DIR / "examples" / "tasks"
ROBOTS = SOURCE_DIR / "robots"
MAX_HEIGHT = TASKS / "single_leg_max_height.yaml"
MIN_ENERGY = TASKS / "single_leg_min_energy.yaml"
SINGLE_LEG = ROBOTS / "single_dof_leg.yaml"


def run_cli(*args, check=True):
    """Runs the jumpopt CLI; returns the CompletedProcess (text output)."""
    done = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True)
    if check and done.returncode != 0:
        raise AssertionError(f"jumpopt {' '.join(map(str, args))} failed ({done.returncode}):\n"
                             f"{done.stdout}\n{done.stderr}")
    return done


@pytest.fixture(scope="session")
def max_height_cli(tmp_path_factory):
    """The CLI's solve of the paper's max-height task (N = 15): its folder."""
    out = tmp_path_factory.mktemp("cli_solve")
    run_cli("solve", MAX_HEIGHT, "-o", out, "--no-report")
    return out


@pytest.fixture(scope="session")
def max_height_result():
    """jumpopt.solve of the same task."""
    return jumpopt.solve(jumpopt.Task.load(MAX_HEIGHT))


def read_json(path):
    with open(path) as f:
        return json.load(f)
