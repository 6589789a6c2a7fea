"""jumpopt.Task: a task file's content as an editable dict, checked like the file after every
change."""

import copy
import json
import math
import os
from collections.abc import Mapping

import numpy

from . import _jumpopt
from .errors import InputError


def _yaml_text(value):
    """A value as YAML flow text that the task reader reads back as the same value: numbers in
    their shortest round-trip form (.inf and .nan as YAML writes them), strings quoted."""
    if value is None:
        return "null"
    if isinstance(value, (bool, numpy.bool_)):
        return "true" if value else "false"
    if isinstance(value, (int, numpy.integer)):
        return str(int(value))
    if isinstance(value, (float, numpy.floating)):
        number = float(value)
        if math.isnan(number):
            return ".nan"
        if math.isinf(number):
            return ".inf" if number > 0 else "-.inf"
        return repr(number)
    if isinstance(value, str):
        return json.dumps(value)  # a JSON string is a YAML double-quoted scalar
    if isinstance(value, Mapping):
        items = (f"{_yaml_text(str(k))}: {_yaml_text(v)}" for k, v in value.items())
        return "{" + ", ".join(items) + "}"
    if isinstance(value, (list, tuple, numpy.ndarray)):
        return "[" + ", ".join(_yaml_text(v) for v in value) + "]"
    raise TypeError(f"a task field cannot hold a {type(value).__name__}: {value!r}")


def _setting_text(name, value):
    if isinstance(value, (bool, numpy.bool_)) or not isinstance(value, (int, float, numpy.number)):
        raise TypeError(f"Task.set({name!r}, ...): expected a number, got {value!r}")
    return f"{name}={float(value)!r}"


