#include "jumpopt/report/figures.hpp"

#include <algorithm>

#include "figure_helpers.hpp"
#include "jumpopt/report/sequence.hpp"

namespace jumpopt::report {

using namespace figure_detail;

GroundProfile folderGround(const ResultFolder& folder) {
  // Wide enough for any figure: each clips it to its own x range.
  double lo = 0.0, hi = 0.0;
  if (folder.simulation)
    if (const std::vector<double>* x = folder.simulation->column("q.x"); x && !x->empty()) {
      lo = *std::min_element(x->begin(), x->end());
      hi = *std::max_element(x->begin(), x->end());
    }
  return groundProfile(folder, lo - 5.0, hi + 5.0);
}

std::vector<Figure> buildFigures(const ResultFolder& folder, const Model* model,
                                 std::vector<std::string>& notes, const GroundProfile* given) {
  std::vector<Figure> figures;
  const SimulationData* sim =
      folder.simulation && folder.simulation->samples() ? &*folder.simulation : nullptr;
  if (folder.simulation && !sim)
    notes.push_back("simulation.json has no history samples: no time histories");
  const std::optional<SolutionData> plan = sequencePlanOf(folder);  // a sequence's knots
  const SolutionData* sol = folder.solution && !folder.solution->t.empty() ? &*folder.solution
                            : plan && !plan->t.empty()                     ? &*plan
                                                                           : nullptr;
  auto add = [&](Figure f) {
    if (!f.name.empty()) figures.push_back(std::move(f));
  };
  const GroundProfile ground = given ? *given : folderGround(folder);
  if (sim && model)
    add(snapshots(*sim, *model, ground));
  else if (sim)
    notes.push_back("snapshots: no robot file (robot.yaml) in the folder: the robot is not drawn");
  const std::vector<PhaseInterval> phases = phaseIntervals(folder);
  if (sim || sol) {
    if (Figure joints = jointAngles(sim, sol, phases); !joints.name.empty())
      add(std::move(joints));
    else
      notes.push_back("joint_angles: the files name no joint coordinate with samples");
    if ((sim && col(*sim, "q.z")) || (sol && sol->q.count("z")))
      add(bodyHeight(sim, sol, model, folder.mujoco ? &*folder.mujoco : nullptr, phases));
    add(torque(sim, sol, model, phases, notes));
    add(groundForces(sim, sol, phases, notes));
    add(speedTorque(sim, sol, model));
  }
  if (sim &&
      (sim->stancePhaseCount() >= 2 || (sim->stancePhaseCount() == 1 && sim->phases.size() >= 3)))
    add(gaitPaths(*sim, model, ground));
  if (folder.search) add(searchHeatmap(*folder.search));
  if (folder.sweep) add(sweepFigure(*folder.sweep));
  if (folder.study)
    for (Figure& f : designStudyFigures(*folder.study, notes)) add(std::move(f));
  return figures;
}

}  // namespace jumpopt::report
