#pragma once
/// @file
/// What the binding files of the `jumpopt` Python package share: one bind function per topic
/// (each file adds its part of the module `_jumpopt`), the conversions between Eigen and NumPy,
/// and JSON text as Python objects. The extension is private: the package's Python files
/// (python/jumpopt/) are the public API and re-export what is meant to be used.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <string>
#include <vector>

#include <Eigen/Core>

#include "jumpopt/files/sweep_files.hpp"
#include "jumpopt/io/task_file.hpp"
#include "jumpopt/model/model.hpp"
#include "jumpopt/sim/simulator.hpp"

namespace jumpopt::python {

namespace py = pybind11;

/// What jumpopt.Robot holds: a finalized model and the file it came from ('' for none).
struct RobotHandle {
  Model model;
  std::string path;
};

/// What jumpopt.Task holds underneath (python/jumpopt/task.py keeps the editable dict): the
/// checked task, where it came from, and the named settings applied after parsing.
struct TaskHandle {
  TaskFile file;
  std::string label;  ///< the file errors name: the task file, or the label of a dict
  std::string path;   ///< the task file when `text` is its unchanged content, else ''
  std::string text;   ///< the text parsed (YAML or JSON); fingerprints a sweep
  std::vector<std::string> settings;  ///< NAME=VALUE, applied in order (study::applySettings)
};

void bindModel(py::module_& m);        // model.cpp
void bindTask(py::module_& m);         // task.cpp
void bindSolve(py::module_& m);        // solve.cpp
void bindStudy(py::module_& m);        // study.cpp
void bindDesignStudy(py::module_& m);  // design_study.cpp
void bindFiles(py::module_& m);        // files.cpp

/// What jumpopt.Simulation holds: a simulated run and the robot it ran (as simulated: friction
/// and design applied), and the robot file to copy beside its files ('' : the model's text).
struct SimulationHandle {
  Model model;
  sim::SimulationResult result;
  std::string robot_path;
};

/// A copy of a matrix as a 2-D float64 array of the same shape.
py::array_t<double> toArray(const Eigen::MatrixXd& matrix);
/// A copy of a vector as a 1-D float64 array.
py::array_t<double> toArray(const Eigen::VectorXd& vector);
/// A 1-D sequence of `size` numbers (anything NumPy reads as one) as a vector. Throws
/// std::invalid_argument (ValueError) naming `what` for another shape.
Eigen::VectorXd toVector(const py::handle& values, int size, const std::string& what);

/// A sweep row as a dict of sweep.csv's columns (study.cpp).
py::dict rowDict(const files::SweepRow& row);

/// JSON text (a result file's, from the library's one writer) as Python objects (json.loads).
py::object fromJson(const std::string& text);

}  // namespace jumpopt::python
