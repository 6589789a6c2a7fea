// The extension module `jumpopt._jumpopt`: the bind functions of the other files, the shared
// conversions, and the translation of the library's exceptions into Python's.
#include <stdexcept>

#include "bindings.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/report/gnuplot.hpp"

namespace jumpopt::python {

py::array_t<double> toArray(const Eigen::MatrixXd& matrix) {
  py::array_t<double> array({matrix.rows(), matrix.cols()});
  auto out = array.mutable_unchecked<2>();
  for (Eigen::Index r = 0; r < matrix.rows(); ++r)
    for (Eigen::Index c = 0; c < matrix.cols(); ++c) out(r, c) = matrix(r, c);
  return array;
}

py::array_t<double> toArray(const Eigen::VectorXd& vector) {
  py::array_t<double> array(vector.size());
  auto out = array.mutable_unchecked<1>();
  for (Eigen::Index i = 0; i < vector.size(); ++i) out(i) = vector(i);
  return array;
}

Eigen::VectorXd toVector(const py::handle& values, int size, const std::string& what) {
  const auto array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(values);
  if (!array || array.ndim() != 1 || array.shape(0) != size)
    throw std::invalid_argument(what + ": expected " + std::to_string(size) +
                                " numbers (a 1-D sequence)");
  Eigen::VectorXd vector(size);
  for (int i = 0; i < size; ++i) vector(i) = array.at(i);
  return vector;
}

py::object fromJson(const std::string& text) {
  return py::module_::import("json").attr("loads")(py::str(text));
}

// sequence.cpp; declared here, not in bindings.hpp, so the other binding files need not rebuild.
void bindSequence(py::module_& m);

namespace {

// InputError becomes jumpopt.InputError (a ValueError, python/jumpopt/errors.py) carrying the
// file, the field and the message; GnuplotMissing becomes jumpopt.GnuplotMissing (a
// RuntimeError). pybind11's own translations cover the rest: std::invalid_argument (API misuse,
// e.g. a q of the wrong size) is ValueError, std::runtime_error is RuntimeError.
void translateExceptions(std::exception_ptr error) {
  try {
    if (error) std::rethrow_exception(error);
  } catch (const InputError& e) {
    const py::module_ errors = py::module_::import("jumpopt.errors");
    const py::object exception =
        errors.attr("InputError")(e.what(), e.file(), e.field(), e.message());
    PyErr_SetObject(errors.attr("InputError").ptr(), exception.ptr());
  } catch (const report::GnuplotMissing& e) {
    const py::module_ errors = py::module_::import("jumpopt.errors");
    PyErr_SetString(errors.attr("GnuplotMissing").ptr(), e.what());
  }
}

}  // namespace

}  // namespace jumpopt::python

PYBIND11_MODULE(_jumpopt, m) {
  using namespace jumpopt::python;
  m.doc() =
      "The C++ library behind the jumpopt package: robots and their dynamics, task files, the "
      "verified solve, simulations, searches, sweeps and reports. Use it through `jumpopt`.";
  py::register_exception_translator(&translateExceptions);
  bindModel(m);
  bindFiles(m);  // before the functions that return its types, for their signatures
  bindTask(m);
  bindSolve(m);
  bindSequence(m);
  bindStudy(m);
  bindDesignStudy(m);
}