class Task:
    """A jumping task: what a task file says (the robot, knots, objective, bounds, held values,
    solver options), as a dict you can read and change.

    Every change is checked as the task file is, at once: a bad value raises
    :class:`jumpopt.InputError` naming the field, and leaves the task as it was. Fields are the
    task file's (``include/jumpopt/io/task_file.hpp``), e.g.::

        task = jumpopt.Task.load("examples/tasks/single_leg_max_height.yaml")
        task["knots"] = 30
        task["duration"] = {"initial": 0.09, "free": True, "bounds": [0.03, 0.2]}
        task.update(objective={"energy": 1.0}, goal_height=0.8)
        task.set("guide_friction", 9.126)   # the names of `jumpopt solve --set`

    A relative ``robot`` path is relative to ``base_dir`` (the task file's folder for a loaded
    task).
    """

    def __init__(self, data, base_dir=".", label="<task>"):
        """A task from a dict of task file fields (see the class docstring); ``label`` names it
        in errors."""
        if not isinstance(data, Mapping):
            raise TypeError(f"Task: expected a dict of task file fields, got {type(data).__name__}")
        self._base_dir = os.fspath(base_dir)
        self._label = label
        self._path = ""
        self._settings = []
        self._data = copy.deepcopy(dict(data))
        self._handle = self._checked(self._data, self._settings)

    @classmethod
    def load(cls, path):
        """Loads a task file (YAML). Raises InputError naming the file and the field."""
        path = os.fspath(path)
        task = cls.__new__(cls)
        task._handle = _jumpopt._load_task(path)
        task._data = _jumpopt._yaml_file(path)
        task._base_dir = os.path.dirname(path) or "."
        task._label = path
        task._path = path
        task._settings = []
        return task

    @classmethod
    def from_dict(cls, data, base_dir=".", label="<task>"):
        """The same as Task(data, base_dir, label)."""
        return cls(data, base_dir, label)

    def _checked(self, data, settings, path=""):
        """The task of `data` (or of the file `path`, unchanged) with `settings`, checked."""
        text = "" if path else _yaml_text(data)
        return _jumpopt._parse_task(text, self._label, self._base_dir, settings, path)

    def _change(self, data=None, settings=None):
        """Replaces the fields or the settings if the task they make passes the checks."""
        data = self._data if data is None else data
        settings = self._settings if settings is None else settings
        path = self._path if data is self._data else ""  # else no longer the file's content
        handle = self._checked(data, settings, path)  # raises before anything changes
        self._data, self._settings, self._handle, self._path = data, settings, handle, path

    def __getitem__(self, field):
        """A copy of a field's value (change it through task[field] = value)."""
        return copy.deepcopy(self._data[field])

    def __setitem__(self, field, value):
        """Sets a field, checked as the task file is."""
        data = copy.deepcopy(self._data)
        data[field] = copy.deepcopy(value)
        self._change(data=data)

    def __delitem__(self, field):
        """Removes a field (back to its default), checked."""
        data = copy.deepcopy(self._data)
        del data[field]
        self._change(data=data)

    def __contains__(self, field):
        return field in self._data

    def update(self, fields=None, **more):
        """Sets several fields at once (a dict and/or keywords), checked together."""
        data = copy.deepcopy(self._data)
        data.update(copy.deepcopy(dict(fields or {})))
        data.update(copy.deepcopy(more))
        self._change(data=data)

    def set(self, name, value):
        """Holds a named parameter at a value, as ``jumpopt solve --set NAME=VALUE`` does (the
        names of sweep parameters, see ``parameters``: goal_height, guide_friction, slope, mu,
        gear_ratio, link_length.LINK, body_mass, knots, ...). Applied after the fields."""
        self._change(settings=self._settings + [_setting_text(name, value)])

    def to_dict(self):
        """A copy of the fields (without the set() parameters: see ``settings``)."""
        return copy.deepcopy(self._data)

    def to_yaml(self):
        """The fields as the text of a task file (YAML flow style)."""
        return _yaml_text(self._data)

    def copy(self):
        """An independent copy."""
        other = copy.copy(self)
        other._data = copy.deepcopy(self._data)
        other._settings = list(self._settings)
        return other

    @property
    def path(self):
        """The task file while the fields are its content unchanged, else None."""
        return self._path or None

    @property
    def settings(self):
        """The set() parameters, as NAME=VALUE texts in order."""
        return list(self._settings)

    @property
    def name(self):
        """The task's name."""
        return self._handle.name

    @property
    def knots(self):
        """N, the collocation points over the stance (set() included)."""
        return self._handle.knots

    @property
    def order(self):
        """S, the order of the torque polynomial."""
        return self._handle.order

    @property
    def scheme(self):
        """trapezoidal or hermite_simpson."""
        return self._handle.scheme

    @property
    def transcription(self):
        """acceleration, projected or paper."""
        return self._handle.transcription

    @property
    def objective(self):
        """The objective's weights: body_height, com_height, energy, cost_of_transport."""
        return self._handle.objective

    @property
    def goal_height(self):
        """h_max = goal [m], or None."""
        return self._handle.goal_height

    @property
    def starts(self):
        """The multistart's starts."""
        return self._handle.starts

    @property
    def robot(self):
        """The task's robot (a jumpopt.Robot, at the initial design)."""
        return self._handle.robot

    @property
    def robot_path(self):
        """The robot file, resolved."""
        return self._handle.robot_path

    @property
    def parameters(self):
        """The parameter names set() and sweep() take for this task, with their units."""
        return self._handle.parameters

    def __repr__(self):
        where = self._path or self._label
        return f"<jumpopt.Task '{self.name}' ({where}), {self.knots} knots>"


def as_task(task):
    """A Task from a Task, a task file path or a dict of fields."""
    if isinstance(task, Task):
        return task
    if isinstance(task, (str, os.PathLike)):
        return Task.load(task)
    if isinstance(task, Mapping):
        return Task(task)
    raise TypeError(f"expected a jumpopt.Task, a task file path or a dict, got {type(task).__name__}")


__all__ = ["Task", "InputError"]
