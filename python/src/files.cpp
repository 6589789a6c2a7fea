// Result files for Python: jumpopt.Simulation (a run with its history as arrays and
// simulation.json from the library's one writer), jumpopt.report(DIR), and the readers of the
// result files a script wants back (sweep.csv).
#include <filesystem>
#include <string>

#include "bindings.hpp"
#include "jumpopt/files/result_folder.hpp"
#include "jumpopt/files/simulation_files.hpp"
#include "jumpopt/files/sweep_files.hpp"
#include "jumpopt/io/atomic_file.hpp"
#include "jumpopt/io/robot_file.hpp"
#include "jumpopt/report/report.hpp"

namespace jumpopt::python {

namespace {

/// One member of every history sample as a time-major array (samples x its size).
template <class Member>
py::array_t<double> historyArray(const SimulationHandle& s, Member member) {
  const auto& history = s.result.history;
  const Eigen::Index width = history.empty() ? 0 : (history.front().*member).size();
  Eigen::MatrixXd out(static_cast<Eigen::Index>(history.size()), width);
  for (std::size_t k = 0; k < history.size(); ++k)
    out.row(static_cast<Eigen::Index>(k)) = (history[k].*member).transpose();
  return toArray(out);
}

void saveSimulation(const SimulationHandle& s, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  files::writeSimulationCsv(dir / "simulation.csv", s.model, s.result);
  files::writeSimulationJson(dir / "simulation.json", s.model, s.result);
  // The folder is self-contained for `jumpopt report DIR`: the robot file, or the model's text
  // when the run is of a model changed on the way (friction, a design).
  if (!s.robot_path.empty())
    files::copyRobotFile(s.robot_path, dir);
  else
    io::writeFileAtomically(dir / "robot.yaml", robotFileText(s.model));
}

py::dict reportFor(const std::filesystem::path& dir, const std::filesystem::path& robot, bool png) {
  report::ReportOptions options;
  options.robot = robot;
  options.png = png;
  report::ReportFiles written;
  {
    py::gil_scoped_release release;  // gnuplot renders for seconds
    written = report::writeReport(dir, options);
  }
  py::dict out;
  out["html"] = written.html.string();
  py::list figures;
  for (const std::filesystem::path& figure : written.figures) figures.append(figure.string());
  out["figures"] = figures;
  out["notes"] = written.notes;
  return out;
}

}  // namespace

void bindFiles(py::module_& m) {
  py::class_<SimulationHandle>(m, "Simulation", R"(A simulated run (jumpopt.simulate, or a solve's
verification): its status, its phases and events (`data`, simulation.json's content) and the
sampled history as time-major arrays.)")
      .def_property_readonly(
          "status", [](const SimulationHandle& s) { return sim::toString(s.result.status); },
          "\"completed\" or why it stopped early.")
      .def_property_readonly(
          "ok", [](const SimulationHandle& s) { return s.result.ok(); }, "Completed.")
      .def_property_readonly(
          "message", [](const SimulationHandle& s) { return s.result.message; },
          "Why it stopped early ('' when it completed).")
      .def_property_readonly(
          "body_apex", [](const SimulationHandle& s) { return s.result.bodyApex(); },
          "The body's highest point over all flights [m] (NaN without a flight).")
      .def_property_readonly(
          "com_apex", [](const SimulationHandle& s) { return s.result.comApex(); },
          "The centre of mass's highest point over all flights [m].")
      .def_property_readonly(
          "data",
          [](const SimulationHandle& s) {
            return fromJson(files::simulationJson(s.model, s.result));
          },
          "simulation.json's content: units, status, phases, take_off, apex, energy, events and "
          "the history's columns.")
      .def_property_readonly(
          "t",
          [](const SimulationHandle& s) {
            Eigen::VectorXd t(s.result.history.size());
            for (std::size_t k = 0; k < s.result.history.size(); ++k)
              t(k) = s.result.history[k].time;
            return toArray(t);
          },
          "The samples' times [s], shape (samples,).")
      .def_property_readonly(
          "q", [](const SimulationHandle& s) { return historyArray(s, &sim::Sample::q); },
          "The coordinates, shape (samples, n).")
      .def_property_readonly(
          "qd", [](const SimulationHandle& s) { return historyArray(s, &sim::Sample::qd); },
          "The velocities, shape (samples, n).")
      .def_property_readonly(
          "tau", [](const SimulationHandle& s) { return historyArray(s, &sim::Sample::tau); },
          "The applied (clamped) joint torques [N m], shape (samples, actuators).")
      .def_property_readonly(
          "forces",
          [](const SimulationHandle& s) { return historyArray(s, &sim::Sample::foot_forces); },
          "The ground forces (f_x, f_z) per foot [N], zero in the air, shape (samples, 2 feet).")
      .def(
          "save",
          [](const SimulationHandle& s, const std::filesystem::path& dir) {
            saveSimulation(s, dir);
          },
          py::arg("dir"),
          "Writes simulation.csv, simulation.json and robot.yaml into DIR (created if missing), "
          "as `jumpopt simulate -o DIR` does.");
  m.def("_report", &reportFor, py::arg("dir"), py::arg("robot"), py::arg("png"),
        "report::writeReport (jumpopt.report's engine).");
  m.def(
      "_read_sweep_csv",
      [](const std::filesystem::path& file) {
        const files::SweepTable table = files::readSweepCsv(file);
        py::list rows;
        for (const files::SweepRow& row : table.rows) rows.append(rowDict(row));
        return py::make_tuple(table.parameter, rows);
      },
      py::arg("file"), "sweep.csv's parameter and rows (files::readSweepCsv).");
}

}  // namespace jumpopt::python
