#include "jumpopt/report/figures.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include <fmt/format.h>

#include "jumpopt/report/drawing.hpp"

namespace jumpopt::report {

namespace {

constexpr double kRad2Deg = 180.0 / 3.14159265358979323846;
// Okabe-Ito: distinguishable with colour-vision deficiencies and in greyscale print.
const char* const kColours[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9"};
const char* colour(std::size_t i) { return kColours[i % 6]; }

std::string num(double v) { return std::isfinite(v) ? fmt::format("{:.7g}", v) : std::string("?"); }

/// Gnuplot string literal (single quotes; a quote is doubled).
std::string quote(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

/// A datablock of rows; an empty row is a blank line (a break in a line plot).
class Block {
 public:
  explicit Block(std::string name) : name_(std::move(name)) {}
  void row(std::initializer_list<double> values) {
    bool first = true;
    for (double v : values) {
      if (!first) text_ += ' ';
      text_ += num(v);
      first = false;
    }
    text_ += '\n';
  }
  void row(const std::vector<double>& values) {
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (i) text_ += ' ';
      text_ += num(values[i]);
    }
    text_ += '\n';
  }
  void gap() { text_ += '\n'; }
  std::string str() const { return "$" + name_ + " << EOD\n" + text_ + "EOD\n"; }

 private:
  std::string name_;
  std::string text_;
};

const std::vector<double>* col(const SimulationData& sim, const std::string& name) {
  return sim.column(name);
}

double interpolate(const std::vector<double>& t, const std::vector<double>& y, double at) {
  if (t.empty()) return kNaN;
  if (at <= t.front()) return y.front();
  if (at >= t.back()) return y.back();
  const auto it = std::upper_bound(t.begin(), t.end(), at);
  const std::size_t i = static_cast<std::size_t>(it - t.begin());
  const double w = (t[i] - t[i - 1]) > 0 ? (at - t[i - 1]) / (t[i] - t[i - 1]) : 1.0;
  return y[i - 1] + w * (y[i] - y[i - 1]);
}

std::vector<double> postureAt(const SimulationData& sim, double at) {
  std::vector<double> q;
  const std::vector<double>& t = *col(sim, "t");
  for (const std::string& c : sim.coordinates) q.push_back(interpolate(t, *col(sim, "q." + c), at));
  return q;
}

/// Time range of the stance-focused plots: the first stance and a little of the flight for a
/// single jump; the first cycle (to the first touch-down after a flight, and a little more) when
/// there are several stances, since 50 cycles on one time axis show nothing; the whole run when
/// there is no take-off.
std::pair<double, double> stanceWindow(const SimulationData* sim, const SolutionData* sol) {
  double end = kNaN, start = 0.0;
  if (sim && sim->samples()) {
    const std::vector<double>& t = *col(*sim, "t");
    start = t.front();
    end = t.back();
    if (sim->stancePhaseCount() <= 1 && std::isfinite(sim->take_off_time))
      end = std::min(end, sim->take_off_time + 0.25 * (sim->take_off_time - start));
    if (sim->stancePhaseCount() > 1) {
      for (const SimulationEvent& e : sim->events)
        if (e.kind == "touch-down") {
          end = std::min(end, e.time + 0.15 * (e.time - start));
          break;
        }
    }
  }
  if (sol && !sol->t.empty()) {
    start = std::min(start, sol->t.front());
    if (!std::isfinite(end) || end < sol->t.back()) end = sol->t.back() * 1.05;
  }
  return {start, end};
}

std::string takeOffMarks(const SimulationData* sim, double t0, double t1) {
  if (!sim) return {};
  std::string out;
  int i = 0;
  for (const SimulationEvent& e : sim->events) {
    if (e.kind != "take-off" && e.kind != "touch-down") continue;
    const double ms = 1e3 * e.time;
    if (!(e.time >= t0 && e.time <= t1)) continue;
    out += fmt::format(
        "set arrow {} from {}, graph 0 to {}, graph 1 nohead dt 2 lw 1.2 lc rgb '#777777' back\n",
        100 + i, ms, ms);
    out += fmt::format("set label {} {} at {}, graph 0.97 right rotate by 90 offset -0.7,0 tc rgb "
                       "'#555555' font ',12' front\n",
                       100 + i, quote(e.kind), ms);
    ++i;
  }
  return out;
}

std::string clearMarks() { return "unset arrow\nunset label\n"; }

const Motor* actuatorMotor(const Model* model, const std::string& actuator) {
  if (!model) return nullptr;
  for (const auto& joint : model->joints)
    if (joint.name == actuator && joint.motor) return &*joint.motor;
  return nullptr;
}

/// The joint-side motor of an actuator: the robot file's, else the solution's limits.
std::optional<Motor> motorFor(const Model* model, const SolutionData* sol,
                              const std::string& name) {
  if (const Motor* m = actuatorMotor(model, name)) return *m;
  if (sol) {
    auto it = sol->motors.find(name);
    if (it != sol->motors.end()) {
      Motor m;
      m.gear_ratio = 1.0;
      m.tau_max = it->second.tau_peak;
      m.omega_c = it->second.omega_c;
      m.omega_max = it->second.omega_max;
      m.braking = it->second.braking;
      return m;
    }
  }
  return std::nullopt;
}

std::vector<std::string> angleCoordinates(const std::vector<std::string>& coordinates) {
  std::vector<std::string> out;
  for (const std::string& c : coordinates)
    if (c != "x" && c != "z") out.push_back(c);
  return out;
}

/// Feet with force columns in the history ("foot.fx").
std::vector<std::string> forceFeet(const SimulationData& sim) {
  std::vector<std::string> feet;
  for (const auto& [name, values] : sim.history) {
    if (name.rfind("guide.", 0) == 0) continue;
    if (name.size() > 3 && name.compare(name.size() - 3, 3, ".fx") == 0)
      feet.push_back(name.substr(0, name.size() - 3));
  }
  return feet;
}

std::string multiplotLayout(int rows, int cols) {
  return fmt::format("set multiplot layout {},{}\n", rows, cols);
}

// --- the figures --------------------------------------------------------------------------

Figure snapshots(const SimulationData& sim, const Model& model) {
  Figure f;
  f.name = "snapshots";
  f.title = "Stance-phase snapshots";
  const std::vector<double>& t = *col(sim, "t");
  double t0 = t.front(), t1 = t.back();
  for (const SimulationPhase& phase : sim.phases)
    if (phase.kind == "stance") {
      t0 = phase.start_time;
      t1 = phase.end_time;
      break;
    }
  const int instants = 7;
  const RobotTopology top = robotTopology(model);
  Block legs("LEGS"), joints("JOINTS"), bodies("BODY"), path("PATH"), com("COM");
  for (int i = 0; i < instants; ++i) {
    const double at = t0 + (t1 - t0) * i / (instants - 1);
    const std::vector<Point2> pose = robotPose(model, postureAt(sim, at));
    for (const auto& [a, b] : top.segments) {
      legs.row({pose[a].x, pose[a].z, 1e3 * at});
      legs.row({pose[b].x, pose[b].z, 1e3 * at});
      legs.gap();
    }
    for (int j = 0; j < static_cast<int>(model.joints.size()); ++j)
      joints.row({pose[1 + 2 * j].x, pose[1 + 2 * j].z, 1e3 * at});
    bodies.row({pose[top.body].x, pose[top.body].z, 1e3 * at});
  }
  double xmin = 1e9, xmax = -1e9, zmax = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] < t0 || t[k] > t1) continue;
    std::vector<double> q;
    for (const std::string& c : sim.coordinates) q.push_back((*col(sim, "q." + c))[k]);
    const std::vector<Point2> pose = robotPose(model, q);
    path.row({pose[top.body].x, pose[top.body].z});
    com.row({pose[top.com].x, pose[top.com].z});
    for (const Point2& p : pose) {
      xmin = std::min(xmin, p.x);
      xmax = std::max(xmax, p.x);
      zmax = std::max(zmax, p.z);
    }
  }
  const double pad = 0.08 * std::max(xmax - xmin, zmax);
  f.data = legs.str() + joints.str() + bodies.str() + path.str() + com.str();
  std::string guides;
  int g = 1;
  for (const auto& [vertical, value] : guideLines(model, postureAt(sim, t0))) {
    if (vertical)
      guides += fmt::format(
          "set arrow {} from {}, graph 0 to {}, graph 1 nohead dt 3 lc rgb '#aaaaaa' back\n", g++,
          value, value);
    else
      guides += fmt::format("set arrow {} from graph 0, first {} to graph 1, first {} nohead dt 3 "
                            "lc rgb '#aaaaaa' back\n",
                            g++, value, value);
  }
  f.script = clearMarks() + guides +
             fmt::format("set xrange [{}:{}]\nset yrange [{}:{}]\n", xmin - pad, xmax + pad, -pad,
                         zmax + pad) +
             "set size ratio -1\n"
             "set xlabel 'x [m]'\nset ylabel 'z [m]'\n"
             "set cblabel 't [ms]'\nset palette defined (0 '#9ecae1', 1 '#3182bd', 2 '#08306b')\n"
             "set object 1 rect from graph 0, first " +
             num(-pad) +
             " to graph 1, first 0 fc rgb '#d9d0c1' fs solid 1.0 noborder back\n"
             "set key tmargin center horizontal\n"
             "plot $LEGS using 1:2:3 with lines lw 3 lc palette title 'leg (colour: time)', \\\n"
             "     $JOINTS using 1:2:3 with points pt 7 ps 0.7 lc palette notitle, \\\n"
             "     $BODY using 1:2:3 with points pt 5 ps 1.3 lc palette notitle, \\\n"
             "     $PATH using 1:2 with lines lw 2 dt 2 lc rgb '#000000' title 'body path', \\\n"
             "     $COM using 1:2 with lines lw 2 dt 3 lc rgb '#D55E00' title 'CoM path'\n"
             "unset object 1\nunset size\n";
  f.caption = fmt::format("The robot at {} instants from {:.1f} ms to the take-off at {:.1f} ms "
                          "(colour: time), with the body and centre-of-mass paths; the grey dotted "
                          "lines are the guides, the band is the ground.",
                          instants, 1e3 * t0, 1e3 * t1);
  f.axis_labels = {"x [m]", "z [m]", "t [ms]"};
  f.width = 720;
  f.height = 560;
  return f;
}

