// sequence.json and sequence_knots.csv: the one writer of each (readers: sequence_reader.cpp).
#include "jumpopt/files/sequence_files.hpp"

#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "jumpopt/files/format.hpp"
#include "jumpopt/files/sequence_data.hpp"
#include "jumpopt/io/atomic_file.hpp"
#include "jumpopt/trajopt/contact_phases.hpp"
#include "jumpopt/trajopt/sequence_forces.hpp"
#include "objective_text.hpp"

namespace jumpopt::files {

namespace {

using nlohmann::json;

json nullable(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::vector<std::string> actuatorNames(const Model& model) {
  std::vector<std::string> names;
  for (int j : model.actuatedJoints()) names.push_back(model.joints[j].name);
  return names;
}

/// One array per column of `values` (knots x columns), keyed by `names`.
json columns(const std::vector<std::string>& names, const Eigen::MatrixXd& values) {
  json out = json::object();
  for (int c = 0; c < values.cols(); ++c) {
    std::vector<double> column(values.rows());
    for (int k = 0; k < values.rows(); ++k) column[k] = values(k, c);
    out[names[c]] = column;
  }
  return out;
}

json summaryJson(const trajopt::JumpTask& task, const trajopt::SequenceResult& s) {
  const trajopt::SequenceFigures& f = s.figures;
  return {{"status", s.statusText()},
          {"message", s.result.message},
          {"solver_status", s.result.solver_status},
          {"iterations", s.result.iterations},
          {"solve_time_s", s.result.wall_time},
          {"objective", nullable(s.result.objective)},
          {"objective_name", sequenceObjectiveName(task)},
          {"constraint_violation", nullable(s.result.constraint_violation)},
          {"distance_m", nullable(f.distance)},
          {"flight_time_s", f.flight_time},
          {"apex_m", nullable(f.apex)},
          {"energy_J", f.energy},
          {"best_start", s.best_start},
          {"converged_starts", s.converged_starts},
          // The simulator's verdict (verifySequence: the tracking run's), "not run" without it.
          {"verification",
           {{"status", trajopt::toString(s.verification)}, {"reason", s.verification_reason}}}};
}

json phasesJson(const trajopt::JumpTask& task, const trajopt::SequencePlan& plan) {
  const std::vector<double> starts = trajopt::phaseStartTimes(plan.durations);
  json out = json::array();
  for (std::size_t p = 0; p < task.phases.size(); ++p) {
    std::vector<std::string> feet;
    for (int foot : task.phases[p].contacts) feet.push_back(task.model.feet[foot].name);
    out.push_back({{"name", trajopt::phaseLabel(task.phases, static_cast<int>(p))},
                   {"contacts", feet},
                   {"start_s", starts[p]},
                   {"duration_s", plan.durations[p]},
                   {"knots", task.phases[p].knots}});
  }
  return out;
}

/// The ground the plan stands on, for the report to draw it: the base plane, steps and boxes.
json groundJson(const trajopt::JumpTask& task) {
  json steps = json::array(), boxes = json::array();
  for (const TerrainStep& s : task.terrain.steps)
    steps.push_back(
        {{"name", s.name}, {"x", {s.x0, s.x1}}, {"height", s.height}, {"mu", nullable(s.mu)}});
  for (const TerrainBox& b : task.terrain.keep_out)
    boxes.push_back({{"name", b.name}, {"x", {b.x0, b.x1}}, {"z", {b.z0, b.z1}}});
  return {{"slope_rad", task.slope},
          {"mu", nullable(task.friction_mu)},
          {"steps", steps},
          {"keep_out", boxes}};
}

json sequenceJson(const trajopt::JumpTask& task, const trajopt::SequenceResult& s) {
  const Model& model = task.model;
  const trajopt::SequencePlan& plan = s.plan;
  json j;
  j["format"] = kSequenceJson.name;
  j["version"] = kSequenceJson.version;
  j["robot"] = model.name;
  j["task"] = task.name;
  j["summary"] = summaryJson(task, s);
  j["transcription"] = {{"variables", s.variables}, {"constraints", s.constraints}};
  j["ground"] = groundJson(task);
  j["phases"] = phasesJson(task, plan);
  json starts = json::array();
  for (const trajopt::SequenceStart& st : s.starts)
    starts.push_back(
        {{"flight_speed", st.flight_speed},
         {"status", st.status == SolveStatus::Success ? std::string("solved")
                                                      : std::string(toString(st.status))},
         {"iterations", st.iterations},
         {"time_s", st.wall_time},
         {"objective", nullable(st.objective)},
         {"constraint_violation", nullable(st.constraint_violation)}});
  j["starts"] = starts;
  j["coordinates"] = model.coordinateNames();
  j["actuators"] = actuatorNames(model);
  j["knots"] = {{"t", plan.t},
                {"phase", plan.phase},
                {"q", columns(model.coordinateNames(), plan.q)},
                {"qd", columns(model.coordinateNames(), plan.qd)},
                {"tau", columns(actuatorNames(model), plan.tau)}};
  return j;
}

}  // namespace

std::string sequenceObjectiveName(const trajopt::JumpTask& task) {
  const trajopt::ObjectiveWeights& w = task.objective;
  return detail::objectiveText({
      {w.distance, "-(body x at the last knot) [m]"},
      {w.body_height, "-(body apex), eq. (11)"},
      {w.com_height, "-(CoM apex), eq. (10)"},
      {w.energy, "mechanical energy [J], eq. (13)"},
      {w.time, "sum of the phases' durations [s]"},
      {task.torque_regularization, "sum of squared torque coefficients"},
  });
}

std::string sequenceJsonText(const trajopt::JumpTask& task, const trajopt::SequenceResult& s) {
  // A message may hold bytes that are not UTF-8: written with U+FFFD rather than losing results.
  return sequenceJson(task, s).dump(2, ' ', false, json::error_handler_t::replace) + "\n";
}

std::string sequenceKnotsCsv(const trajopt::JumpTask& task, const trajopt::SequencePlan& plan) {
  const Model& model = task.model;
  std::string out = csvFormatLine(kSequenceKnotsCsv) + "t [s],phase";
  for (const auto& c : model.coordinateNames()) out += "," + columnHeader("q." + c, "");
  for (const auto& c : model.coordinateNames()) out += "," + columnHeader("qd." + c, "");
  for (const auto& a : actuatorNames(model)) out += "," + columnHeader("tau." + a, "N m");
  for (const auto& foot : model.feet)
    out += "," + columnHeader(kNormalForceColumn + foot.name, "N") + "," +
           columnHeader(kTangentialForceColumn + foot.name, "N");
  out += "\n";
  // Each stance foot's force in the simulator's frame, 0 in the air (sequence_forces.hpp).
  const trajopt::KnotContactForces forces = trajopt::knotContactForces(task, plan);
  for (int k = 0; k < static_cast<int>(plan.t.size()); ++k) {
    out += fmt::format("{:.17g},{}", plan.t[k], plan.phase[k]);
    for (const Eigen::MatrixXd* block : {&plan.q, &plan.qd, &plan.tau})
      for (int i = 0; i < block->cols(); ++i) out += fmt::format(",{:.17g}", (*block)(k, i));
    for (int i = 0; i < forces.normal.cols(); ++i)
      out += fmt::format(",{:.17g},{:.17g}", forces.normal(k, i), forces.tangential(k, i));
    out += "\n";
  }
  return out;
}

void writeSequenceFiles(const std::filesystem::path& dir, const trajopt::JumpTask& task,
                        const trajopt::SequenceResult& result) {
  io::writeFileAtomically(dir / "sequence.json", sequenceJsonText(task, result));
  io::writeFileAtomically(dir / "sequence_knots.csv", sequenceKnotsCsv(task, result.plan));
}

}  // namespace jumpopt::files
