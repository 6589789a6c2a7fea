// jumpopt.solve and its result: the verified solve of `jumpopt solve` (study::solveVerified)
// with the GIL released, the trajectory as NumPy arrays, the summary from solution.json's one
// writer, and the result folder from the CLI's (study::writeSolutionFolder).
#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "jumpopt/files/solution_files.hpp"
#include "jumpopt/study/solve_summary.hpp"
#include "jumpopt/study/task_settings.hpp"
#include "jumpopt/study/verified_solve.hpp"

namespace jumpopt::python {

namespace {

struct SolveHandle {
  TaskHandle task;
  study::VerifiedSolve solve;
  double solve_seconds = 0.0;  ///< the wall time of study::solveVerified inside the call
  const trajopt::JumpTrajectory& trajectory() const { return solve.solution.trajectory; }
};

/// The options `jumpopt solve` builds from its flags, from keyword arguments (None: the task
/// file's, as an absent flag); the same checks and ranges, naming the argument.
study::VerifiedSolveOptions solveOptions(const TaskHandle& task, std::optional<int> starts,
                                         bool verify, std::optional<int> processes, int threads,
                                         std::optional<int> print_level,
                                         const std::string& warm_start) {
  study::VerifiedSolveOptions verified = study::optionsFor(task.file);
  trajopt::JumpSolveOptions& options = verified.solve;
  if (print_level)
    options.solver.print_level = study::checkedWholeNumber("print_level", *print_level, 0, 12);
  if (starts) options.starts = study::checkedWholeNumber("starts", *starts, 1, 10000);
  options.threads = study::checkedWholeNumber("threads", threads, 0, 1024);
  if (processes && study::checkedWholeNumber("processes", *processes, 0, 1024) > 0)
    options.processes = *processes;
  options.verify = verify;
  if (!warm_start.empty()) options.warm_start = files::readWarmStart(warm_start, task.file.task);
  return verified;
}

SolveHandle solveTask(const TaskHandle& task, std::optional<int> starts, bool verify,
                      std::optional<int> processes, int threads, std::optional<int> print_level,
                      const std::string& warm_start) {
  const study::VerifiedSolveOptions options =
      solveOptions(task, starts, verify, processes, threads, print_level, warm_start);
  SolveHandle handle{task, {}, 0.0};
  py::gil_scoped_release release;  // minutes for a large task; nothing here touches Python
  const auto start = std::chrono::steady_clock::now();
  handle.solve = study::solveVerified(task.file, options, task.label);
  handle.solve_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return handle;
}

/// The wall times [s] of `repeats` verified solves of the task by the C++ calls alone
/// (study::optionsFor and study::solveVerified, as the README's C++ example), for the benchmark
/// of what jumpopt.solve adds (bench/python_solve_overhead.py).
std::vector<double> timeSolves(const TaskHandle& task, int repeats) {
  std::vector<double> seconds;
  py::gil_scoped_release release;
  for (int i = 0; i < repeats; ++i) {
    const auto start = std::chrono::steady_clock::now();
    const study::VerifiedSolveOptions options = study::optionsFor(task.file);
    const study::VerifiedSolve solve = study::solveVerified(task.file, options, task.label);
    const std::chrono::duration<double> took = std::chrono::steady_clock::now() - start;
    seconds.push_back(took.count());
  }
  return seconds;
}

/// A trajectory matrix (rows: coordinates, actuators or constraint rows; columns: knots) as a
/// time-major array, one row per knot like knots.csv.
py::array_t<double> byKnot(const Eigen::MatrixXd& matrix) {
  return toArray(Eigen::MatrixXd(matrix.transpose()));
}

std::vector<std::string> actuatorNames(const Model& model) {
  std::vector<std::string> names;
  for (int j : model.actuatedJoints()) names.push_back(model.joints[j].name);
  return names;
}

py::list summaryLines(const SolveHandle& s) {
  py::list lines;
  for (const study::SummaryLine& line : study::summaryLines(s.task.file, s.solve))
    lines.append(py::make_tuple(line.label, line.text));
  return lines;
}

std::string summaryText(const SolveHandle& s) {
  std::string text;
  for (const study::SummaryLine& line : study::summaryLines(s.task.file, s.solve)) {
    std::string label = line.label;
    label.resize(std::max<std::size_t>(label.size(), 12), ' ');
    text += label + line.text + "\n";
  }
  return text;
}

/// How the solve ended and what it found, as solution.json and `jumpopt solve` say.
void bindOutcome(py::class_<SolveHandle>& c) {
  c.def_property_readonly(
       "status", [](const SolveHandle& s) { return s.solve.statusText(); },
       "\"solved\", \"contradicted\" (solved, but the simulation contradicts the plan), or the "
       "solver status's name (\"Infeasible\", \"IterationLimit\", ...).")
      .def_property_readonly(
          "success", [](const SolveHandle& s) { return s.solve.success(); },
          "Whether the solver converged (to its tolerance or its acceptable level).")
      .def_property_readonly(
          "contradicted", [](const SolveHandle& s) { return s.solve.contradicted(); },
          "The solver succeeded but the open-loop simulation contradicts the plan (status "
          "\"contradicted\"): not a result to use.")
      .def_property_readonly(
          "message", [](const SolveHandle& s) { return s.solve.solution.result.message; },
          "What the solver said, and for a failure why.")
      .def_property_readonly(
          "iterations", [](const SolveHandle& s) { return s.solve.solution.result.iterations; },
          "The solver's iterations (the best start's).")
      .def_property_readonly(
          "objective", [](const SolveHandle& s) { return s.solve.solution.result.objective; },
          "The objective at the final point.")
      .def_property_readonly(
          "solution_json",
          [](const SolveHandle& s) {
            return files::solutionJsonText(s.task.file, s.solve.solution);
          },
          "solution.json's text, as save() writes it.")
      .def_property_readonly(
          "_solve_seconds", [](const SolveHandle& s) { return s.solve_seconds; },
          "The wall time of the library's solve inside the call [s] (the overhead benchmark).")
      .def_property_readonly("summary_lines", &summaryLines,
                             "The (label, text) lines `jumpopt solve` prints.")
      .def("__str__", &summaryText);
}

/// The trajectory as arrays, the torque polynomial, the verification, the files.
void bindTrajectory(py::class_<SolveHandle>& c) {
  c.def_property_readonly(
       "t", [](const SolveHandle& s) { return toArray(s.trajectory().time); },
       "The knots' times [s], shape (N,).")
      .def_property_readonly(
          "q", [](const SolveHandle& s) { return byKnot(s.trajectory().q); },
          "The coordinates at the knots, shape (N, n), columns in `coordinates` order.")
      .def_property_readonly(
          "qd", [](const SolveHandle& s) { return byKnot(s.trajectory().qd); },
          "The velocities at the knots, shape (N, n).")
      .def_property_readonly(
          "qdd", [](const SolveHandle& s) { return byKnot(s.trajectory().qdd); },
          "The accelerations at the knots, shape (N, n).")
      .def_property_readonly(
          "tau", [](const SolveHandle& s) { return byKnot(s.trajectory().tau); },
          "The joint torques at the knots [N m], shape (N, actuators).")
      .def_property_readonly(
          "forces", [](const SolveHandle& s) { return byKnot(s.trajectory().force); },
          "The constraint forces d at the knots [N], shape (N, rows), columns in "
          "`constraint_rows` order.")
      .def_property_readonly(
          "tau_coefficients",
          [](const SolveHandle& s) { return toArray(s.trajectory().tau_coefficients); },
          "tau(t) = sum_i c_i (t / T)^i: one row of coefficients per actuator, c_0 first; shape "
          "(actuators, S + 1), or (0, 0) when tau has one value per knot.")
      .def_property_readonly(
          "duration", [](const SolveHandle& s) { return s.trajectory().duration; },
          "The stance duration T [s].")
      .def_property_readonly(
          "coordinates",
          [](const SolveHandle& s) { return s.solve.designed_model.coordinateNames(); },
          "The names of q's columns.")
      .def_property_readonly(
          "actuators", [](const SolveHandle& s) { return actuatorNames(s.solve.designed_model); },
          "The names of tau's columns.")
      .def_property_readonly(
          "constraint_rows",
          [](const SolveHandle& s) {
            return fromJson(files::solutionJsonText(s.task.file, s.solve.solution))
                .attr("get")("constraint_rows");
          },
          "The names of forces' columns (\"foot.x\", ...).")
      .def_property_readonly(
          "predicted_apex", [](const SolveHandle& s) { return s.solve.solution.predicted_apex; },
          "The NLP's h_max (the task's height metric, eq. 10 or 11) [m].")
      .def_property_readonly(
          "simulation",
          [](const SolveHandle& s) -> py::object {
            const trajopt::Verification& v = s.solve.solution.verification;
            if (!v.ran) return py::none();
            return py::cast(SimulationHandle{s.solve.designed_model, v.simulation, ""});
          },
          "The verification: the optimized torque simulated open loop to the apex (a "
          "Simulation), None when it did not run (verify=False).")
      .def_property_readonly(
          "robot",
          [](const SolveHandle& s) {
            return RobotHandle{s.solve.designed_model, ""};
          },
          "The robot the plan is for (the optimized design of a design task).")
      .def(
          "save",
          [](const SolveHandle& s, const std::filesystem::path& dir) {
            study::writeSolutionFolder(dir, s.task.file, s.solve);
          },
          py::arg("dir"),
          "Writes the files `jumpopt solve -o DIR` writes (solution.json, knots.csv, torque.csv, "
          "simulation.json/csv, robot.yaml, ...), without the report (jumpopt.report(DIR)).");
}

constexpr const char* kResultDoc =
    R"(A verified solve's outcome: a failed solve is a Result with its status (and the last
iterate), not an exception. Arrays are time-major: one row per knot.)";

}  // namespace

void bindSolve(py::module_& m) {
  py::class_<SolveHandle> result(m, "Result", kResultDoc);
  bindOutcome(result);
  bindTrajectory(result);
  m.def("_solve", &solveTask, py::arg("task"), py::arg("starts"), py::arg("verify"),
        py::arg("processes"), py::arg("threads"), py::arg("print_level"), py::arg("warm_start"),
        "study::solveVerified on a checked task (jumpopt.solve's engine).");
  m.def("_time_solves", &timeSolves, py::arg("task"), py::arg("repeats"),
        "Wall times [s] of verified solves by the C++ calls alone (the overhead benchmark).");
}

}  // namespace jumpopt::python
