// Task files for Python: a task loaded from its file or parsed from text (the dict that
// python/jumpopt/task.py edits, written back as YAML), every time with the task file's checks,
// and the named settings of `jumpopt solve --set` on top.
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "bindings.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/io/text.hpp"
#include "jumpopt/study/task_settings.hpp"
#include "jumpopt/trajopt/sweep.hpp"

namespace jumpopt::python {

namespace {

/// A plain YAML scalar as the Python value it reads as: None, a bool, an int, a float (.inf,
/// .nan included) or else the text; a quoted scalar stays text.
py::object scalarValue(const YAML::Node& node) {
  const std::string& text = node.Scalar();
  if (node.Tag() == "!") return py::str(text);
  if (text.empty() || text == "~" || text == "null" || text == "Null" || text == "NULL")
    return py::none();
  if (text == "true" || text == "True" || text == "TRUE") return py::bool_(true);
  if (text == "false" || text == "False" || text == "FALSE") return py::bool_(false);
  long long whole = 0;
  const char* end = text.data() + text.size();
  if (auto [ptr, ec] = std::from_chars(text.data(), end, whole); ec == std::errc() && ptr == end)
    return py::int_(whole);
  const std::string lower = [&] {
    std::string s = text;
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
  }();
  if (lower == ".inf" || lower == "+.inf") return py::float_(INFINITY);
  if (lower == "-.inf") return py::float_(-INFINITY);
  if (lower == ".nan") return py::float_(NAN);
  char* number_end = nullptr;
  const double number = std::strtod(text.c_str(), &number_end);
  if (number_end == text.c_str() + text.size()) return py::float_(number);
  return py::str(text);
}

py::object nodeValue(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map: {
      py::dict out;
      for (const auto& entry : node) out[nodeValue(entry.first)] = nodeValue(entry.second);
      return out;
    }
    case YAML::NodeType::Sequence: {
      py::list out;
      for (const auto& item : node) out.append(nodeValue(item));
      return out;
    }
    case YAML::NodeType::Scalar:
      return scalarValue(node);
    default:
      return py::none();
  }
}

/// A task file's content as a dict; the file's syntax errors are InputErrors naming it.
py::object yamlFileValue(const std::string& path) {
  const std::string text = io::readTextFile(path);
  try {
    return nodeValue(YAML::Load(text));
  } catch (const YAML::Exception& e) {
    throw InputError(path, "", std::string("not valid YAML: ") + e.what());
  }
}

TaskHandle loadTask(const std::string& path) {
  TaskHandle handle;
  handle.text = io::readTextFile(path);
  handle.file = loadTaskFile(path);
  handle.label = path;
  handle.path = path;
  return handle;
}

TaskHandle parseTask(const std::string& text, const std::string& label,
                     const std::string& base_directory, const std::vector<std::string>& settings,
                     const std::string& path) {
  TaskHandle handle =
      path.empty() ? TaskHandle{parseTaskFile(text, label, base_directory), label, "", text, {}}
                   : loadTask(path);
  study::applySettings(handle.file, settings, "Task.set");
  handle.settings = settings;
  return handle;
}

py::dict objectiveDict(const trajopt::ObjectiveWeights& weights) {
  py::dict out;
  out["body_height"] = weights.body_height;
  out["com_height"] = weights.com_height;
  out["energy"] = weights.energy;
  out["cost_of_transport"] = weights.cost_of_transport;
  return out;
}

}  // namespace

void bindTask(py::module_& m) {
  m.def("_yaml_file", &yamlFileValue, py::arg("path"),
        "A YAML file's content as dicts, lists and scalars (task.py's editable copy).");
  m.def("_load_task", &loadTask, py::arg("path"), "A task file, checked.");
  m.def("_parse_task", &parseTask, py::arg("text"), py::arg("label"), py::arg("base_directory"),
        py::arg("settings"), py::arg("path") = "",
        "A task from the text of a task file (relative robot paths from `base_directory`), or "
        "from the file `path` when given (its unchanged content), checked, with the NAME=VALUE "
        "settings applied in order.");
  py::class_<TaskHandle>(m, "_TaskHandle",
                         "A checked task (jumpopt.Task keeps one; read it through the Task).")
      .def_property_readonly("name", [](const TaskHandle& t) { return t.file.task.name; })
      .def_property_readonly("label", [](const TaskHandle& t) { return t.label; })
      .def_property_readonly("knots", [](const TaskHandle& t) { return t.file.task.knots; })
      .def_property_readonly("order", [](const TaskHandle& t) { return t.file.task.order; })
      .def_property_readonly("starts", [](const TaskHandle& t) { return t.file.starts; })
      .def_property_readonly("scheme",
                             [](const TaskHandle& t) {
                               return trajopt::schemeName(t.file.task.scheme);
                             })
      .def_property_readonly("transcription",
                             [](const TaskHandle& t) {
                               return trajopt::transcriptionName(t.file.task.transcription);
                             })
      .def_property_readonly("objective",
                             [](const TaskHandle& t) {
                               return objectiveDict(t.file.task.objective);
                             })
      .def_property_readonly("goal_height",
                             [](const TaskHandle& t) -> py::object {
                               if (!t.file.task.goal_height) return py::none();
                               return py::float_(*t.file.task.goal_height);
                             })
      .def_property_readonly("robot_path", [](const TaskHandle& t) { return t.file.robot_path; })
      .def_property_readonly("robot",
                             [](const TaskHandle& t) {
                               return RobotHandle{t.file.task.model, t.file.robot_path};
                             })
      .def_property_readonly("parameters", [](const TaskHandle& t) {
        return trajopt::sweepParameterNames(t.file);
      });
}

}  // namespace jumpopt::python
