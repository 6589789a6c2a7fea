"""jumpopt.solve: the paper's max-height solve (Sec. IV-B, N = 15) against the CLI's, the
result's arrays and files, failed solves as values."""

import os

import numpy
import pytest

import jumpopt
from conftest import MAX_HEIGHT, read_json

# The CLI and Python run the same library call on the same task: the solve is deterministic, so
# they agree to the last bit; 1e-9 is the bound, loose enough for a reordered sum.
TOLERANCE = 1e-9
SUMMARY_NUMBERS = ["objective", "h_max_predicted", "h_max_simulated", "h_max_simulated_flight",
                   "p", "z1", "T", "energy_J", "simulated_energy_J", "simulated_stance_s"]


def test_the_max_height_solve_equals_the_clis(max_height_result, max_height_cli):
    cli = read_json(max_height_cli / "solution.json")
    ours = max_height_result.data
    assert ours["summary"]["status"] == cli["summary"]["status"] == "solved"
    assert ours["summary"]["iterations"] == cli["summary"]["iterations"]
    for name in SUMMARY_NUMBERS:
        assert ours["summary"][name] == pytest.approx(cli["summary"][name], rel=TOLERANCE, abs=TOLERANCE), name
    for kind in ["q", "qd", "qdd", "tau", "force"]:
        for column, values in cli["knots"][kind].items():
            numpy.testing.assert_allclose(ours["knots"][kind][column], values, rtol=TOLERANCE, atol=TOLERANCE)
    numpy.testing.assert_allclose(ours["knots"]["t"], cli["knots"]["t"], rtol=TOLERANCE, atol=TOLERANCE)


def test_the_arrays_are_the_knots_of_solution_json(max_height_result):
    r = max_height_result
    data = r.data
    assert r.coordinates == ["x", "z", "hip", "knee"] and r.actuators == ["hip"]
    assert r.t.shape == (15,) and r.q.shape == (15, 4) and r.qd.shape == (15, 4)
    assert r.qdd.shape == (15, 4) and r.tau.shape == (15, 1)
    assert r.forces.shape == (15, len(r.constraint_rows))
    for i, name in enumerate(r.coordinates):
        numpy.testing.assert_array_equal(r.q[:, i], data["knots"]["q"][name])
    for i, row in enumerate(r.constraint_rows):
        numpy.testing.assert_array_equal(r.forces[:, i], data["knots"]["force"][row])


def test_status_and_summary(max_height_result):
    r = max_height_result
    assert r.status == "solved" and r.success and r.iterations > 0
    assert not r.contradicted  # the simulation confirms the plan (within 3.2 % at N = 15)
    s = r.summary
    assert s["h_max_predicted"] == pytest.approx(r.predicted_apex, rel=1e-15)
    # The paper's optimum: about 2 m (README: 2.07 m simulated at N = 60; N = 15 predicts 3 % low).
    assert 1.9 < s["h_max_predicted"] < 2.2
    assert 0.0 <= s["p"] <= 0.3 and s["T"] > 0.03
    labels = [label for label, _ in r.summary_lines]
    assert "status" in labels and "h_max" in labels
    assert "h_max" in str(r)


def test_the_torque_polynomial_gives_the_knot_torques(max_height_result):
    r = max_height_result
    assert r.tau_coefficients.shape == (1, 6)  # order S = 5
    # tau at the knots is the polynomial there (the NLP's definition): equal to rounding.
    numpy.testing.assert_allclose(r.torque(r.t), r.tau, rtol=1e-12, atol=1e-12)
    assert r.torque(0.5 * r.duration).shape == (1, 1)


def test_the_verification_is_a_simulation(max_height_result):
    sim = max_height_result.simulation
    assert sim.ok and sim.status == "completed"
    assert sim.data["take_off"] is not None
    assert sim.q.shape == (sim.t.size, 4) and sim.tau.shape == (sim.t.size, 1)
    assert sim.forces.shape == (sim.t.size, 2)
    assert max_height_result.summary["h_max_simulated_flight"] == pytest.approx(sim.body_apex, rel=1e-12)


