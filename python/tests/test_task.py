"""jumpopt.Task: task files loaded, read and changed in Python with the task file's checks."""

import pytest

import jumpopt
from conftest import MAX_HEIGHT, SINGLE_LEG, TASKS


@pytest.fixture
def task():
    return jumpopt.Task.load(MAX_HEIGHT)


def test_load_reads_the_task_file(task):
    assert task.name == "single_leg_max_height"
    assert task.knots == 15 and task.order == 5
    assert task.transcription == "acceleration" and task.scheme == "trapezoidal"
    assert task.objective["body_height"] == 1.0
    assert task.goal_height is None
    assert task.path == str(MAX_HEIGHT)
    assert task.robot.coordinates == ["x", "z", "hip", "knee"]
    assert task["feet"]["foot"] == {"x": 0.0775, "free": True, "bounds": [0.0, 0.3]}
    assert task["solver"] == {"mu_init": 0.001}


def test_a_changed_field_is_checked_and_applied(task):
    task["knots"] = 30
    assert task.knots == 30
    assert task.path is None  # no longer the file's content
    task.update(objective={"energy": 1.0}, goal_height=0.8)
    assert task.objective["energy"] == 1.0 and task.goal_height == 0.8


def test_a_bad_field_raises_input_error_naming_it_and_changes_nothing(task):
    with pytest.raises(jumpopt.InputError) as error:
        task["knots"] = 0
    assert error.value.field == "knots"
    assert error.value.file == str(MAX_HEIGHT)
    assert task.knots == 15 and task["knots"] == 15 and task.path == str(MAX_HEIGHT)


def test_a_bad_nested_field_names_its_path(task):
    with pytest.raises(jumpopt.InputError) as error:
        task["duration"] = {"initial": 0.09, "free": True, "bounds": [0.2, 0.03]}
    assert error.value.field.startswith("duration")


def test_an_unknown_field_is_an_input_error(task):
    with pytest.raises(jumpopt.InputError) as error:
        task["no_such_field"] = 1
    assert "no_such_field" in str(error.value)


def test_set_holds_a_named_parameter_with_the_sweep_checks(task):
    task.set("knots", 20)
    assert task.knots == 20 and task.settings == ["knots=20.0"]
    assert task.path == str(MAX_HEIGHT)  # the file, with a setting on top (as --set)
    with pytest.raises(jumpopt.InputError) as error:
        task.set("no_such_parameter", 1.0)
    assert error.value.file == "Task.set"
    assert "goal_height" in error.value.message  # the message lists the valid names
    assert task.settings == ["knots=20.0"]


def test_set_takes_numbers_only(task):
    with pytest.raises(TypeError):
        task.set("knots", "20")


def test_parameters_list_the_sweep_names(task):
    names = " ".join(task.parameters)
    assert "goal_height" in names and "gear_ratio" in names and "link_length.femur" in names


def test_a_task_from_a_dict_equals_the_loaded_one(task):
    data = task.to_dict()
    built = jumpopt.Task(data, base_dir=TASKS, label="built")
    assert built.knots == task.knots and built.robot_path == task.robot_path
    assert built.to_dict() == data
    assert built.path is None


def test_a_dict_task_resolves_its_robot_from_base_dir(tmp_path):
    data = {"robot": str(SINGLE_LEG), "knots": 10, "objective": {"body_height": 1.0},
            "seed_posture": {"hip": -1.0, "knee": 2.7}}
    task = jumpopt.Task(data, base_dir=tmp_path)
    assert task.knots == 10
    with pytest.raises(jumpopt.InputError) as error:
        jumpopt.Task({"robot": "missing.yaml"}, base_dir=tmp_path, label="mine")
    assert error.value.file != "" or "missing.yaml" in str(error.value)


def test_a_copy_is_independent(task):
    other = task.copy()
    other["knots"] = 40
    assert task.knots == 15 and other.knots == 40


def test_to_yaml_reads_back_as_the_same_task(task, tmp_path):
    task["solver"] = {"tolerance": 1e-9, "max_iterations": 3000}
    path = tmp_path / "task.yaml"
    path.write_text(task.to_yaml().replace(str(task["robot"]), task.robot_path))
    again = jumpopt.Task.load(path)
    assert again["solver"] == {"tolerance": 1e-9, "max_iterations": 3000}
    assert again.knots == task.knots


def test_angles_are_text_and_numbers_must_be_finite_as_in_the_file():
    task = jumpopt.Task.load(MAX_HEIGHT)
    task["ground"] = {"slope": "2 deg", "mu": 0.8}
    assert task["ground"]["slope"] == "2 deg"
    with pytest.raises(jumpopt.InputError) as error:
        task["ground"] = {"slope": "2 furlongs"}
    assert error.value.field.startswith("ground.slope")
    # The task file takes finite numbers only: infinity is refused as `bounds: [0.03, .inf]` is.
    with pytest.raises(jumpopt.InputError) as error:
        task["initial_body_height"] = {"initial": 0.03, "free": True, "bounds": [0.03, float("inf")]}
    assert error.value.field == "initial_body_height.bounds[1]"


def test_the_wrong_type_is_a_type_error():
    with pytest.raises(TypeError):
        jumpopt.Task([1, 2, 3])
    with pytest.raises(TypeError):
        jumpopt.solve(42)