Figure jointAngles(const SimulationData* sim, const SolutionData* sol) {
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
                           quote(coords[i] + (sol ? " (simulation)" : "")));
    }
    if (sol && sol->q.count(coords[i])) {
      Block b("NLP" + std::to_string(i));
      const auto& q = sol->q.at(coords[i]);
      for (std::size_t k = 0; k < sol->t.size(); ++k) b.row({1e3 * sol->t[k], kRad2Deg * q[k]});
      f.data += b.str();
      plots += fmt::format("{}$NLP{} using 1:2 with points pt 6 ps 1.2 lw 1.5 lc rgb '{}' title {}",
                           plots.empty() ? "" : ", \\\n     ", i, colour(i),
                           quote(coords[i] + " (NLP knots)"));
    }
  }
  if (plots.empty()) return Figure{};  // no joint coordinate: buildFigures notes it
  const double t1 = sim ? col(*sim, "t")->back() : sol->t.back();
  f.script =
      clearMarks() + takeOffMarks(sim, 0, t1) + fmt::format("set xrange [0:{}]\n", 1e3 * t1) +
      "set xlabel 't [ms]'\nset ylabel 'joint angle [deg]'\nset key tmargin center horizontal\n"
      "plot " +
      plots + "\nset xrange [*:*]\n";
  f.caption = std::string("Joint angles against time") +
              (sim && sol ? ": the open-loop simulation of the optimized torques (lines) and the "
                            "NLP's knots (markers)."
                          : ".") +
              " Dashed lines mark take-off and touch-down.";
  f.axis_labels = {"t [ms]", "joint angle [deg]"};
  return f;
}