def test_save_writes_the_clis_files(max_height_result, max_height_cli, tmp_path):
    max_height_result.save(tmp_path)
    cli_files = sorted(f for f in os.listdir(max_height_cli))
    assert sorted(os.listdir(tmp_path)) == cli_files
    ours, cli = read_json(tmp_path / "solution.json"), read_json(max_height_cli / "solution.json")
    for data in (ours, cli):
        for timing in ("solve_time_s",):
            data["summary"].pop(timing)
        for start in data["starts"]:
            start.pop("time_s")
    assert ours == cli
    assert (tmp_path / "knots.csv").read_text() == (max_height_cli / "knots.csv").read_text()
    assert (tmp_path / "torque.csv").read_text() == (max_height_cli / "torque.csv").read_text()


def test_without_verification_there_is_no_simulation():
    result = jumpopt.solve(MAX_HEIGHT, verify=False)
    assert result.success and result.simulation is None
    assert result.summary["h_max_simulated"] is None


def test_a_failed_solve_is_a_result_with_its_status():
    task = jumpopt.Task.load(MAX_HEIGHT)
    task["solver"] = {"max_iterations": 1}
    result = jumpopt.solve(task)
    assert result.status == "IterationLimit" and not result.success
    assert result.q.shape == (15, 4)  # the last iterate
    assert result.summary["status"] == "IterationLimit"


def test_a_warm_start_from_a_saved_solution_converges_at_once(max_height_result, tmp_path):
    max_height_result.save(tmp_path)
    warm = jumpopt.solve(MAX_HEIGHT, warm_start=tmp_path / "solution.json")
    assert warm.success and warm.iterations <= max_height_result.iterations
    assert warm.predicted_apex == pytest.approx(max_height_result.predicted_apex, rel=1e-6)


def test_solve_arguments_are_checked_as_the_clis_flags():
    with pytest.raises(jumpopt.InputError) as error:
        jumpopt.solve(MAX_HEIGHT, starts=0)
    assert error.value.file == "starts"
    with pytest.raises(jumpopt.InputError):
        jumpopt.solve(MAX_HEIGHT, warm_start="/no/such/solution.json")


def test_a_changed_task_solves_as_the_cli_with_set(tmp_path):
    from conftest import run_cli
    task = jumpopt.Task.load(MAX_HEIGHT)
    task.set("guide_friction", 9.126)
    ours = jumpopt.solve(task, verify=False)
    run_cli("solve", MAX_HEIGHT, "--set", "guide_friction=9.126", "--no-verify", "--no-report", "-o", tmp_path)
    cli = read_json(tmp_path / "solution.json")
    assert ours.summary["h_max_predicted"] == pytest.approx(cli["summary"]["h_max_predicted"], rel=TOLERANCE)
    assert ours.summary["h_max_predicted"] < 1.9  # friction lowers the jump


def test_a_solve_releases_the_gil():
    # A second thread notes the time as it runs while the main thread solves. With the GIL held
    # through the C++ call it could not run between a call's start plus one switch interval
    # (5 ms) and the call's end; released, it runs all along. A solve (N = 60) takes 75 ms on an
    # idle machine and half a second on a loaded one, so the test solves until the calls' inner
    # windows (each call less 4 switch intervals at either end) add up to 0.1 s: a sample seen
    # inside a window is one the second thread took while a call ran.
    import sys
    import threading
    import time

    task = jumpopt.Task.load(MAX_HEIGHT)
    task.set("knots", 60)
    seen, done = [], threading.Event()

    def note_times():
        while not done.is_set():
            seen.append(time.perf_counter())
            time.sleep(0.001)

    margin = 4 * sys.getswitchinterval()
    windows, calls = [], 0
    thread = threading.Thread(target=note_times)
    thread.start()
    try:
        # At most 100 calls: on a machine where every call is shorter than two margins no window
        # opens, and the assertion below fails rather than the loop running on.
        while sum(b - a for a, b in windows) < 0.1 and calls < 100:
            calls += 1
            start = time.perf_counter()
            result = jumpopt.solve(task, verify=False)
            end = time.perf_counter()
            assert result.success
            if end - start > 2 * margin:
                windows.append((start + margin, end - margin))
    finally:
        done.set()
        thread.join()
    inside = [t for t in seen if any(a < t < b for a, b in windows)]
    assert sum(b - a for a, b in windows) >= 0.1 and len(inside) >= 10
