// The studies for Python: jumpopt.simulate (study::runSimulation), jumpopt.search
// (study::runSearch) and jumpopt.sweep (study::runSweep), each with the GIL released while it
// computes. A sweep's progress callback runs with the GIL held after every finished point, and
// so does PyErr_CheckSignals(): Ctrl-C (or an exception of the callback) stops the sweep after
// that point through the runner's stop token, and the exception is raised once the sweep has
// written its files, so that resume=True finishes it.
#include <atomic>
#include <exception>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "bindings.hpp"
#include "jumpopt/files/search_files.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/io/robot_file.hpp"
#include "jumpopt/io/text.hpp"
#include "jumpopt/sim/grid_search.hpp"
#include "jumpopt/study/search.hpp"
#include "jumpopt/study/simulate_run.hpp"
#include "jumpopt/study/sweep_runner.hpp"
#include "jumpopt/study/task_settings.hpp"

namespace jumpopt::python {

namespace {

/// The keyword argument an InputError of the library's simulate and search fields stands for.
InputError asArgument(const InputError& e, const std::map<std::string, std::string>& names) {
  const auto name = names.find(e.field());
  if (!e.file().empty() || name == names.end()) return e;
  return InputError("", name->second, e.message());
}

struct SimulateArgs {
  std::optional<double> p, z1, friction;
  py::object q = py::none();
  std::vector<double> seed;
  std::string torque, flight, until;
  double kp = 10.0, kd = 0.3, time_limit = 2.0, rtol = 1e-8;
};

study::SimulateSetup simulateSetup(const RobotHandle& robot, const SimulateArgs& a) {
  study::SimulateSetup setup;
  setup.model = robot.model;
  if (a.friction) {
    if (!(*a.friction >= 0)) throw InputError("", "friction", "expected a guide friction >= 0 [N]");
    setup.model = sim::withBodyRailFriction(setup.model, *a.friction);
  }
  if (setup.model.feet.empty())
    throw InputError(robot.path, "feet", "the robot has no foot to stand on");
  study::setTolerances(setup.options, a.rtol);
  if (!(a.time_limit > 0)) throw InputError("", "time_limit", "expected a time > 0 [s]");
  setup.options.end_time = a.time_limit;
  study::setStopCondition(setup.options, a.until);
  if (!a.q.is_none()) {
    if (a.p || a.z1) throw InputError("", "q", "give either q or p and z1, not both");
    const Eigen::VectorXd q = toVector(a.q, setup.model.dof(), "q");
    setup.start = study::startAtCoordinates(setup.model, std::vector<double>(q.begin(), q.end()),
                                            setup.options.ground);
  } else {
    setup.start = study::startAtPosture(setup.model, a.p.value_or(0.0775), a.z1.value_or(0.03),
                                        a.seed, setup.options, robot.path);
  }
  study::setTorqueLaws(setup, a.torque, a.flight, a.kp, a.kd);
  study::validate(setup);
  return setup;
}

SimulationHandle simulateRobot(const RobotHandle& robot, const SimulateArgs& args) {
  study::SimulateSetup setup;
  try {
    setup = simulateSetup(robot, args);
  } catch (const InputError& e) {
    throw asArgument(e, {{"joint_seed", "seed"}, {"samples", "torque"}});
  }
  py::gil_scoped_release release;
  study::SimulateRun run = study::runSimulation(setup);
  return SimulationHandle{setup.model, std::move(run.result), robot.path};
}

struct SearchHandle {
  study::SearchSetup setup;
  study::SearchResult result;
};

sim::GridRange gridRange(const std::vector<double>& range, const std::string& name) {
  if (range.size() != 3)
    throw InputError("", name,
                     "expected (start, stop, step), got " + std::to_string(range.size()) +
                         " numbers");
  return {range[0], range[1], range[2]};
}

SearchHandle searchRobot(const RobotHandle& robot, const std::string& metric,
                         const std::vector<double>& p, const std::vector<double>& z1,
                         double friction, std::optional<double> calibrate_to, int threads,
                         double rtol, double resolution, const std::vector<double>& seed) {
  SearchHandle handle;
  study::SearchSetup& setup = handle.setup;
  setup.robot = robot.model;
  setup.robot_file = robot.path;
  const auto parsed = sim::heightMetricFromName(metric);
  if (!parsed) throw InputError("", "metric", "expected body or com, got '" + metric + "'");
  setup.metric = *parsed;
  setup.p = gridRange(p, "p");
  setup.z1 = gridRange(z1, "z1");
  setup.friction = friction;
  setup.calibrate_to = calibrate_to;
  setup.threads = threads;
  setup.rtol = rtol;
  setup.resolution = resolution;
  setup.joint_seed = seed;
  study::validate(setup);
  py::gil_scoped_release release;
  handle.result = study::runSearch(setup);
  return handle;
}

py::dict pointDict(const sim::JumpPoint& point) {
  py::dict d;
  d["p"] = point.p;
  d["z1"] = point.z1;
  d["feasible"] = point.feasible;
  d["reason"] = point.reason;
  d["h_max_com"] = point.h_max_com;
  d["h_max_body"] = point.h_max_body;
  d["take_off_time"] = point.take_off_time;
  d["take_off_z"] = point.take_off_z;
  d["take_off_zd"] = point.take_off_zd;
  d["steps"] = point.steps;
  return d;
}

}  // namespace

py::dict rowDict(const trajopt::SweepRow& row) {
  py::dict d;
  d["index"] = row.index;
  d["value"] = row.value;
  d["status"] = row.status;
  d["objective"] = row.objective;
  d["energy"] = row.energy;
  d["eta"] = row.eta;
  d["T"] = row.T;
  d["iterations"] = row.iterations;
  d["time_s"] = row.time_s;
  d["simulated_apex"] = row.simulated_apex;
  d["predicted_apex"] = row.predicted_apex;
  d["simulated_energy"] = row.simulated_energy;
  d["start"] = row.start;
  d["message"] = row.message;
  return d;
}

namespace {

struct SweepArgs {
  std::string parameter;
  std::vector<double> values;
  py::object progress = py::none();
  std::string output;
  std::string existing = "refuse";  ///< refuse | resume | overwrite
  bool retry_failed = false, simulation_files = false;
  int processes = 1;
  bool cold = false, verify = true, multipliers = true;
  std::optional<int> starts, print_level;
};

/// NAME=V1,V2,... with each value in its shortest round-trip form, so that the runner parses
/// back the very doubles given (and a sweep of an unchanged task file fingerprints as the
/// CLI's `--vary` with the same values does: either can resume the other).
std::string varyText(const SweepArgs& a) {
  std::string text = a.parameter + "=";
  for (std::size_t i = 0; i < a.values.size(); ++i)
    text += fmt::format("{}{}", i == 0 ? "" : ",", a.values[i]);
  return text;
}

study::SweepRequest sweepRequest(const TaskHandle& task, const SweepArgs& a) {
  if (a.values.empty()) throw InputError("", "values", "expected at least one value");
  study::SweepSetup setup;
  setup.vary = varyText(a);
  setup.starts = a.starts;
  setup.print_level = a.print_level;
  setup.cold = a.cold;
  setup.primal_only = !a.multipliers;
  setup.no_verify = !a.verify;
  if (!task.path.empty()) {  // the task file as it is, with its settings: the CLI's request
    setup.task_path = task.path;
    setup.sets = task.settings;
    return study::prepareSweep(setup);
  }
  // A task changed in Python: prepareSweep's steps on the checked task, fingerprinted by the
  // text it was parsed from.
  study::SweepRequest request;
  request.file = task.file;
  request.spec = trajopt::parseSweepSpec(setup.vary);
  trajopt::checkSweepParameter(request.file, request.spec.parameter);
  std::string identity =
      task.label + "\n" + task.text + "\n--robot--\n" + io::readTextFile(task.file.robot_path);
  identity += fmt::format("\n--starts {} --cold {} --primal {} --no-verify {}\n",
                          a.starts.value_or(0), setup.cold, setup.primal_only, setup.no_verify);
  for (const std::string& set : task.settings) identity += "--set " + set + "\n";
  request.fingerprint = trajopt::fingerprint(identity + setup.vary);
  request.point.solver = request.file.solver;
  if (a.print_level)
    request.point.solver->print_level =
        study::checkedWholeNumber("print_level", *a.print_level, 0, 12);
  if (a.starts) request.point.starts = study::checkedWholeNumber("starts", *a.starts, 1, 10000);
  request.point.verify = a.verify;
  request.point.multipliers = a.multipliers;
  request.cold = a.cold;
  return request;
}

study::ExistingSweep existingSweep(const std::string& text) {
  if (text == "refuse") return study::ExistingSweep::Refuse;
  if (text == "resume") return study::ExistingSweep::Resume;
  if (text == "overwrite") return study::ExistingSweep::Overwrite;
  throw std::invalid_argument("existing: expected refuse, resume or overwrite, got '" + text + "'");
}

/// Calls back into Python after each point (GIL held). The first Python exception (the
/// callback's, or KeyboardInterrupt from a pending SIGINT) stops the sweep after this point and
/// is kept to be raised when the runner has returned.
class PointCallback {
 public:
  PointCallback(py::object progress, std::atomic<bool>& stop)
      : progress_(std::move(progress)), stop_(stop) {}