Figure bodyHeight(const SimulationData* sim, const SolutionData* sol, const Model* model,
                  const MujocoTrajectory* mujoco) {
  Figure f;
  f.name = "body_height";
  f.title = "Body height and velocity: predicted against simulated";
  f.height = 640;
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
          label, quote(text), h, rgb);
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
            quote(fmt::format("simulated apex {:.3f} m", phase.body_apex_height)));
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
  f.script = clearMarks() + multiplotLayout(2, 1) + marks + takeOffMarks(sim, 0, t1) +
             fmt::format("set xrange [0:{}]\n", 1e3 * t1) +
             "set xlabel 't [ms]'\nset ylabel 'height [m]'\nset key bottom right\n" +
             fmt::format("set yrange [0:{}]\n", 1.12 * zmax + 0.01) + "plot " + top + "\n" +
             clearMarks() + takeOffMarks(sim, 0, t1) +
             "set yrange [*:*]\nset ylabel 'vertical velocity [m/s]'\nset key top right\n"
             "plot " +
             bottom + "\nunset multiplot\nset xrange [*:*]\n";
  f.caption = "Top: the body's (and centre of mass's) height, with the apex predicted at take-off "
              "(dashed) and the simulated apex (diamond). Bottom: the body's vertical velocity.";
  if (mujoco) f.caption += " Dashed pink: the plan replayed in MuJoCo (`jumpopt validate`).";
  if (sim && !sol)
    f.caption += " Eq. (11) assumes the body flies ballistically on its own; the legs it carries "
                 "make the real body apex lower. Eq. (10), the CoM's, is exact without friction.";
  f.axis_labels = {"t [ms]", "height [m]", "vertical velocity [m/s]"};
  return f;
}

