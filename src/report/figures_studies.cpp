// The figures of the studies: the global search over start postures and the parameter sweep.

#include <algorithm>
#include <cmath>
#include <set>

#include <fmt/format.h>

#include "figure_helpers.hpp"

namespace jumpopt::report::figure_detail {

namespace {

std::string parameterLabel(const std::string& name) {
  if (name.find("height") != std::string::npos) return name + " [m]";
  if (name == "T" || name.find("time") != std::string::npos ||
      name.find("duration") != std::string::npos)
    return name + " [s]";
  return name;
}

}  // namespace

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
             io::gnuplotString("h_max [m] (" + metric + ")") +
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
             io::gnuplotString(fmt::format("refined optimum: {:.3f} m", h)) +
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
      clearMarks() + multiplotLayout(2, 1) + "set xlabel " + io::gnuplotString(x) + "\n" +
      "set ylabel 'motor energy [J]'\nset key tmargin center horizontal\n"
      "plot $OK using 1:2 with linespoints pt 7 ps 1.0 lw 2.2 lc rgb '#0072B2' title 'energy "
      "(solved)'" +
      failed_plot +
      ", \\\n     $MIN using 1:2 with points pt 6 ps 3 lw 2.5 lc rgb '#000000' title 'at min η'\n"
      "set ylabel 'η [-]'\nset key tmargin center horizontal\n"
      "plot $OK using 1:3 with linespoints pt 7 ps 1.0 lw 2.2 lc rgb '#009E73' title 'η (solved)'" +
      failed_eta +
      ", \\\n     $MIN using 1:3 with points pt 6 ps 3 lw 2.5 lc rgb '#000000' title " +
      io::gnuplotString(min_title) + "\nunset multiplot\n";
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

}  // namespace jumpopt::report::figure_detail
