"""jumpopt.solve on a contact sequence (issue 21): the two-DOF leg's forward jump with 7 knots a
phase, its plan as arrays against its own sequence.json, the CLI's files, and bad arguments."""

import json

import numpy
import pytest

import jumpopt
from conftest import TASKS, run_cli

FORWARD_JUMP = TASKS / "two_dof_leg_forward_jump.yaml"


def short_forward_jump():
    """The example with 7 knots a phase: the same sequence, solved in seconds."""
    task = jumpopt.Task.load(FORWARD_JUMP)
    phases = task["phases"]
    for phase in phases:
        phase["knots"] = 7
    task["phases"] = phases
    return task


@pytest.fixture(scope="module")
def result():
    return jumpopt.solve(short_forward_jump(), starts=1)


def test_solve_takes_a_sequence_and_returns_its_plan(result):
    assert isinstance(result, jumpopt.SequenceResult)
    assert result.success and result.status in ("solved", "contradicted")
    # The solved plan was simulated: the status follows the verdict.
    assert result.verification.startswith("contradicted" if result.status == "contradicted"
                                          else "verified")
    assert result.converged_starts == 1
    assert result.coordinates == ["x", "z", "hip", "knee"]
    assert result.t.shape == (21,) and result.phase.shape == (21,)
    assert result.q.shape == (21, 4) and result.qd.shape == (21, 4) and result.tau.shape[0] == 21
    assert list(result.phase) == [0] * 7 + [1] * 7 + [2] * 7
    assert len(result.durations) == 3
    assert result.distance > 0.1  # it jumps forward
    assert result.flight_time == result.durations[1]


def test_the_arrays_are_the_knots_of_sequence_json(result):
    data = result.data
    assert data["format"] == "jumpopt-sequence"
    assert data["summary"]["distance_m"] == result.distance
    assert [p["name"] for p in data["phases"]] == ["push", "flight", "land"]
    numpy.testing.assert_array_equal(result.t, data["knots"]["t"])
    for i, name in enumerate(result.coordinates):
        numpy.testing.assert_array_equal(result.q[:, i], data["knots"]["q"][name])
        numpy.testing.assert_array_equal(result.qd[:, i], data["knots"]["qd"][name])
    for i, name in enumerate(result.actuators):
        numpy.testing.assert_array_equal(result.tau[:, i], data["knots"]["tau"][name])


def test_save_writes_the_clis_files(result, tmp_path):
    result.save(tmp_path)
    saved = json.loads((tmp_path / "sequence.json").read_text())
    assert saved["summary"]["objective"] == result.objective
    assert (tmp_path / "sequence_knots.csv").is_file() and (tmp_path / "robot.yaml").is_file()


def test_the_cli_solves_the_same_sequence(result, tmp_path):
    # --accept-unverified: the simulation contradicts this coarse plan (docs/method.md,
    # "Verifying a sequence"); the exit code is 0 with a warning then.
    done = run_cli("solve", FORWARD_JUMP, "--knots", 7, "--starts", 1, "-o", tmp_path,
                   "--no-report", "--accept-unverified")
    assert "distance" in done.stdout
    cli = json.loads((tmp_path / "sequence.json").read_text())
    # The same library call on the same task: deterministic, so the same iterate.
    assert cli["summary"]["iterations"] == result.iterations
    assert cli["summary"]["objective"] == pytest.approx(result.objective, rel=1e-9)


def test_a_warm_start_from_the_saved_sequence_ends_at_once_at_its_objective(result, tmp_path):
    # As `jumpopt solve --warm-start`: start 0 from the saved plan, not from its guess.
    result.save(tmp_path)
    warm = jumpopt.solve(short_forward_jump(), starts=1, warm_start=tmp_path / "sequence.json")
    assert warm.success
    assert warm.iterations < result.iterations / 5
    assert warm.objective == pytest.approx(result.objective, rel=1e-6)


def test_a_warm_start_of_other_knots_is_refused_naming_the_field(result, tmp_path):
    result.save(tmp_path)
    task = short_forward_jump()
    phases = task["phases"]
    phases[1]["knots"] = 8
    task["phases"] = phases
    with pytest.raises(jumpopt.InputError, match=r"phases\[1\]\.knots: is 7"):
        jumpopt.solve_sequence(task, warm_start=tmp_path / "sequence.json")


def test_a_single_jumps_arguments_are_refused_for_a_sequence():
    with pytest.raises(ValueError, match="sequence"):
        jumpopt.solve(short_forward_jump(), processes=2)
    with pytest.raises(jumpopt.InputError, match="starts"):
        jumpopt.solve_sequence(short_forward_jump(), starts=0)