Figure torque(const SimulationData* sim, const SolutionData* sol, const Model* model,
              std::vector<std::string>& notes) {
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
      plots += fmt::format("$BAND{} using 1:2:3 with filledcurves fc rgb '#cfe3f3' fs solid 1.0 "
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
      plots += fmt::format("$TAU{} using 1:2 with lines lw 2.4 lc rgb '#D55E00' title 'τ {} "
                           "(simulation)', \\\n     ",
                           i, a);
    }
    if (sol && sol->tau.count(a)) {
      Block b("NTAU" + std::to_string(i));
      for (std::size_t k = 0; k < sol->t.size(); ++k) b.row({1e3 * sol->t[k], sol->tau.at(a)[k]});
      f.data += b.str();
      plots += fmt::format("$NTAU{} using 1:2 with points pt 6 ps 1.2 lw 1.5 lc rgb '#000000' "
                           "title 'τ {} (NLP knots)', \\\n     ",
                           i, a);
    }
    plots.resize(plots.size() - 9);  // the last ", \\\n     "
    double peak = motor ? motor->jointTorqueLimit() : 0.0;
    f.script += takeOffMarks(sim, t0, t1) +
                fmt::format("set yrange [{}:{}]\n", peak > 0 ? -1.25 * peak : -1,
                            peak > 0 ? 1.6 * peak : 1) +
                "set xlabel 't [ms]'\nset ylabel " + quote("torque " + a + " [N m]") +
                "\nset key tmargin center horizontal maxcols 2\nplot " + plots + "\n" +
                clearMarks();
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
                    std::vector<std::string>& notes) {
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
      plots += fmt::format(
          "$F{} using 1:3 with lines lw 2.4 lc rgb '{}' title '{} f_z (normal)', \\\n     "
          "$F{} using 1:2 with lines lw 2.4 dt 1 lc rgb '{}' title '{} f_x (tangential)', \\\n    "
          " ",
          i, colour(2 * i), foot, i, colour(2 * i + 1), foot);
    }
    if (sol && sol->force.count(foot + ".x") && sol->force.count(foot + ".z")) {
      Block b("NF" + std::to_string(i));
      for (std::size_t k = 0; k < sol->t.size(); ++k)
        b.row({1e3 * sol->t[k], sol->force.at(foot + ".x")[k], sol->force.at(foot + ".z")[k]});
      f.data += b.str();
      plots += fmt::format("$NF{} using 1:3 with points pt 6 ps 1.2 lw 1.5 lc rgb '{}' title '{} "
                           "f_z (NLP knots)', \\\n     "
                           "$NF{} using 1:2 with points pt 4 ps 1.1 lw 1.5 lc rgb '{}' title '{} "
                           "f_x (NLP knots)', \\\n     ",
                           i, colour(2 * i), foot, i, colour(2 * i + 1), foot);
    }
  }
  if (plots.empty()) return {};
  plots.resize(plots.size() - 9);
  f.script = clearMarks() + takeOffMarks(sim, t0, t1) +
             fmt::format("set xrange [{}:{}]\n", 1e3 * t0, 1e3 * t1) +
             "set xlabel 't [ms]'\nset ylabel 'ground reaction force [N]'\nset key tmargin center "
             "horizontal maxcols 2\n"
             "plot " +
             plots + "\nset xrange [*:*]\n";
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
                     "set xlabel " + quote("joint speed θ̇ " + a + " [rad/s]") + "\nset ylabel " +
                     quote("joint torque τ " + a + " [N m]") +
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

