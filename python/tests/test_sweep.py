"""jumpopt.sweep: a 3-point sweep against the CLI's rows, progress, Ctrl-C and resume."""

import csv
import os
import signal
import subprocess
import sys
import textwrap

import pytest

import jumpopt
from conftest import MIN_ENERGY, run_cli

VALUES = [0.5, 0.6, 0.7]
# Rows of the same deterministic solves agree to the last bit; the wall time is the machine's.
TOLERANCE = 1e-9
NUMBERS = ["value", "objective", "energy", "eta", "T", "simulated_apex", "predicted_apex",
           "simulated_energy"]


def quick_task():
    """The paper's minimum-energy task (Fig. 8) at N = 15: a fraction of a second a point."""
    task = jumpopt.Task.load(MIN_ENERGY)
    task.set("knots", 15)
    return task


def assert_rows_equal(ours, theirs):
    assert len(ours) == len(theirs)
    for a, b in zip(ours, theirs):
        assert (a["index"], a["status"], a["iterations"], a["start"]) == \
               (b["index"], b["status"], b["iterations"], b["start"])
        for name in NUMBERS:
            assert a[name] == pytest.approx(b[name], rel=TOLERANCE, abs=TOLERANCE, nan_ok=True), name


@pytest.fixture(scope="module")
def cli_rows(tmp_path_factory):
    out = tmp_path_factory.mktemp("cli_sweep")
    run_cli("sweep", MIN_ENERGY, "--vary", "goal_height=0.5,0.6,0.7", "--set", "knots=15",
            "--processes", "1", "--no-report", "-o", out)
    return jumpopt.read_sweep(out)


def test_a_three_point_sweep_equals_the_clis_rows(cli_rows, tmp_path):
    rows = jumpopt.sweep(quick_task(), "goal_height", VALUES, output=tmp_path)
    assert [r["status"] for r in rows] == ["solved"] * 3
    assert_rows_equal(rows, cli_rows)
    assert jumpopt.read_sweep(tmp_path) == rows
    assert (tmp_path / "sweep_summary.json").exists() and (tmp_path / "points").is_dir()


def test_a_task_changed_in_python_sweeps_to_the_same_rows(cli_rows):
    task = jumpopt.Task.load(MIN_ENERGY)
    task["knots"] = 15  # a field, not a setting: the request is built from the checked task
    assert task.path is None
    assert_rows_equal(jumpopt.sweep(task, "goal_height", VALUES), cli_rows)


def test_progress_is_called_after_every_point(tmp_path):
    seen = []
    jumpopt.sweep(quick_task(), "goal_height", VALUES, progress=seen.append, output=tmp_path)
    assert [p["done"] for p in seen] == [1, 2, 3]
    assert all(p["total"] == 3 and p["status"] == "solved" for p in seen)


def test_an_exception_of_progress_stops_after_the_point_and_resume_finishes(tmp_path, cli_rows):
    def stop_at_two(info):
        if info["done"] == 2:
            raise LookupError("enough")

    with pytest.raises(LookupError):
        jumpopt.sweep(quick_task(), "goal_height", VALUES, progress=stop_at_two, output=tmp_path)
    assert len(jumpopt.read_sweep(tmp_path)) == 2
    rows = jumpopt.sweep(quick_task(), "goal_height", VALUES, output=tmp_path, resume=True)
    assert_rows_equal(rows, cli_rows)


SWEEP_SCRIPT = textwrap.dedent("""
    import sys
    import jumpopt
    task = jumpopt.Task.load(sys.argv[1])
    task.set("knots", 15)
    def progress(info):
        print("point", info["done"], flush=True)
    try:
        jumpopt.sweep(task, "goal_height", [0.4, 0.5, 0.6, 0.7, 0.8, 0.9], progress=progress,
                      output=sys.argv[2])
    except KeyboardInterrupt:
        print("interrupted", flush=True)
        sys.exit(130)
    print("finished", flush=True)
""")


def test_ctrl_c_stops_a_sweep_after_its_point_and_resume_finishes_it(tmp_path):
    out = tmp_path / "sweep"
    child = subprocess.Popen([sys.executable, "-c", SWEEP_SCRIPT, str(MIN_ENERGY), str(out)],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                             env=os.environ.copy())
    assert child.stdout.readline().strip() == "point 1"
    child.send_signal(signal.SIGINT)
    stdout, stderr = child.communicate()
    assert child.returncode == 130, stderr
    assert stdout.strip().endswith("interrupted")
    finished = jumpopt.read_sweep(out)
    assert 1 <= len(finished) < 6  # stopped after the point it was on, its files written
    with open(out / "sweep.csv") as f:
        assert sum(1 for row in csv.reader(f) if row and not row[0].startswith("#")) == len(finished) + 1

    values = [0.4, 0.5, 0.6, 0.7, 0.8, 0.9]
    resumed = jumpopt.sweep(quick_task(), "goal_height", values, output=out, resume=True)
    straight = jumpopt.sweep(quick_task(), "goal_height", values)
    assert len(resumed) == 6
    # A resumed sweep starts its first point from the saved neighbour's multipliers, exactly
    # as the uninterrupted one did.
    assert_rows_equal(resumed, straight)


def test_an_existing_sweep_is_refused_without_resume_or_overwrite(tmp_path):
    jumpopt.sweep(quick_task(), "goal_height", [0.5], output=tmp_path)
    with pytest.raises(jumpopt.InputError) as error:
        jumpopt.sweep(quick_task(), "goal_height", [0.5], output=tmp_path)
    assert error.value.file.endswith("sweep.csv")
    assert len(jumpopt.sweep(quick_task(), "goal_height", [0.6], output=tmp_path, overwrite=True)) == 1
    with pytest.raises(ValueError):
        jumpopt.sweep(quick_task(), "goal_height", [0.6], output=tmp_path, resume=True, overwrite=True)


def test_an_unknown_parameter_is_an_input_error():
    with pytest.raises(jumpopt.InputError) as error:
        jumpopt.sweep(quick_task(), "no_such_parameter", [1.0])
    assert "goal_height" in str(error.value)


def test_a_bad_value_is_a_row_not_an_exception():
    (row,) = jumpopt.sweep(quick_task(), "mu", [-1.0])
    assert row["status"] == "invalid" and row["message"]


def test_a_python_sweep_of_the_task_file_resumes_the_clis(tmp_path):
    # The same request as the CLI's (the file, the parameter, the values): the same fingerprint,
    # so resume=True finds every point finished instead of refusing another sweep.
    from conftest import MAX_HEIGHT
    run_cli("sweep", MAX_HEIGHT, "--vary", "guide_friction=0,1", "--processes", "1", "--no-report",
            "-o", tmp_path)
    solved_again = []
    rows = jumpopt.sweep(MAX_HEIGHT, "guide_friction", [0, 1], output=tmp_path, resume=True,
                         progress=solved_again.append)
    assert len(rows) == 2 and solved_again == []
    with pytest.raises(jumpopt.InputError) as error:
        jumpopt.sweep(MAX_HEIGHT, "guide_friction", [0, 2], output=tmp_path, resume=True)
    assert "different sweep" in error.value.message