  void onPoint(const study::SweepProgress& p) {
    py::gil_scoped_acquire gil;
    if (error_) return;
    try {
      if (!progress_.is_none()) {
        py::dict info = rowDict(p.row);
        info["done"] = p.done;
        info["total"] = p.total;
        info["elapsed_s"] = p.elapsed_s;
        progress_(info);
      }
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    } catch (...) {
      error_ = std::current_exception();
      stop_.store(true);
    }
  }

  void onWarning(const std::string& text) {
    py::gil_scoped_acquire gil;
    if (error_) return;
    if (PyErr_WarnEx(PyExc_RuntimeWarning, text.c_str(), 1) != 0) {
      error_ = std::make_exception_ptr(py::error_already_set());
      stop_.store(true);
    }
  }

  /// Raises the kept exception, if any (GIL held).
  void raise() const {
    if (error_) std::rethrow_exception(error_);
  }

 private:
  py::object progress_;
  std::atomic<bool>& stop_;
  std::exception_ptr error_;
};

py::dict runSweep(const TaskHandle& task, const SweepArgs& args) {
  const study::SweepRequest request = sweepRequest(task, args);
  std::atomic<bool> stop{false};
  PointCallback callback(args.progress, stop);
  study::SweepRunOptions options;
  options.output = args.output;
  options.existing = existingSweep(args.existing);
  options.retry_failed = args.retry_failed;
  options.simulation_files = args.simulation_files;
  options.processes = study::checkedWholeNumber("processes", args.processes, 0, 1024);
  options.stop = io::StopToken(&stop);
  options.on_point = [&](const study::SweepProgress& p) { callback.onPoint(p); };
  options.on_warning = [&](const std::string& text) { callback.onWarning(text); };
  study::SweepRun run;
  {
    py::gil_scoped_release release;
    run = study::runSweep(request, options);
  }
  callback.raise();
  py::list rows;
  for (const trajopt::SweepRow& row : run.table.rows) rows.append(rowDict(row));
  py::dict out;
  out["rows"] = rows;
  out["interrupted"] = run.interrupted;
  out["left"] = run.left;
  out["worker_failure"] = run.worker_failure;
  return out;
}

void bindSweep(py::module_& m) {
  py::class_<SweepArgs>(m, "_SweepArgs", "jumpopt.sweep's keyword arguments.")
      .def(py::init<>())
      .def_readwrite("parameter", &SweepArgs::parameter)
      .def_readwrite("values", &SweepArgs::values)
      .def_readwrite("progress", &SweepArgs::progress)
      .def_readwrite("output", &SweepArgs::output)
      .def_readwrite("existing", &SweepArgs::existing)
      .def_readwrite("retry_failed", &SweepArgs::retry_failed)
      .def_readwrite("simulation_files", &SweepArgs::simulation_files)
      .def_readwrite("processes", &SweepArgs::processes)
      .def_readwrite("cold", &SweepArgs::cold)
      .def_readwrite("verify", &SweepArgs::verify)
      .def_readwrite("multipliers", &SweepArgs::multipliers)
      .def_readwrite("starts", &SweepArgs::starts)
      .def_readwrite("print_level", &SweepArgs::print_level);
  m.def("_sweep", &runSweep, py::arg("task"), py::arg("args"),
        "study::runSweep (jumpopt.sweep's engine): its rows, whether it was interrupted, the "
        "points left and a worker's failure.");
}

}  // namespace

void bindStudy(py::module_& m) {
  py::class_<SimulateArgs>(m, "_SimulateArgs", "jumpopt.simulate's keyword arguments.")
      .def(py::init<>())
      .def_readwrite("p", &SimulateArgs::p)
      .def_readwrite("z1", &SimulateArgs::z1)
      .def_readwrite("friction", &SimulateArgs::friction)
      .def_readwrite("q", &SimulateArgs::q)
      .def_readwrite("seed", &SimulateArgs::seed)
      .def_readwrite("torque", &SimulateArgs::torque)
      .def_readwrite("flight", &SimulateArgs::flight)
      .def_readwrite("until", &SimulateArgs::until)
      .def_readwrite("kp", &SimulateArgs::kp)
      .def_readwrite("kd", &SimulateArgs::kd)
      .def_readwrite("time_limit", &SimulateArgs::time_limit)
      .def_readwrite("rtol", &SimulateArgs::rtol);
  m.def("_simulate", &simulateRobot, py::arg("robot"), py::arg("args"),
        "study::runSimulation with the setup of `jumpopt simulate` (jumpopt.simulate's engine).");

  py::class_<SearchHandle>(m, "SearchResult", R"(The grid search of the maximum-torque jump over
the start posture (p, z1) and its refinement (the paper's Fig. 7).)")
      .def_property_readonly(
          "data",
          [](const SearchHandle& s) { return fromJson(files::searchJson(s.setup, s.result)); },
          "search.json's content: the setup, the best grid point, the refined optimum, the "
          "calibration.")
      .def_property_readonly(
          "feasible", [](const SearchHandle& s) { return s.result.feasible(); },
          "Whether any grid point jumps.")
      .def_property_readonly(
          "best",
          [](const SearchHandle& s) -> py::object {
            if (!s.result.feasible()) return py::none();
            return pointDict(s.result.grid.points[s.result.grid.best]);
          },
          "The best grid point as a dict (p, z1, h_max_body, h_max_com, ...), None if none.")
      .def_property_readonly(
          "refined", [](const SearchHandle& s) { return pointDict(s.result.grid.refined.point); },
          "The refined optimum as a dict.")
      .def_property_readonly(
          "points",
          [](const SearchHandle& s) {
            py::list points;
            for (const sim::JumpPoint& point : s.result.grid.points)
              points.append(pointDict(point));
            return points;
          },
          "Every grid point as a dict, p-major (search.csv's rows).")
      .def(
          "save",
          [](const SearchHandle& s, const std::filesystem::path& dir) {
            files::writeSearchFolder(dir, s.setup, s.result);
          },
          py::arg("dir"), "Writes the files `jumpopt search -o DIR` writes.")
      .def("__str__", [](const SearchHandle& s) {
        return study::gridSummary(s.result) + study::calibrationSummary(s.result);
      });
  m.def("_search", &searchRobot, py::arg("robot"), py::arg("metric"), py::arg("p"), py::arg("z1"),
        py::arg("friction"), py::arg("calibrate_to"), py::arg("threads"), py::arg("rtol"),
        py::arg("resolution"), py::arg("seed"), "study::runSearch (jumpopt.search's engine).");
  bindSweep(m);
}

}  // namespace jumpopt::python