Figure searchHeatmap(const SearchData& search) {
  Figure f;
  f.name = "search_heatmap";
  f.title = "Global search: h_max over the start posture (Fig. 7)";
  f.height = 520;
  std::set<double> ps, zs;
  for (const SearchPoint& p : search.points) {
    ps.insert(p.p);
    zs.insert(p.z1);
  }
  const bool image = ps.size() >= 2 && zs.size() >= 2;
  Block grid("GRID");
  double last_p = kNaN;
  for (const SearchPoint& p : search.points) {
    if (std::isfinite(last_p) && p.p != last_p) grid.gap();
    last_p = p.p;
    grid.row({100 * p.p, 100 * p.z1, p.feasible ? search.height(p) : kNaN});
  }
  Block opt("OPT");
  opt.row({100 * search.refined.p, 100 * search.refined.z1});
  Block best("BEST");
  best.row({100 * search.best.p, 100 * search.best.z1});
  f.data = grid.str() + opt.str() + best.str();
  const std::string metric = search.metric == "body" ? "body, eq. (11)" : "CoM, eq. (10)";
  const double h = search.height(search.refined);
  f.script = clearMarks() +
             "set xlabel 'foot position p [cm]'\nset ylabel 'initial body height z[1] [cm]'\n"
             "set cblabel " +
             quote("h_max [m] (" + metric + ")") +
             "\n"
             "set palette defined (0 '#440154', 1 '#3b528b', 2 '#21918c', 3 '#5ec962', 4 "
             "'#fde725')\nset key tmargin center horizontal\nunset grid\n"
             "set object 1 rect from graph 0, graph 0 to graph 1, graph 1 fc rgb '#bbbbbb' fs "
             "solid 1.0 behind\n" +
             (image ? "set autoscale xfix\nset autoscale yfix\n" : "") + "plot $GRID using 1:2:3 " +
             (image ? "with image notitle" : "with points pt 5 ps 2 lc palette notitle") +
             ", \\\n"
             "     $BEST using 1:2 with points pt 6 ps 2.4 lw 4 lc rgb '#000000' title 'best grid "
             "point', \\\n"
             "     $BEST using 1:2 with points pt 6 ps 2.4 lw 1.5 lc rgb '#ffffff' notitle, \\\n"
             "     $OPT using 1:2 with points pt 3 ps 2.6 lw 2.5 lc rgb '#ff2020' title " +
             quote(fmt::format("refined optimum: {:.3f} m", h)) +
             "\n"
             "unset object 1\nset autoscale x\nset autoscale y\nset grid\n";
  f.caption =
      fmt::format("The height h_max ({}) of the maximum-torque jump from every start posture "
                  "of the grid ({} points, {} feasible; grey: infeasible), and its refined "
                  "optimum h_max = {:.4f} m at p = {:.2f} cm, z[1] = {:.2f} cm, T = {:.1f} ms.",
                  metric, search.points.size(), search.feasible, h, 100 * search.refined.p,
                  100 * search.refined.z1, 1e3 * search.refined.take_off_time);
  f.axis_labels = {"foot position p [cm]", "initial body height z[1] [cm]"};
  return f;
}

std::string parameterLabel(const std::string& name) {
  if (name.find("height") != std::string::npos) return name + " [m]";
  if (name == "T" || name.find("time") != std::string::npos ||
      name.find("duration") != std::string::npos)
    return name + " [s]";
  return name;
}

