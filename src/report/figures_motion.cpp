// The robot and its paths in the x-z plane: the stance snapshots and a gait's paths.

#include <algorithm>
#include <cstddef>

#include <fmt/format.h>

#include "figure_helpers.hpp"
#include "jumpopt/report/drawing.hpp"

namespace jumpopt::report::figure_detail {

namespace {

/// The vertical range of an x-z figure: the robot's highest point and the ground's, with a
/// margin; the ground's lowest point within [x0, x1] at the bottom.
std::pair<double, double> heightRange(const GroundProfile& ground, double x0, double x1,
                                      double zmax, double pad) {
  const auto [lo, hi] = ground.heightRange(x0, x1);
  double top = std::max(zmax, hi);
  for (const KeepOutBox& k : ground.keep_out)
    if (k.x1 > x0 && k.x0 < x1) top = std::max(top, k.z1);
  return {std::min(lo, 0.0) - pad, top + pad};
}

}  // namespace

Figure snapshots(const SimulationData& sim, const Model& model, const GroundProfile& ground) {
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
  const auto [zlo, zhi] = heightRange(ground, xmin - pad, xmax + pad, zmax, pad);
  f.script =
      clearMarks() + guides +
      fmt::format("set xrange [{}:{}]\nset yrange [{}:{}]\n", xmin - pad, xmax + pad, zlo, zhi) +
      "set size ratio -1\n"
      "set xlabel 'x [m]'\nset ylabel 'z [m]'\n"
      "set cblabel 't [ms]'\nset palette defined (0 '#9ecae1', 1 '#3182bd', 2 '#08306b')\n" +
      groundObjects(ground, xmin - pad, xmax + pad, zlo) +
      "set key tmargin center horizontal\n"
      "plot $LEGS using 1:2:3 with lines lw 3 lc palette title 'leg (colour: time)', \\\n"
      "     $JOINTS using 1:2:3 with points pt 7 ps 0.7 lc palette notitle, \\\n"
      "     $BODY using 1:2:3 with points pt 5 ps 1.3 lc palette notitle, \\\n"
      "     $PATH using 1:2 with lines lw 2 dt 2 lc rgb '#000000' title 'body path', \\\n"
      "     $COM using 1:2 with lines lw 2 dt 3 lc rgb '#D55E00' title 'CoM path'\n"
      "unset object\nunset size\n";
  f.caption =
      fmt::format("The robot at {} instants from {:.1f} ms to the take-off at {:.1f} ms "
                  "(colour: time), with the body and centre-of-mass paths; the grey dotted "
                  "lines are the guides, the brown area the ground (hatched red: keep-out boxes).",
                  instants, 1e3 * t0, 1e3 * t1);
  f.axis_labels = {"x [m]", "z [m]", "t [ms]"};
  f.width = 720;
  f.height = 560;
  return f;
}

Figure gaitPaths(const SimulationData& sim, const Model* model, const GroundProfile& ground) {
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
                           io::gnuplotString(model->feet[i].name == "foot"
                                                 ? std::string("foot")
                                                 : "foot " + model->feet[i].name));
  }
  const double pad = 0.05 * std::max(xmax - xmin, zmax) + 0.02;
  const auto [zlo, zhi] = heightRange(ground, xmin - pad, xmax + pad, zmax, pad);
  f.script =
      clearMarks() +
      fmt::format("set xrange [{}:{}]\nset yrange [{}:{}]\n", xmin - pad, xmax + pad, zlo, zhi) +
      groundObjects(ground, xmin - pad, xmax + pad, zlo) +
      "set xlabel 'x [m]'\nset ylabel 'z [m]'\nset key top right\nplot " + plots +
      "\nunset object\nset xrange [*:*]\nset yrange [*:*]\n";
  // Not the empty stance a gait's run ends with at its last touch-down.
  const auto stances = std::count_if(sim.phases.begin(), sim.phases.end(), [](const auto& p) {
    return p.kind == "stance" && p.end_time > p.start_time;
  });
  f.caption = fmt::format("The paths of the body point{} over the {} stance phases of the run.",
                          model ? ", the centre of mass and the feet"
                                : " (no robot file: CoM and feet not drawn)",
                          stances);
  f.axis_labels = {"x [m]", "z [m]"};
  return f;
}

}  // namespace jumpopt::report::figure_detail
