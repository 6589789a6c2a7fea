// jumpopt.solve on a task of two or more phases (issue 21): trajopt::solveSequence with the
// task file's options (study::sequenceSolveOptions) and the GIL released, the plan as NumPy
// arrays, sequence.json's text from its one writer and the CLI's result folder.
#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "jumpopt/files/sequence_files.hpp"
#include "jumpopt/study/sequence_solve.hpp"
#include "jumpopt/study/task_settings.hpp"

namespace jumpopt::python {

namespace {

struct SequenceHandle {
  TaskHandle task;
  trajopt::SequenceResult result;
};

SequenceHandle solveSequenceTask(const TaskHandle& task, std::optional<int> starts,
                                 std::optional<int> print_level, const std::string& warm_start) {
  trajopt::SequenceSolveOptions options = study::sequenceSolveOptions(task.file);
  if (print_level)
    options.solver.print_level = study::checkedWholeNumber("print_level", *print_level, 0, 12);
  if (starts)
    options.flight_speeds =
        trajopt::multistartFlightSpeeds(study::checkedWholeNumber("starts", *starts, 1, 100));
  if (!warm_start.empty())
    options.warm_start = files::readSequenceWarmStart(warm_start, task.file.task);
  SequenceHandle handle{task, {}};
  py::gil_scoped_release release;  // seconds to minutes; nothing here touches Python
  handle.result = trajopt::solveSequence(task.file.task, options);
  return handle;
}

std::vector<std::string> actuatorNames(const Model& model) {
  std::vector<std::string> names;
  for (int j : model.actuatedJoints()) names.push_back(model.joints[j].name);
  return names;
}

void bindOutcome(py::class_<SequenceHandle>& c) {
  c.def_property_readonly(
       "status", [](const SequenceHandle& s) { return s.result.statusText(); },
       "\"solved\", \"contradicted\" (solved, but the simulation with joint tracking "
       "contradicts the plan), or the solver status's name (\"Infeasible\", ...).")
      .def_property_readonly(
          "verification",
          [](const SequenceHandle& s) {
            return std::string(trajopt::toString(s.result.verification)) +
                   (s.result.verification_reason.empty() ? ""
                                                         : ": " + s.result.verification_reason);
          },
          "The simulator's verdict on the plan (verifySequence): \"verified\", "
          "\"contradicted: REASON\" or \"not run\" (a failed solve).")
      .def_property_readonly(
          "success", [](const SequenceHandle& s) { return s.result.success(); },
          "Whether the solver converged (the best start).")
      .def_property_readonly(
          "message", [](const SequenceHandle& s) { return s.result.result.message; },
          "What the solver said, and for a failure why.")
      .def_property_readonly(
          "iterations", [](const SequenceHandle& s) { return s.result.result.iterations; },
          "The best start's iterations.")
      .def_property_readonly(
          "objective", [](const SequenceHandle& s) { return s.result.result.objective; },
          "The objective at the final point.")
      .def_property_readonly(
          "converged_starts", [](const SequenceHandle& s) { return s.result.converged_starts; },
          "How many of the starts converged.")
      .def_property_readonly(
          "confirmed_starts", [](const SequenceHandle& s) { return s.result.confirmed_starts; },
          "How many converged starts' plans the simulator confirms (with tracking).")
      .def_property_readonly(
          "sequence_json",
          [](const SequenceHandle& s) {
            return files::sequenceJsonText(s.task.file.task, s.result);
          },
          "sequence.json's text, as save() writes it.")
      .def_property_readonly(
          "data",
          [](const SequenceHandle& s) {
            return fromJson(files::sequenceJsonText(s.task.file.task, s.result));
          },
          "sequence.json as Python objects (its summary, phases, starts and knots).")
      .def_property_readonly(
          "summary_lines",
          [](const SequenceHandle& s) {
            py::list lines;
            for (const study::SummaryLine& l : study::sequenceSummaryLines(s.task.file, s.result))
              lines.append(py::make_tuple(l.label, l.text));
            return lines;
          },
          "The (label, text) lines `jumpopt solve` prints.");
}

void bindPlan(py::class_<SequenceHandle>& c) {
  c.def_property_readonly(
       "t",
       [](const SequenceHandle& s) {
         const auto& t = s.result.plan.t;
         return toArray(Eigen::VectorXd(
             Eigen::Map<const Eigen::VectorXd>(t.data(), static_cast<Eigen::Index>(t.size()))));
       },
       "The knots' times [s], shape (K,) over the whole sequence.")
      .def_property_readonly(
          "phase", [](const SequenceHandle& s) { return py::array(py::cast(s.result.plan.phase)); },
          "Each knot's phase (an index into `phases`), shape (K,).")
      .def_property_readonly(
          "q", [](const SequenceHandle& s) { return toArray(s.result.plan.q); },
          "The coordinates at the knots, shape (K, n), columns in `coordinates` order.")
      .def_property_readonly(
          "qd", [](const SequenceHandle& s) { return toArray(s.result.plan.qd); },
          "The velocities at the knots, shape (K, n).")
      .def_property_readonly(
          "tau", [](const SequenceHandle& s) { return toArray(s.result.plan.tau); },
          "The joint torques at the knots [N m], shape (K, actuators).")
      .def_property_readonly(
          "durations", [](const SequenceHandle& s) { return s.result.plan.durations; },
          "Each phase's duration T_p [s].")
      .def_property_readonly(
          "distance", [](const SequenceHandle& s) { return s.result.figures.distance; },
          "The body's x at the last knot minus at the first [m].")
      .def_property_readonly(
          "flight_time", [](const SequenceHandle& s) { return s.result.figures.flight_time; },
          "The flight phases' durations summed [s].")
      .def_property_readonly(
          "apex", [](const SequenceHandle& s) { return s.result.figures.apex; },
          "The body's highest z at the knots [m].")
      .def_property_readonly(
          "energy", [](const SequenceHandle& s) { return s.result.figures.energy; },
          "The integral of |tau thetadot| over the knots, eq. (13) [J].")
      .def_property_readonly(
          "coordinates",
          [](const SequenceHandle& s) { return s.task.file.task.model.coordinateNames(); },
          "The names of q's columns.")
      .def_property_readonly(
          "actuators",
          [](const SequenceHandle& s) { return actuatorNames(s.task.file.task.model); },
          "The names of tau's columns.")
      .def(
          "save",
          [](const SequenceHandle& s, const std::filesystem::path& dir) {
            study::writeSequenceFolder(dir, s.task.file, s.result);
          },
          py::arg("dir"),
          "Writes the files `jumpopt solve -o DIR` writes for a sequence (sequence.json, "
          "sequence_knots.csv, robot.yaml), without the report (jumpopt.report(DIR)).");
}

constexpr const char* kSequenceResultDoc =
    R"(A contact sequence's solve (a task with two or more phases): the plan's knots over the
whole sequence as NumPy arrays (time-major: one row per knot, `phase` says whose), its figures and
its status; a failed solve is a SequenceResult too.)";

}  // namespace

void bindSequence(py::module_& m) {
  py::class_<SequenceHandle> result(m, "SequenceResult", kSequenceResultDoc);
  bindOutcome(result);
  bindPlan(result);
  m.def("_solve_sequence", &solveSequenceTask, py::arg("task"), py::arg("starts"),
        py::arg("print_level"), py::arg("warm_start"),
        "trajopt::solveSequence on a checked task (jumpopt.solve's); warm_start: a previous "
        "sequence.json, \"\" none.");
  m.def(
      "_is_sequence", [](const TaskHandle& t) { return t.file.task.isSequence(); }, py::arg("task"),
      "Whether the task has two or more phases.");
}

}  // namespace jumpopt::python
