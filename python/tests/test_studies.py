"""jumpopt.simulate, jumpopt.search and jumpopt.report against the CLI's commands."""

import numpy
import pytest

import jumpopt
from conftest import SINGLE_LEG, read_json, run_cli


def test_simulate_equals_the_cli_simulate(tmp_path):
    run_cli("simulate", SINGLE_LEG, "--p", "0.0775", "--z1", "0.03", "--until", "apex",
            "--no-report", "-o", tmp_path)
    cli = read_json(tmp_path / "simulation.json")
    sim = jumpopt.simulate(SINGLE_LEG, p=0.0775, z1=0.03, until="apex")
    assert sim.ok and sim.status == cli["status"]
    # The same integration of the same start: the same samples to the bit.
    assert sim.data["apex"] == cli["apex"]
    numpy.testing.assert_array_equal(sim.t, cli["history"]["t"])
    numpy.testing.assert_array_equal(sim.q[:, 1], cli["history"]["q.z"])


def test_simulate_from_coordinates_with_zero_torque_falls():
    leg = jumpopt.Robot.load(SINGLE_LEG)
    sim = jumpopt.simulate(leg, q=[0.0, 0.2, -1.0, 2.0], torque="zero", until="time:0.05")
    assert sim.q.shape[1] == 4
    assert sim.q[-1, 1] < sim.q[0, 1]  # no torque, no ground yet: the body falls


def test_simulate_replays_a_torque_file(tmp_path):
    path = tmp_path / "torque.csv"
    path.write_text("t [s],hip [N m]\n0,10\n0.2,10\n")
    sim = jumpopt.simulate(SINGLE_LEG, torque=path, until="takeoff")
    assert sim.ok and sim.tau.max() <= 10.0 + 1e-12


def test_simulate_replays_a_solutions_torque_csv_as_its_verification(max_height_cli):
    # The CLI's solve folder: its torque.csv (the plan's polynomial) from its first knot, to the
    # apex, is the run the solve's own verification made, so the apex is the same number.
    solution = read_json(max_height_cli / "solution.json")
    q0 = [solution["knots"]["q"][name][0] for name in solution["coordinates"]]
    sim = jumpopt.simulate(max_height_cli / "robot.yaml", q=q0,
                           torque=max_height_cli / "torque.csv", until="apex")
    verification = read_json(max_height_cli / "simulation.json")
    assert sim.ok
    assert sim.data["apex"]["body"] == pytest.approx(verification["apex"]["body"], abs=1e-6)


def test_simulate_save_writes_the_clis_files(tmp_path):
    jumpopt.simulate(SINGLE_LEG).save(tmp_path)
    assert {"simulation.csv", "simulation.json", "robot.yaml"} <= {p.name for p in tmp_path.iterdir()}


def test_simulate_arguments_are_input_errors_naming_them():
    with pytest.raises(jumpopt.InputError) as error:
        jumpopt.simulate(SINGLE_LEG, until="forever")
    assert error.value.field == "until"
    with pytest.raises(jumpopt.InputError) as error:
        jumpopt.simulate(SINGLE_LEG, seed=[1.0])
    assert error.value.field == "seed"
    with pytest.raises(jumpopt.InputError) as error:
        jumpopt.simulate(SINGLE_LEG, flight="hover")
    assert error.value.field == "flight"


def test_search_equals_the_cli_search(tmp_path):
    run_cli("search", SINGLE_LEG, "--metric", "body", "--p", "0.06:0.09:0.01",
            "--z1", "0.03:0.05:0.01", "--threads", "1", "-o", tmp_path, "--no-report")
    cli = read_json(tmp_path / "search.json")
    result = jumpopt.search(SINGLE_LEG, metric="body", p=(0.06, 0.09, 0.01),
                            z1=(0.03, 0.05, 0.01), threads=1)
    assert result.feasible and len(result.points) == 4 * 3
    assert result.data["search"]["refined"] == cli["search"]["refined"]
    # The paper's optimum (Fig. 7): p = 7.75 cm, z1 = 3 cm, about 2.07 m (body metric).
    assert result.refined["h_max_body"] == pytest.approx(2.07, abs=0.02)
    assert "h_max" in str(result)


def test_search_arguments_are_checked():
    with pytest.raises(jumpopt.InputError) as error:
        jumpopt.search(SINGLE_LEG, metric="tallest")
    assert error.value.field == "metric"
    with pytest.raises(jumpopt.InputError):
        jumpopt.search(SINGLE_LEG, p=(0.1, 0.2))


def test_report_builds_the_page(max_height_result, tmp_path):
    max_height_result.save(tmp_path)
    written = jumpopt.report(tmp_path, png=False)
    assert written["html"] == str(tmp_path / "report.html")
    page = (tmp_path / "report.html").read_text()
    assert "<canvas" in page and len(written["figures"]) >= 4


def test_report_of_an_empty_folder_is_an_input_error(tmp_path):
    with pytest.raises(jumpopt.InputError):
        jumpopt.report(tmp_path)
