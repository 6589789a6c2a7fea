// A jump's time histories (joint angles, body height, torque, ground forces) and its path in the
// motors' speed-torque plane, the simulation as lines and the NLP's knots as markers.

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "figure_helpers.hpp"
#include "jumpopt/report/drawing.hpp"

namespace jumpopt::report::figure_detail {

namespace {

/// A time panel over [a, b] [s]: its own settings (marks, axes), the phase bands, the range, the
/// key (with the bands' kinds) or none, and the plot.
std::string timePanel(const std::vector<PhaseInterval>& phases, double a, double b,
                      const std::string& plots, const std::string& key, const std::string& title,
                      const std::string& settings = "", double label_at = 0.96) {
  return clearMarks() + settings + phaseBands(phases, a, b, label_at) +
         fmt::format("set xrange [{}:{}]\n", num(1e3 * a), num(1e3 * b)) + "set title " +
         io::gnuplotString(title) + "\n" + (key.empty() ? "unset key\n" : key + "\n") + "plot " +
         plots + (key.empty() ? "" : phaseBandKeys(phases, a, b)) + "\n";
}

/// Whether a run is drawn twice: its first kDetailCycles cycles and the whole run.
bool detailAndWhole(const std::vector<PhaseInterval>& phases) {
  return countKind(phases, "stance") > kDetailCycles;
}

std::string wholeRunTitle(const std::vector<PhaseInterval>& phases) {
  return fmt::format("the whole run: {} stance phases", countKind(phases, "stance"));
}

std::string detailTitle() { return fmt::format("the first {} cycles", kDetailCycles); }

}  // namespace

Figure jointAngles(const SimulationData* sim, const SolutionData* sol,
                   const std::vector<PhaseInterval>& phases) {
  Figure f;
  f.name = "joint_angles";
  f.title = "Joint angles";
  const std::vector<std::string> coords =
      angleCoordinates(sim ? sim->coordinates : sol->coordinates);
  std::string plots;
  for (std::size_t i = 0; i < coords.size(); ++i) {
    if (sim) {
      Block b("SIM" + std::to_string(i));
      const auto& t = *col(*sim, "t");
      const auto& q = *col(*sim, "q." + coords[i]);
      for (std::size_t k = 0; k < t.size(); ++k) b.row({1e3 * t[k], kRad2Deg * q[k]});
      f.data += b.str();
      plots += fmt::format("{}$SIM{} using 1:2 with lines lw 2.2 lc rgb '{}' title {}",
                           plots.empty() ? "" : ", \\\n     ", i, colour(i),
                           io::gnuplotString(coords[i] + (sol ? " (simulation)" : "")));
    }
    if (sol && sol->q.count(coords[i])) {
      Block b("NLP" + std::to_string(i));
      const auto& q = sol->q.at(coords[i]);
      for (std::size_t k = 0; k < sol->t.size(); ++k) b.row({1e3 * sol->t[k], kRad2Deg * q[k]});
      f.data += b.str();
      plots += fmt::format("{}$NLP{} using 1:2 with points pt 6 ps 1.2 lw 1.5 lc rgb '{}' title {}",
                           plots.empty() ? "" : ", \\\n     ", i, colour(i),
                           io::gnuplotString(coords[i] + " (NLP knots)"));
    }
  }
  if (plots.empty()) return Figure{};  // no joint coordinate: buildFigures notes it
  const double t1 = sim ? col(*sim, "t")->back() : sol->t.back();
  const std::string key = "set key tmargin center horizontal";
  f.script = clearMarks() + "set xlabel 't [ms]'\nset ylabel 'joint angle [deg]'\n";
  if (detailAndWhole(phases)) {
    const auto [d0, d1] = firstCyclesWindow(phases, kDetailCycles);
    f.height = 820;
    f.script += multiplotLayout(2, 1) + timePanel(phases, d0, d1, plots, key, detailTitle()) +
                timePanel(phases, 0, t1, plots, "", wholeRunTitle(phases)) + "unset multiplot\n";
  } else {
    f.script += timePanel(phases, 0, t1, plots, key, "");
  }
  f.script += "unset title\nset xrange [*:*]\n";
  f.caption = std::string("Joint angles against time") +
              (sim && sol ? ": the open-loop simulation of the optimized torques (lines) and the "
                            "NLP's knots (markers)."
                          : ".") +
              " The bands are the phases (green: stance, blue: flight).";
  if (detailAndWhole(phases))
    f.caption += fmt::format(" Top: the first {} cycles; bottom: the whole run.", kDetailCycles);
  f.axis_labels = {"t [ms]", "joint angle [deg]"};
  return f;
}

Figure bodyHeight(const SimulationData* sim, const SolutionData* sol, const Model* model,
                  const MujocoTrajectory* mujoco, const std::vector<PhaseInterval>& phases) {
  Figure f;
  f.name = "body_height";
  f.title = "Body height and velocity: predicted against simulated";
  std::string top, bottom, marks;
  double zmax = 0.0;
  if (sim) {
    const auto& t = *col(*sim, "t");
    const auto& z = *col(*sim, "q.z");
    const auto& zd = *col(*sim, "qd.z");
    Block b("SIM");
    for (std::size_t k = 0; k < t.size(); ++k) {
      double zc = kNaN;
      if (model) {
        std::vector<double> q;
        for (const std::string& c : sim->coordinates) q.push_back((*col(*sim, "q." + c))[k]);
        zc = robotPose(*model, q).back().z;
      }
      b.row({1e3 * t[k], z[k], zd[k], zc});
      zmax = std::max(zmax, std::max(z[k], std::isfinite(zc) ? zc : 0.0));
    }
    f.data += b.str();
    top = "$SIM using 1:2 with lines lw 2.2 lc rgb '#0072B2' title 'body z (simulation)'";
    if (model)
      top += ", \\\n     $SIM using 1:4 with lines lw 2 dt 4 lc rgb '#D55E00' title 'CoM z "
             "(simulation)'";
    bottom = "$SIM using 1:3 with lines lw 2.2 lc rgb '#0072B2' title 'body ż (simulation)'";
    int label = 1;
    auto hline = [&](double h, const std::string& text, const char* rgb) {
      if (!std::isfinite(h)) return;
      zmax = std::max(zmax, h);
      marks += fmt::format("set arrow {} from graph 0, first {} to graph 1, first {} nohead dt 2 "
                           "lw 1.5 lc rgb '{}' front\n",
                           label, h, h, rgb);
      marks += fmt::format(
          "set label {} {} at graph 0.17, first {} offset 0,0.6 tc rgb '{}' font ',12' front\n",
          label, io::gnuplotString(text), h, rgb);
      ++label;
    };
    if (sol) {
      hline(sol->h_max_predicted,
            fmt::format("predicted by the NLP: {:.3f} m", sol->h_max_predicted), "#009E73");
    } else {
      hline(sim->ballistic_body_apex,
            fmt::format("predicted body apex, eq. (11): {:.3f} m", sim->ballistic_body_apex),
            "#0072B2");
      hline(sim->ballistic_com_apex,
            fmt::format("predicted CoM apex, eq. (10): {:.3f} m", sim->ballistic_com_apex),
            "#D55E00");
    }
    for (const SimulationPhase& phase : sim->phases)
      if (phase.kind == "flight" && std::isfinite(phase.body_apex_time)) {
        Block a("APEX" + std::to_string(label));
        a.row({1e3 * phase.body_apex_time, phase.body_apex_height});
        f.data += a.str();
        top += fmt::format(
            ", \\\n     $APEX{} using 1:2 with points pt 9 ps 2 lc rgb '#000000' title {}", label,
            io::gnuplotString(fmt::format("simulated apex {:.3f} m", phase.body_apex_height)));
        ++label;
        break;
      }
  }
  if (sol && sol->q.count("z")) {
    Block b("NLP");
    for (std::size_t k = 0; k < sol->t.size(); ++k)
      b.row({1e3 * sol->t[k], sol->q.at("z")[k], sol->qd.count("z") ? sol->qd.at("z")[k] : kNaN});
    f.data += b.str();
    for (double z : sol->q.at("z")) zmax = std::max(zmax, z);
    if (std::isfinite(sol->h_max_predicted)) zmax = std::max(zmax, sol->h_max_predicted);
    top +=
        std::string(top.empty() ? "" : ", \\\n     ") +
        "$NLP using 1:2 with points pt 6 ps 1.2 lw 1.5 lc rgb '#009E73' title 'body z (NLP knots)'";
    bottom +=
        std::string(bottom.empty() ? "" : ", \\\n     ") +
        "$NLP using 1:3 with points pt 6 ps 1.2 lw 1.5 lc rgb '#009E73' title 'body ż (NLP knots)'";
  }
  if (mujoco && mujoco->count("t") && mujoco->count("q.z") && mujoco->count("qd.z")) {
    // The independent replay (`jumpopt validate`), one more line on each plot.
    Block b("MJ");
    for (std::size_t k = 0; k < mujoco->at("t").size(); ++k)
      b.row({1e3 * mujoco->at("t")[k], mujoco->at("q.z")[k], mujoco->at("qd.z")[k]});
    f.data += b.str();
    top += std::string(top.empty() ? "" : ", \\\n     ") +
           "$MJ using 1:2 with lines lw 1.6 dt 2 lc rgb '#CC79A7' title 'body z (MuJoCo)'";
    bottom += std::string(bottom.empty() ? "" : ", \\\n     ") +
              "$MJ using 1:3 with lines lw 1.6 dt 2 lc rgb '#CC79A7' title 'body ż (MuJoCo)'";
  }
  const double t1 = sim ? col(*sim, "t")->back() : sol->t.back();
  const std::string heights =
      "set ylabel 'height [m]'\n" + fmt::format("set yrange [0:{}]\n", num(1.12 * zmax + 0.01));
  const std::string speeds = "set yrange [*:*]\nset ylabel 'vertical velocity [m/s]'\n";
  const bool both = detailAndWhole(phases);
  const auto [d0, d1] = both ? firstCyclesWindow(phases, kDetailCycles) : std::pair{0.0, t1};
  const std::string title = both ? detailTitle() : "";
  f.height = both ? 1040 : 700;
  // The keys above the panels, the band labels at the bottom of the heights (empty down to 0):
  // inside, they covered the curves and the predicted apex's label.
  const std::string key = "set key tmargin center horizontal maxcols 3";
  f.script = clearMarks() + "set xlabel 't [ms]'\n" + multiplotLayout(both ? 3 : 2, 1) +
             timePanel(phases, d0, d1, top, key, title, heights + marks, 0.05) +
             timePanel(phases, d0, d1, bottom, key, "", speeds);
  if (both) f.script += timePanel(phases, 0, t1, top, "", wholeRunTitle(phases), heights, 0.05);
  f.script += "unset multiplot\nunset title\nset xrange [*:*]\nset yrange [*:*]\n";
  f.caption = "Top: the body's (and centre of mass's) height, with the apex predicted at take-off "
              "(dashed) and the simulated apex (diamond). Below it: the body's vertical velocity. "
              "The bands "
              "are the phases (green: stance, blue: flight).";
  if (both)
    f.caption += fmt::format(" The first {} cycles, then the whole run's heights at the bottom.",
                             kDetailCycles);
  if (mujoco) f.caption += " Dashed pink: the plan replayed in MuJoCo (`jumpopt validate`).";
  if (sim && !sol)
    f.caption += " Eq. (11) assumes the body flies ballistically on its own; the legs it carries "
                 "make the real body apex lower. Eq. (10), the CoM's, is exact without friction.";
  f.axis_labels = {"t [ms]", "height [m]", "vertical velocity [m/s]"};
  return f;
}

Figure torque(const SimulationData* sim, const SolutionData* sol, const Model* model,
              const std::vector<PhaseInterval>& phases, std::vector<std::string>& notes) {
  Figure f;
  f.name = "torque";
  f.title = "Joint torque inside the motor limit (eq. 17)";
  const std::vector<std::string> actuators = sim ? sim->actuators : sol->actuators;
  const auto [t0, t1] = stanceWindow(sim, sol);
  const int n = static_cast<int>(actuators.size());
  f.height = 300 + 240 * std::max(0, n - 1) + 60;
  f.script = clearMarks() + (n > 1 ? multiplotLayout(n, 1) : std::string()) +
             fmt::format("set xrange [{}:{}]\n", 1e3 * t0, 1e3 * t1);
  for (int i = 0; i < n; ++i) {
    const std::string& a = actuators[i];
    const std::optional<Motor> motor = motorFor(model, sol, a);
    std::string plots;
    if (motor) {
      // The band the motor allows at the joint's speed (braking as the motor brakes) along the
      // simulated (else the NLP's) speeds.
      Block band("BAND" + std::to_string(i));
      if (sim) {
        const auto& t = *col(*sim, "t");
        const auto* qd = col(*sim, "qd." + a);
        for (std::size_t k = 0; qd && k < t.size(); ++k) {
          const TorqueRange range = motor->jointTorqueRangeAt((*qd)[k]);
          band.row({1e3 * t[k], range.lower, range.upper});
        }
      } else if (sol->qd.count(a)) {
        for (std::size_t k = 0; k < sol->t.size(); ++k) {
          const TorqueRange range = motor->jointTorqueRangeAt(sol->qd.at(a)[k]);
          band.row({1e3 * sol->t[k], range.lower, range.upper});
        }
      }
      f.data += band.str();
      plots += fmt::format(
          "$BAND{} using 1:2:3 with filledcurves fc rgb '#cfe3f3' fs transparent solid 0.7 "
          "title 'allowed by the motor', \\\n     "
          "$BAND{} using 1:3 with lines lw 1.2 lc rgb '#6baed6' notitle, $BAND{} "
          "using 1:2 with lines lw 1.2 lc rgb '#6baed6' notitle, \\\n     ",
          i, i, i);
      plots += fmt::format("{} with lines dt 2 lw 1.2 lc rgb '#555555' title 'peak γτ_max = {:.3g} "
                           "N m', {} with lines dt 2 lw 1.2 lc rgb '#555555' notitle, \\\n     ",
                           motor->jointTorqueLimit(), motor->jointTorqueLimit(),
                           -motor->jointTorqueLimit());
    } else {
      notes.push_back("torque: no motor data for '" + a +
                      "' (no robot file and no `motors` in "
                      "solution.json): the limit envelope is not drawn");
    }
    if (sim && col(*sim, "tau." + a)) {
      Block b("TAU" + std::to_string(i));
      const auto& t = *col(*sim, "t");
      const auto& tau = *col(*sim, "tau." + a);
      for (std::size_t k = 0; k < t.size(); ++k) b.row({1e3 * t[k], tau[k]});
      f.data += b.str();
      plots +=
          fmt::format("$TAU{} using 1:2 with lines lw 2.4 lc rgb '#D55E00' title {}, \\\n     ", i,
                      io::gnuplotString("τ " + a + " (simulation)"));
    }
    if (sol && sol->tau.count(a)) {
      Block b("NTAU" + std::to_string(i));
      for (std::size_t k = 0; k < sol->t.size(); ++k) b.row({1e3 * sol->t[k], sol->tau.at(a)[k]});
      f.data += b.str();
      plots += fmt::format("$NTAU{} using 1:2 with points pt 6 ps 1.2 lw 1.5 lc rgb '#000000' "
                           "title {}, \\\n     ",
                           i, io::gnuplotString("τ " + a + " (NLP knots)"));
    }
    plots.resize(plots.size() - 9);  // the last ", \\\n     "
    double peak = motor ? motor->jointTorqueLimit() : 0.0;
    f.script += phaseBands(phases, t0, t1) +
                fmt::format("set yrange [{}:{}]\n", peak > 0 ? -1.25 * peak : -1,
                            peak > 0 ? 1.6 * peak : 1) +
                "set xlabel 't [ms]'\nset ylabel " + io::gnuplotString("torque " + a + " [N m]") +
                "\nset key tmargin center horizontal maxcols 2\nplot " + plots +
                phaseBandKeys(phases, t0, t1) + "\n" + clearMarks();
    f.axis_labels.push_back("torque " + a + " [N m]");
  }
  if (n > 1) f.script += "unset multiplot\n";
  f.script += "set xrange [*:*]\nset yrange [*:*]\n";
  f.axis_labels.push_back("t [ms]");
  f.caption = "The joint torque against the largest torque the motor can give at the joint's "
              "speed, |τ| ≤ min(γτ_max, b(ω_max − γ|θ̇|)) with b = γτ_max/(ω_max − ω_c) (eq. 17, "
              "sign of b corrected): the band narrows once the joint turns faster than ω_c/γ.";
  return f;
}

Figure groundForces(const SimulationData* sim, const SolutionData* sol,
                    const std::vector<PhaseInterval>& phases, std::vector<std::string>& notes) {
  Figure f;
  f.name = "ground_forces";
  f.title = "Ground reaction forces and the friction cone";
  const auto [t0, t1] = stanceWindow(sim, sol);
  std::vector<std::string> feet = sim ? forceFeet(*sim) : std::vector<std::string>{};
  if (!sim && sol)
    for (const std::string& row : sol->constraint_rows)
      if (row.size() > 2 && row.compare(row.size() - 2, 2, ".x") == 0 &&
          row.rfind("body.", 0) != 0 && sol->force.count(row.substr(0, row.size() - 2) + ".z"))
        feet.push_back(row.substr(0, row.size() - 2));
  std::string plots;
  const std::optional<double> mu = sim ? sim->mu : std::nullopt;
  for (std::size_t i = 0; i < feet.size(); ++i) {
    const std::string& foot = feet[i];
    if (sim) {
      Block b("F" + std::to_string(i));
      const auto& t = *col(*sim, "t");
      const auto& fx = *col(*sim, foot + ".fx");
      const auto& fz = *col(*sim, foot + ".fz");
      for (std::size_t k = 0; k < t.size(); ++k)
        b.row({1e3 * t[k], fx[k], fz[k], mu ? *mu * fz[k] : kNaN});
      f.data += b.str();
      if (mu)
        plots += fmt::format("$F{} using 1:(-$4):4 with filledcurves fc rgb '#e8e8e8' fs solid 1.0 "
                             "title 'friction cone |f_x| ≤ μ f_z (μ = {:.3g})', \\\n     ",
                             i, *mu);
      plots += fmt::format("$F{} using 1:3 with lines lw 2.4 lc rgb '{}' title {}, \\\n     "
                           "$F{} using 1:2 with lines lw 2.4 dt 1 lc rgb '{}' title {}, \\\n     ",
                           i, colour(2 * i), io::gnuplotString(foot + " f_z (normal)"), i,
                           colour(2 * i + 1), io::gnuplotString(foot + " f_x (tangential)"));
    }
    if (sol && sol->force.count(foot + ".x") && sol->force.count(foot + ".z")) {
      Block b("NF" + std::to_string(i));
      for (std::size_t k = 0; k < sol->t.size(); ++k)
        b.row({1e3 * sol->t[k], sol->force.at(foot + ".x")[k], sol->force.at(foot + ".z")[k]});
      f.data += b.str();
      plots += fmt::format("$NF{} using 1:3 with points pt 6 ps 1.2 lw 1.5 lc rgb '{}' title {}, "
                           "\\\n     "
                           "$NF{} using 1:2 with points pt 4 ps 1.1 lw 1.5 lc rgb '{}' title {}, "
                           "\\\n     ",
                           i, colour(2 * i), io::gnuplotString(foot + " f_z (NLP knots)"), i,
                           colour(2 * i + 1), io::gnuplotString(foot + " f_x (NLP knots)"));
    }
  }
  if (plots.empty()) return {};
  plots.resize(plots.size() - 9);
  f.script = clearMarks() + phaseBands(phases, t0, t1) +
             fmt::format("set xrange [{}:{}]\n", 1e3 * t0, 1e3 * t1) +
             "set xlabel 't [ms]'\nset ylabel 'ground reaction force [N]'\nset key tmargin center "
             "horizontal maxcols 2\n"
             "plot " +
             plots + phaseBandKeys(phases, t0, t1) + "\nset xrange [*:*]\n";
  f.caption = "The ground's force on each stance foot, normal (f_z) and tangential (f_x).";
  if (mu) {
    f.caption += " The grey band is the friction cone |f_x| ≤ μ f_z.";
  } else {
    f.caption += " No friction coefficient μ is recorded in the simulation (the simulator's ground "
                 "has unlimited friction by default), so f_x and f_z are shown without the cone.";
    notes.push_back("ground_forces: the simulation records no ground friction coefficient μ; the "
                    "friction cone is not drawn");
  }
  f.axis_labels = {"t [ms]", "ground reaction force [N]"};
  return f;
}

Figure speedTorque(const SimulationData* sim, const SolutionData* sol, const Model* model) {
  Figure f;
  f.name = "speed_torque";
  f.title = "Speed-torque plane of the motor (eq. 17)";
  const std::vector<std::string> actuators = sim ? sim->actuators : sol->actuators;
  std::vector<std::string> panels;
  for (std::size_t i = 0; i < actuators.size(); ++i) {
    const std::string& a = actuators[i];
    const std::optional<Motor> motor = motorFor(model, sol, a);
    if (!motor) continue;
    // The NLP's set (eq. 17, or the motor's own with motor_envelope: robot) and, when the
    // simulated motor brakes beyond it, the motor's larger set underneath.
    const bool brakes_at_current_limit = motor->braking == MotorBraking::CurrentLimit;
    const bool planned_with_eq17 = !sol || !sol->robot_motor_envelope || !brakes_at_current_limit;
    std::string plots;
    if (planned_with_eq17 && brakes_at_current_limit) {
      Block outer("MPOLY" + std::to_string(i));
      for (const auto& [w, tau] : currentLimitBrakingPolygon(*motor)) outer.row({w, tau});
      f.data += outer.str();
      plots +=
          fmt::format("$MPOLY{} using 1:2 with filledcurves closed fc rgb '#e4e4e4' fs solid 1.0 "
                      "title 'braking to the current limit', \\\n     ",
                      i);
    }
    Block poly("POLY" + std::to_string(i));
    for (const auto& [w, tau] :
         planned_with_eq17 ? motorPolygon(*motor) : currentLimitBrakingPolygon(*motor))
      poly.row({w, tau});
    f.data += poly.str();
    plots += fmt::format("$POLY{} using 1:2 with filledcurves closed fc rgb '#cfe3f3' fs solid 1.0 "
                         "title '{}', \\\n     "
                         "$POLY{} using 1:2 with lines lw 1.5 lc rgb '#3182bd' notitle",
                         i,
                         planned_with_eq17 ? "feasible set, eq. (17)"
                                           : "feasible set, motor_envelope: robot",
                         i);
    const double t_end = sim && std::isfinite(sim->take_off_time) ? sim->take_off_time : kNaN;
    if (sim && col(*sim, "qd." + a) && col(*sim, "tau." + a)) {
      Block b("TRJ" + std::to_string(i));
      const auto& t = *col(*sim, "t");
      const auto& w = *col(*sim, "qd." + a);
      const auto& tau = *col(*sim, "tau." + a);
      // The first stance phase only: its samples carry its phase index (the sample at the
      // take-off instant that starts the flight, with the motor off, is not part of it).
      const std::vector<double>* phase = col(*sim, "phase");
      int stance_index = 0;
      for (std::size_t p = 0; p < sim->phases.size(); ++p)
        if (sim->phases[p].kind == "stance") {
          stance_index = static_cast<int>(p);
          break;
        }
      std::size_t last = 0;
      for (std::size_t k = 0; k < t.size(); ++k) {
        if (phase && static_cast<int>((*phase)[k]) != stance_index) {
          if (k > last && last > 0) break;
          continue;
        }
        if (!phase && std::isfinite(t_end) && t[k] > t_end + 1e-12) break;
        b.row({w[k], tau[k], 1e3 * t[k]});
        last = k;
      }
      f.data += b.str();
      Block ends("ENDS" + std::to_string(i));
      ends.row({w.front(), tau.front()});
      ends.row({w[last], tau[last]});
      f.data += ends.str();
      plots += fmt::format(", \\\n     $TRJ{} using 1:2 with lines lw 2.6 lc rgb '#D55E00' title "
                           "'stance trajectory (simulation)', \\\n     "
                           "$ENDS{} every ::0::0 using 1:2 with points pt 7 ps 1.4 lc rgb "
                           "'#000000' title 'start', \\\n     "
                           "$ENDS{} every ::1::1 using 1:2 with points pt 5 ps 1.4 lc rgb "
                           "'#000000' title 'take-off'",
                           i, i, i);
    }
    if (sol && sol->qd.count(a) && sol->tau.count(a)) {
      Block b("NTRJ" + std::to_string(i));
      for (std::size_t k = 0; k < sol->t.size(); ++k) b.row({sol->qd.at(a)[k], sol->tau.at(a)[k]});
      f.data += b.str();
      plots += fmt::format(", \\\n     $NTRJ{} using 1:2 with points pt 6 ps 1.2 lw 1.5 lc rgb "
                           "'#000000' title 'NLP knots'",
                           i);
    }
    const double wmax = motor->jointSpeedLimit();
    const double tmax = motor->jointTorqueLimit();
    panels.push_back(fmt::format("set xrange [{}:{}]\nset yrange [{}:{}]\n", -1.15 * wmax,
                                 1.15 * wmax, -1.3 * tmax, 1.75 * tmax) +
                     "set xlabel " + io::gnuplotString("joint speed θ̇ " + a + " [rad/s]") +
                     "\nset ylabel " + io::gnuplotString("joint torque τ " + a + " [N m]") +
                     "\nset key tmargin center horizontal maxcols 2\n" +
                     "set xzeroaxis lt -1 lw 0.8\nset yzeroaxis lt -1 lw 0.8\nplot " + plots +
                     "\n");
    f.axis_labels.push_back("joint speed θ̇ " + a + " [rad/s]");
    f.axis_labels.push_back("joint torque τ " + a + " [N m]");
  }
  if (panels.empty()) return {};
  const int n = static_cast<int>(panels.size());
  f.height = 480 + 300 * (n - 1);
  f.script = clearMarks() + (n > 1 ? multiplotLayout(n, 1) : std::string());
  for (const std::string& p : panels) f.script += p;
  if (n > 1) f.script += "unset multiplot\n";
  f.script += "set xrange [*:*]\nset yrange [*:*]\nunset xzeroaxis\nunset yzeroaxis\n";
  f.caption = "Joint speed against joint torque through the stance, over the hexagon of eq. (17): "
              "full torque γτ_max up to the corner speed ω_c/γ, then falling linearly to zero at "
              "the no-load speed ω_max/γ, mirrored into the braking quadrants. A motor that brakes "
              "up to its current limit (the robot file's default) has the lighter set around it.";
  return f;
}

}  // namespace jumpopt::report::figure_detail

namespace jumpopt::report {

std::vector<std::pair<double, double>> motorPolygon(const Motor& m) {
  const double wc = m.omega_c / m.gear_ratio;
  const double wmax = m.jointSpeedLimit();
  const double peak = m.jointTorqueLimit();
  return {{-wmax, 0}, {-wc, peak}, {wc, peak}, {wmax, 0}, {wc, -peak}, {-wc, -peak}, {-wmax, 0}};
}

std::vector<std::pair<double, double>> currentLimitBrakingPolygon(const Motor& m) {
  const double wc = m.omega_c / m.gear_ratio;
  const double wmax = m.jointSpeedLimit();
  const double peak = m.jointTorqueLimit();
  return {{-wmax, 0},    {-wmax, peak}, {wc, peak}, {wmax, 0},
          {wmax, -peak}, {-wc, -peak},  {-wmax, 0}};
}

}  // namespace jumpopt::report
