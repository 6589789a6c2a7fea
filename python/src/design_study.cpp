// jumpopt.design_study: study::runStudy (study/design_study.hpp) on a task file, its points a
// grid, a sample or a list, with the GIL released while it solves. After every point the GIL is
// taken for PyErr_CheckSignals(): Ctrl-C stops the study after that point through the runner's
// stop token, and KeyboardInterrupt is raised once the runner has returned (its files written,
// so resume="resume" finishes it).
#include <atomic>
#include <cstdint>
#include <exception>
#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "jumpopt/files/study_files.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/study/design_study.hpp"
#include "jumpopt/study/task_settings.hpp"

namespace jumpopt::python {

namespace {

struct DesignStudyArgs {
  std::vector<std::string> vary, box;
  int sample = 0;
  std::uint64_t seed = 1;
  std::string method = "lhs", points, pareto, shard, output;
  std::string existing = "refuse";  ///< refuse | resume | overwrite
  int processes = 1;
  bool cold = false, verify = true;
  std::optional<int> starts;
};

study::ExistingSweep existing(const std::string& text) {
  if (text == "refuse") return study::ExistingSweep::Refuse;
  if (text == "resume") return study::ExistingSweep::Resume;
  if (text == "overwrite") return study::ExistingSweep::Overwrite;
  throw std::invalid_argument("existing: expected refuse, resume or overwrite, got '" + text + "'");
}

/// A row of study.csv as a dict: the parameters by name, then the outcome's columns.
py::dict studyRowDict(const files::StudyTable& table, const files::StudyRow& row) {
  py::dict parameters;
  for (std::size_t p = 0; p < table.parameters.size(); ++p)
    parameters[py::str(table.parameters[p])] = row.values[p];
  py::dict d;
  d["index"] = row.point.index;
  d["parameters"] = parameters;
  d["status"] = row.point.status;
  d["verification"] = row.verification;
  d["objective"] = row.point.objective;
  d["energy"] = row.point.energy;
  d["eta"] = row.point.eta;
  d["T"] = row.point.T;
  d["predicted_apex"] = row.point.predicted_apex;
  d["simulated_apex"] = row.point.simulated_apex;
  d["iterations"] = row.point.iterations;
  d["time_s"] = row.point.time_s;
  d["starts"] = row.spread.starts;
  d["objective_min"] = row.spread.objective_min;
  d["objective_max"] = row.spread.objective_max;
  d["pareto"] = row.pareto;
  d["start"] = row.point.start;
  d["message"] = row.point.message;
  return d;
}

py::list runDesignStudy(const TaskHandle& task, const DesignStudyArgs& a) {
  if (task.path.empty())
    throw InputError(task.label, "",
                     "a design study runs a task file: load it with Task.load (changes by "
                     "Task.set are kept) rather than building it from a dict");
  study::StudySetup setup;
  setup.task_path = task.path;
  setup.sets = task.settings;
  setup.varies = a.vary;
  setup.sample = a.sample;
  setup.box = a.box;
  setup.seed = a.seed;
  setup.method = a.method;
  setup.points_file = a.points;
  setup.pareto = a.pareto;
  setup.shard = a.shard;
  setup.starts = a.starts;
  setup.cold = a.cold;
  setup.no_verify = !a.verify;
  const study::StudyRequest request = study::prepareStudy(setup);
  std::atomic<bool> stop{false};
  std::exception_ptr interrupt;
  study::StudyRunOptions options;
  options.output = a.output;
  options.existing = existing(a.existing);
  options.processes = study::checkedWholeNumber("processes", a.processes, 0, 1024);
  options.stop = io::StopToken(&stop);
  options.on_point = [&](const study::StudyProgress&) {
    py::gil_scoped_acquire gil;
    if (!interrupt && PyErr_CheckSignals() != 0) {
      interrupt = std::make_exception_ptr(py::error_already_set());
      stop.store(true);
    }
  };
  study::StudyRun run;
  {
    py::gil_scoped_release release;
    run = study::runStudy(request, options);
  }
  if (interrupt) std::rethrow_exception(interrupt);
  if (!run.worker_failure.empty())
    throw std::runtime_error(run.worker_failure + "; run the study again with resume");
  py::list rows;
  for (const files::StudyRow& row : run.table.rows) rows.append(studyRowDict(run.table, row));
  return rows;
}

}  // namespace

void bindDesignStudy(py::module_& m) {
  py::class_<DesignStudyArgs>(m, "_DesignStudyArgs", "jumpopt.design_study's keyword arguments.")
      .def(py::init<>())
      .def_readwrite("vary", &DesignStudyArgs::vary)
      .def_readwrite("box", &DesignStudyArgs::box)
      .def_readwrite("sample", &DesignStudyArgs::sample)
      .def_readwrite("seed", &DesignStudyArgs::seed)
      .def_readwrite("method", &DesignStudyArgs::method)
      .def_readwrite("points", &DesignStudyArgs::points)
      .def_readwrite("pareto", &DesignStudyArgs::pareto)
      .def_readwrite("shard", &DesignStudyArgs::shard)
      .def_readwrite("output", &DesignStudyArgs::output)
      .def_readwrite("existing", &DesignStudyArgs::existing)
      .def_readwrite("processes", &DesignStudyArgs::processes)
      .def_readwrite("cold", &DesignStudyArgs::cold)
      .def_readwrite("verify", &DesignStudyArgs::verify)
      .def_readwrite("starts", &DesignStudyArgs::starts);
  m.def("_design_study", &runDesignStudy, py::arg("task"), py::arg("args"),
        "study::runStudy (jumpopt.design_study's engine): the rows of study.csv as dicts.");
}

}  // namespace jumpopt::python