Figure sweepFigure(const SweepData& sweep) {
  Figure f;
  f.name = "sweep";
  f.title = "Sweep: energy and efficiency (Fig. 8)";
  f.height = 640;
  Block ok("OK"), bad_e("BADE"), bad_eta("BADETA"), best("MIN");
  double emin = 1e300, etamin = 1e300;
  for (const auto& r : sweep.rows)
    if (r.solved()) {
      if (std::isfinite(r.energy)) emin = std::min(emin, r.energy);
      if (std::isfinite(r.eta)) etamin = std::min(etamin, r.eta);
    }
  if (emin > 1e299) emin = 0;
  if (etamin > 1e299) etamin = 0;
  const files::SweepRow* min_row = nullptr;
  int failed = 0;
  for (const auto& r : sweep.rows) {
    if (r.solved()) {
      ok.row({r.value, r.energy, r.eta});
      if (std::isfinite(r.eta) && (!min_row || r.eta < min_row->eta)) min_row = &r;
    } else {
      ++failed;
      // A failed point is shown where its values are, or on the lowest solved value if it has none.
      bad_e.row({r.value, std::isfinite(r.energy) ? r.energy : emin});
      bad_eta.row({r.value, std::isfinite(r.eta) ? r.eta : etamin});
    }
  }
  if (!failed) {
    bad_e.row({kNaN, kNaN});
    bad_eta.row({kNaN, kNaN});
  }
  if (min_row)
    best.row({min_row->value, min_row->energy, min_row->eta});
  else
    best.row({kNaN, kNaN, kNaN});
  f.data = ok.str() + bad_e.str() + bad_eta.str() + best.str();
  const std::string x = parameterLabel(sweep.parameter);
  const std::string failed_plot =
      failed ? fmt::format(", \\\n     $BADE using 1:2 with points pt 2 ps 1.8 lw 2.5 lc rgb "
                           "'#d62728' title 'not solved ({})'",
                           failed)
             : "";
  const std::string failed_eta = failed ? ", \\\n     $BADETA using 1:2 with points pt 2 ps 1.8 lw "
                                          "2.5 lc rgb '#d62728' title 'not solved'"
                                        : "";
  const std::string min_title = min_row ? fmt::format("min η = {:.4g} at {} = {:.4g}", min_row->eta,
                                                      sweep.parameter, min_row->value)
                                        : "min η";
  f.script =
      clearMarks() + multiplotLayout(2, 1) + "set xlabel " + quote(x) + "\n" +
      "set ylabel 'motor energy [J]'\nset key tmargin center horizontal\n"
      "plot $OK using 1:2 with linespoints pt 7 ps 1.0 lw 2.2 lc rgb '#0072B2' title 'energy "
      "(solved)'" +
      failed_plot +
      ", \\\n     $MIN using 1:2 with points pt 6 ps 3 lw 2.5 lc rgb '#000000' title 'at min η'\n"
      "set ylabel 'η [-]'\nset key tmargin center horizontal\n"
      "plot $OK using 1:3 with linespoints pt 7 ps 1.0 lw 2.2 lc rgb '#009E73' title 'η (solved)'" +
      failed_eta +
      ", \\\n     $MIN using 1:3 with points pt 6 ps 3 lw 2.5 lc rgb '#000000' title " +
      quote(min_title) + "\nunset multiplot\n";
  f.caption =
      fmt::format("The motor energy and the efficiency η of each optimized jump against {}; "
                  "the circle marks the minimum η{}.",
                  sweep.parameter,
                  failed ? fmt::format(", the red crosses the {} values that were not "
                                       "solved (drawn on the lowest solved value where "
                                       "they have none)",
                                       failed)
                         : std::string());
  f.axis_labels = {x, "motor energy [J]", "η [-]"};
  return f;
}

