// A previous sequence.json as a sequence's warm start: read by the result files' own reader
// (the file may come from anyone), then checked against the task it is to start, field by
// field, so that a result of another robot, other phases or other knot counts is refused by
// name rather than solved from a point of another NLP.
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "jumpopt/files/sequence_data.hpp"
#include "jumpopt/files/sequence_files.hpp"
#include "jumpopt/input_error.hpp"

namespace jumpopt::files {

namespace {

std::string namesText(const std::vector<std::string>& names) {
  return fmt::format("[{}]", fmt::join(names, ", "));
}

/// The phases one by one: as many, the same feet in contact, the same knot counts.
void checkPhases(const SequenceData& data, const trajopt::JumpTask& task) {
  const std::string file = data.file.string();
  if (data.phases.size() != task.phases.size())
    throw InputError(file, "phases",
                     fmt::format("has {} phases, the task {}: a warm start needs the task's phases",
                                 data.phases.size(), task.phases.size()));
  for (std::size_t p = 0; p < task.phases.size(); ++p) {
    const trajopt::ContactPhase& phase = task.phases[p];
    std::vector<std::string> feet;
    for (int foot : phase.contacts) feet.push_back(task.model.feet[foot].name);
    if (data.phases[p].contacts != feet)
      throw InputError(file, fmt::format("phases[{}].contacts", p),
                       fmt::format("is {}, the task's phase {} is on {}",
                                   namesText(data.phases[p].contacts), p, namesText(feet)));
    if (data.phases[p].knots != phase.knots)
      throw InputError(file, fmt::format("phases[{}].knots", p),
                       fmt::format("is {}, the task's phase {} has {} knots", data.phases[p].knots,
                                   p, phase.knots));
  }
}

/// One column per name, every value finite: the knots × names matrix.
Eigen::MatrixXd knotColumns(const SequenceData& data,
                            const std::map<std::string, std::vector<double>>& series,
                            const std::vector<std::string>& names, const std::string& field) {
  const Eigen::Index knots = static_cast<Eigen::Index>(data.t.size());
  Eigen::MatrixXd out(knots, static_cast<Eigen::Index>(names.size()));
  for (std::size_t c = 0; c < names.size(); ++c) {
    const std::vector<double>& values = series.at(names[c]);  // the reader checked each is there
    for (Eigen::Index k = 0; k < knots; ++k) {
      if (!std::isfinite(values[k]))
        throw InputError(data.file.string(), fmt::format("{}.{}[{}]", field, names[c], k),
                         "expected a finite number to start from");
      out(k, static_cast<Eigen::Index>(c)) = values[k];
    }
  }
  return out;
}

}  // namespace

trajopt::SequencePlan readSequenceWarmStart(const std::filesystem::path& path,
                                            const trajopt::JumpTask& task) {
  const SequenceData data = readSequenceJson(path);
  const std::string file = data.file.string();
  const Model& model = task.model;
  const std::vector<std::string> coordinates = model.coordinateNames();
  std::vector<std::string> actuators;
  for (int j : model.actuatedJoints()) actuators.push_back(model.joints[j].name);
  if (data.coordinates != coordinates)
    throw InputError(file, "coordinates",
                     fmt::format("is {}, the task's robot has {}", namesText(data.coordinates),
                                 namesText(coordinates)));
  if (data.actuators != actuators)
    throw InputError(file, "actuators",
                     fmt::format("is {}, the task's robot has {}", namesText(data.actuators),
                                 namesText(actuators)));
  checkPhases(data, task);
  trajopt::SequencePlan plan;
  plan.phase = data.phase;
  plan.t = data.t;
  for (const SequencePhaseData& phase : data.phases) plan.durations.push_back(phase.duration_s);
  plan.q = knotColumns(data, data.q, coordinates, "knots.q");
  plan.qd = knotColumns(data, data.qd, coordinates, "knots.qd");
  plan.tau = knotColumns(data, data.tau, actuators, "knots.tau");
  return plan;
}

}  // namespace jumpopt::files
