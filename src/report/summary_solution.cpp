// A solution's summary table by its task kind: the NLP's row (planned) and its simulation's
// (simulated), with the columns that say what the kind optimized; and a simulation's alone.

#include <cmath>
#include <string>
#include <vector>

#include "jumpopt/report/drawing.hpp"
#include "summary_cells.hpp"

namespace jumpopt::report::summary_detail {

namespace {

using Row = std::vector<SummaryCell>;

/// A jump's height, stance and start: planned (NLP) or simulated.
struct JumpCells {
  SummaryCell h_pred = "", h_sim = "", T = "", p = "", z1 = "";
};

JumpCells nlpJump(const SolutionData& s) {
  return {fmtOr(s.h_max_predicted, "{:.4f}", " m"), fmtOr(s.h_max_simulated, "{:.4f}", " m"),
          ms(s.T), cm(s.p), cm(s.z1)};
}

JumpCells simulatedJump(const SimulationData& sim, const Model* model) {
  double p0 = kNaN, z0 = kNaN;
  if (sim.samples()) {
    if (const auto* z = sim.column("q.z")) z0 = z->front();
    if (model && !model->feet.empty() && sim.coordinates == model->coordinateNames()) {
      std::vector<double> q;
      for (const std::string& c : sim.coordinates) q.push_back(sim.column("q." + c)->front());
      p0 = robotPose(*model, q)[robotTopology(*model).feet[0]].x;
    }
  }
  return {SummaryCell{fmtOr(sim.ballistic_body_apex, "{:.4f}", " m") + " body (eq. 11)",
                      fmtOr(sim.ballistic_com_apex, "{:.4f}", " m") + " CoM (eq. 10)"},
          SummaryCell{fmtOr(sim.body_apex, "{:.4f}", " m") + " body",
                      fmtOr(sim.com_apex, "{:.4f}", " m") + " CoM"},
          ms(sim.take_off_time), cm(p0), cm(z0)};
}

SummaryCell statusOf(const SolutionData& s) {
  SummaryCell cell = s.status + (s.message.empty() ? "" : " — " + s.message);
  if (!s.verification_status.empty())
    cell.lines.push_back("simulation: " + s.verification_status +
                         (s.verification_reason.empty() ? "" : " (" + s.verification_reason + ")"));
  return cell;
}

std::string statusOf(const SimulationData& sim) {
  return sim.status + (sim.message.empty() ? "" : " — " + sim.message);
}

std::string objectiveOf(const SolutionData& s, TaskKind kind) {
  return fmtOr(s.objective, "{:.6g}") + " (" +
         (s.objective_name.empty() ? defaultObjectiveName(kind) : s.objective_name) + ")";
}

std::string iterationsOf(const SolutionData& s) {
  return s.iterations >= 0 ? std::to_string(s.iterations) : "—";
}

std::string energyJ(double joules) { return fmtOr(joules, "{:.4f}", " J"); }

double totalMotorEnergy(const SimulationData& sim) {
  if (sim.motor_energy.empty()) return kNaN;
  double sum = 0.0;
  for (const auto& [name, e] : sim.motor_energy) sum += e;
  return sum;
}

/// Eq. (29): E / (m g (h_max − z[1])).
double eta29(double energy, double apex, double z1, const Model* model) {
  if (!model) return kNaN;
  const double rise = apex - z1;
  return rise > 0 ? energy / (model->totalMass() * model->gravity * rise) : kNaN;
}

SummaryCell designValues(const std::map<std::string, SolutionData::DesignValue>& values,
                         bool length) {
  SummaryCell cell;
  for (const auto& [name, v] : values)
    cell.lines.push_back(name + ": " + (length ? cm(v.value) : fmtOr(v.value, "{:.3f}")) +
                         (v.free ? " (optimized)" : " (fixed)"));
  return cell.lines.empty() ? SummaryCell("—") : cell;
}

void gaitRows(const SolutionData& s, const SimulationData* sim, const Model* model,
              SummaryTable& t) {
  t.columns = {"result", "status",      "objective",     "η (eq. 38)", "step length",
               "speed",  "flight time", "landing error", "iterations", "time"};
  const double period = s.T + s.gait_flight_time;
  const double planned_speed =
      period > 0 ? std::copysign(s.gait_step_length / period, s.gait_desired_velocity) : kNaN;
  t.rows.push_back({"optimized gait cycle (NLP)", statusOf(s), objectiveOf(s, TaskKind::Gait),
                    fmtOr(s.gait_cost_of_transport, "{:.4f}"), cm(s.gait_step_length),
                    fmtOr(planned_speed, "{:+.3f}", " m/s"), ms(s.gait_flight_time), "— (plan)",
                    iterationsOf(s), fmtOr(s.solve_time_s, "{:.3g}", " s")});
  if (!sim) return;
  const GaitCycleMeasures m =
      model ? measureGaitCycles(*sim, *model, s.gait_step_length) : GaitCycleMeasures{};
  t.rows.push_back({fmt::format("gait simulation, {} cycles, joints tracking the plan", m.cycles),
                    statusOf(*sim), "—", fmtOr(m.cost_of_transport, "{:.4f}") + " (cycle 1)",
                    cm(std::abs(m.mean_step)) + " (mean)", fmtOr(m.speed, "{:+.3f}", " m/s"),
                    ms(m.mean_flight_time) + " (mean)", cm(m.landing_error) + " (largest)", "—",
                    "—"});
  t.legend = "η: cost of transport, stance motor energy / (m g |step|), eq. (38). Speed: step / "
             "(stance + flight) planned; simulated, the first to the last landing's foot x over "
             "their time. Landing error: the largest | |step| − planned step | over the cycles.";
  if (!model) t.legend += " No robot file: the simulated steps are not measured.";
}

}  // namespace

SummaryTable solutionTable(const SolutionData& s, const SimulationData* sim, const Model* model) {
  const TaskKind kind = taskKind(s);
  SummaryTable t;
  t.caption = (s.task.empty() ? std::string("Task") : "Task '" + s.task + "'") + ": " +
              toString(kind) + ", optimizing " +
              (s.objective_name.empty() ? defaultObjectiveName(kind) : s.objective_name) + ".";
  if (kind == TaskKind::Gait) {
    gaitRows(s, sim, model, t);
    return t;
  }
  const JumpCells nlp = nlpJump(s);
  const JumpCells simulated = sim ? simulatedJump(*sim, model) : JumpCells{};
  const std::string sim_label = "open-loop simulation of it";
  const double sim_energy = std::isfinite(s.simulated_energy) ? s.simulated_energy
                            : sim                             ? totalMotorEnergy(*sim)
                                                              : kNaN;
  const Row head = {"optimized jump (NLP)", statusOf(s), objectiveOf(s, kind)};
  const Row tail = {iterationsOf(s), fmtOr(s.solve_time_s, "{:.3g}", " s")};
  auto row = [&](Row r, const Row& cells, const Row& end) {
    r.insert(r.end(), cells.begin(), cells.end());
    r.insert(r.end(), end.begin(), end.end());
    return r;
  };
  const Row sim_head = {sim_label, sim ? statusOf(*sim) : "", "—"};
  const Row no_tail = {"—", "—"};
  switch (kind) {
    case TaskKind::MinEnergy:
      t.columns = {"result",          "status",     "objective",  "energy", "h_max predicted",
                   "h_max simulated", "T (stance)", "iterations", "time"};
      t.rows.push_back(row(head, {energyJ(s.energy), nlp.h_pred, nlp.h_sim, nlp.T}, tail));
      if (sim)
        t.rows.push_back(row(sim_head,
                             {energyJ(sim_energy), simulated.h_pred, simulated.h_sim, simulated.T},
                             no_tail));
      t.legend = "Energy: ∫|τθ̇|dt over the stance, eq. (13), on the knots (NLP) or simulated.";
      break;
    case TaskKind::CostOfTransport:
      t.columns = {"result",          "status",          "objective",  "η (eq. 29)", "energy",
                   "h_max predicted", "h_max simulated", "T (stance)", "iterations", "time"};
      t.rows.push_back(row(head,
                           {fmtOr(eta29(s.energy, s.h_max_predicted, s.z1, model), "{:.4f}"),
                            energyJ(s.energy), nlp.h_pred, nlp.h_sim, nlp.T},
                           tail));
      if (sim)
        t.rows.push_back(row(sim_head,
                             {fmtOr(eta29(sim_energy, s.h_max_simulated, s.z1, model), "{:.4f}"),
                              energyJ(sim_energy), simulated.h_pred, simulated.h_sim, simulated.T},
                             no_tail));
      t.legend = "η = E / (m g (h_max − z[1])), eq. (29): the energy per height gained.";
      break;
    case TaskKind::Design:
      t.columns = {"result",          "status",       "objective",
                   "gear ratio γ",    "link lengths", "h_max predicted",
                   "h_max simulated", "energy",       "T (stance)",
                   "iterations",      "time"};
      t.rows.push_back(row(head,
                           {designValues(s.gear_ratio, false), designValues(s.link_lengths, true),
                            nlp.h_pred, nlp.h_sim, energyJ(s.energy), nlp.T},
                           tail));
      if (sim)
        t.rows.push_back(row(sim_head,
                             {"(the same robot)", "", simulated.h_pred, simulated.h_sim,
                              energyJ(sim_energy), simulated.T},
                             no_tail));
      t.legend = "The design the plan is for: the optimized gear ratios and link lengths.";
      break;
    default:  // the paper's maximum-height jump, and a feasibility task
      t.columns = {"result",     "status", "objective", "h_max predicted", "h_max simulated",
                   "T (stance)", "p",      "z[1]",      "iterations",      "time"};
      t.rows.push_back(row(head, {nlp.h_pred, nlp.h_sim, nlp.T, nlp.p, nlp.z1}, tail));
      if (sim)
        t.rows.push_back(
            row(sim_head,
                {simulated.h_pred, simulated.h_sim, simulated.T, simulated.p, simulated.z1},
                no_tail));
  }
  t.legend += std::string(t.legend.empty() ? "" : " ") +
              "h_max predicted: by the NLP, or the ballistic apex from the simulated take-off "
              "state (eq. 11 for the body, eq. 10 for the centre of mass); simulated: the highest "
              "point reached in the simulated flight. T: stance duration up to take-off.";
  return t;
}

SummaryTable simulationTable(const SimulationData& sim, const Model* model) {
  SummaryTable t;
  t.caption = "Simulation (no optimization): " + std::to_string(sim.stancePhaseCount()) +
              " stance phase" + (sim.stancePhaseCount() == 1 ? "" : "s") + ".";
  t.columns = {"result", "status", "h_max predicted", "h_max simulated", "T (stance)", "p", "z[1]"};
  const JumpCells c = simulatedJump(sim, model);
  t.rows.push_back({"simulated jump", statusOf(sim), c.h_pred, c.h_sim, c.T, c.p, c.z1});
  t.legend = "h_max predicted: the ballistic apex from the simulated take-off state (eq. 11 for "
             "the body, eq. 10 for the centre of mass); simulated: the highest point reached in "
             "the flight. T: stance duration up to the first take-off; p, z[1]: the start.";
  return t;
}

}  // namespace jumpopt::report::summary_detail