Figure gaitPaths(const SimulationData& sim, const Model* model) {
  Figure f;
  f.name = "gait_paths";
  f.title = "Multi-jump gait: body, CoM and foot paths (Fig. 11a)";
  const auto& t = *col(sim, "t");
  Block b("PATHS");
  const RobotTopology top = model ? robotTopology(*model) : RobotTopology{};
  double xmin = 1e9, xmax = -1e9, zmax = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    std::vector<double> row = {(*col(sim, "q.x"))[k], (*col(sim, "q.z"))[k]};
    if (model) {
      std::vector<double> q;
      for (const std::string& c : sim.coordinates) q.push_back((*col(sim, "q." + c))[k]);
      const std::vector<Point2> pose = robotPose(*model, q);
      row.push_back(pose[top.com].x);
      row.push_back(pose[top.com].z);
      for (int foot : top.feet) {
        row.push_back(pose[foot].x);
        row.push_back(pose[foot].z);
      }
    }
    for (std::size_t c = 0; c + 1 < row.size(); c += 2) {
      xmin = std::min(xmin, row[c]);
      xmax = std::max(xmax, row[c]);
      zmax = std::max(zmax, row[c + 1]);
    }
    b.row(row);
  }
  f.data = b.str();
  std::string plots = "$PATHS using 1:2 with lines lw 2.4 lc rgb '#0072B2' title 'body'";
  if (model) {
    plots += ", \\\n     $PATHS using 3:4 with lines lw 2 dt 4 lc rgb '#D55E00' title 'CoM'";
    for (std::size_t i = 0; i < top.feet.size(); ++i)
      plots += fmt::format(", \\\n     $PATHS using {}:{} with lines lw 1.8 lc rgb '{}' title {}",
                           5 + 2 * i, 6 + 2 * i, colour(2 + i),
                           quote(model->feet[i].name == "foot" ? std::string("foot")
                                                               : "foot " + model->feet[i].name));
  }
  const double pad = 0.05 * std::max(xmax - xmin, zmax) + 0.02;
  f.script = clearMarks() +
             fmt::format("set xrange [{}:{}]\nset yrange [{}:{}]\n", xmin - pad, xmax + pad, -pad,
                         zmax + pad) +
             "set object 1 rect from graph 0, first " + num(-pad) +
             " to graph 1, first 0 fc rgb '#d9d0c1' fs solid 1.0 noborder back\n"
             "set xlabel 'x [m]'\nset ylabel 'z [m]'\nset key top right\nplot " +
             plots + "\nunset object 1\nset xrange [*:*]\nset yrange [*:*]\n";
  f.caption = fmt::format("The paths of the body point{} over the {} stance phases of the run.",
                          model ? ", the centre of mass and the feet"
                                : " (no robot file: CoM and feet not drawn)",
                          sim.stancePhaseCount());
  f.axis_labels = {"x [m]", "z [m]"};
  return f;
}

}  // namespace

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

std::vector<Figure> buildFigures(const ResultFolder& folder, const Model* model,
                                 std::vector<std::string>& notes) {
  std::vector<Figure> figures;
  const SimulationData* sim =
      folder.simulation && folder.simulation->samples() ? &*folder.simulation : nullptr;
  if (folder.simulation && !sim)
    notes.push_back("simulation.json has no history samples: no time histories");
  const SolutionData* sol =
      folder.solution && !folder.solution->t.empty() ? &*folder.solution : nullptr;
  auto add = [&](Figure f) {
    if (!f.name.empty()) figures.push_back(std::move(f));
  };
  if (sim && model)
    add(snapshots(*sim, *model));
  else if (sim)
    notes.push_back("snapshots: no robot file (robot.yaml) in the folder: the robot is not drawn");
  if (sim || sol) {
    if (Figure joints = jointAngles(sim, sol); !joints.name.empty())
      add(std::move(joints));
    else
      notes.push_back("joint_angles: the files name no joint coordinate with samples");
    if ((sim && col(*sim, "q.z")) || (sol && sol->q.count("z")))
      add(bodyHeight(sim, sol, model, folder.mujoco ? &*folder.mujoco : nullptr));
    add(torque(sim, sol, model, notes));
    add(groundForces(sim, sol, notes));
    add(speedTorque(sim, sol, model));
  }
  if (sim &&
      (sim->stancePhaseCount() >= 2 || (sim->stancePhaseCount() == 1 && sim->phases.size() >= 3)))
    add(gaitPaths(*sim, model));
  if (folder.search) add(searchHeatmap(*folder.search));
  if (folder.sweep) add(sweepFigure(*folder.sweep));
  return figures;
}

}  // namespace jumpopt::report
