"""Every exception the package raises, and what it carries."""

import pytest

import jumpopt
from conftest import MAX_HEIGHT, SINGLE_LEG


def test_input_error_is_a_value_error_carrying_file_field_and_message(tmp_path):
    robot = tmp_path / "bad.yaml"
    robot.write_text(SINGLE_LEG.read_text().replace("mass: 0.085", "mass: -1", 1))
    with pytest.raises(ValueError) as error:
        jumpopt.Robot.load(robot)
    assert isinstance(error.value, jumpopt.InputError)
    assert error.value.file == str(robot)
    assert error.value.field == "joints[0].link.mass"
    assert error.value.message and str(error.value).startswith(f"{robot}: joints[0].link.mass: ")


def test_a_missing_file_is_an_input_error_naming_it():
    with pytest.raises(jumpopt.InputError) as error:
        jumpopt.Task.load("/no/such/task.yaml")
    assert "/no/such/task.yaml" in str(error.value)


def test_invalid_yaml_is_an_input_error(tmp_path):
    task = tmp_path / "task.yaml"
    task.write_text("knots: [15\n")
    with pytest.raises(jumpopt.InputError) as error:
        jumpopt.Task.load(task)
    assert error.value.file == str(task)


def test_an_array_of_the_wrong_size_is_a_value_error():
    leg = jumpopt.Robot.load(SINGLE_LEG)
    with pytest.raises(ValueError, match="q"):
        leg.mass_matrix([0.0, 0.1])
    with pytest.raises(ValueError):
        leg.nonlinear_effects([0.0] * 4, [[0.0] * 4])


def test_an_unknown_foot_is_a_value_error():
    with pytest.raises(ValueError, match="heel"):
        jumpopt.Robot.load(SINGLE_LEG).contact_jacobian([0.0] * 4, feet=["heel"])


def test_an_argument_of_the_wrong_type_is_a_type_error():
    with pytest.raises(TypeError):
        jumpopt.Robot.load(42)
    with pytest.raises(TypeError):
        jumpopt.simulate(42)


def test_gnuplot_missing_is_a_runtime_error(max_height_result, tmp_path, monkeypatch):
    max_height_result.save(tmp_path)
    monkeypatch.setenv("JUMPOPT_GNUPLOT", str(tmp_path / "no-gnuplot"))
    with pytest.raises(RuntimeError) as error:
        jumpopt.report(tmp_path)
    assert isinstance(error.value, jumpopt.GnuplotMissing)


def test_a_failed_solve_is_not_an_exception():
    task = jumpopt.Task.load(MAX_HEIGHT)
    task["solver"] = {"max_iterations": 1}
    assert not jumpopt.solve(task, verify=False).success


def test_a_bad_option_of_a_sweep_is_a_value_error():
    with pytest.raises(ValueError):
        jumpopt.sweep(MAX_HEIGHT, "goal_height", [1.0], resume=True)
    with pytest.raises(jumpopt.InputError):
        jumpopt.sweep(MAX_HEIGHT, "goal_height", [])
