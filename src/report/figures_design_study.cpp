// The figures of a design study (study.csv, `jumpopt study`): a heat map over its first two
// parameters, a slice through the best design along the first, and the Pareto front.

#include <algorithm>
#include <cmath>
#include <set>

#include <fmt/format.h>

#include "figure_helpers.hpp"

namespace jumpopt::report::figure_detail {

namespace {

using files::StudyRow;
using files::StudyTable;

const char* const kPalette =
    "set palette defined (0 '#440154', 1 '#3b528b', 2 '#21918c', 3 '#5ec962', 4 '#fde725')\n";

/// The height the map shows: the simulation's apex where the verification ran, else the NLP's.
double shownApex(const StudyRow& r) {
  return std::isfinite(r.point.simulated_apex) ? r.point.simulated_apex : r.point.predicted_apex;
}

/// Whether the row lies on the plane of the first two parameters through the best design (its
/// other parameters equal the best's): the points a 2-D map of a 3-D grid shows.
bool onPlane(const StudyRow& r, const StudyRow& best, std::size_t first_free) {
  for (std::size_t p = first_free; p < r.values.size(); ++p)
    if (r.values[p] != best.values[p]) return false;
  return true;
}

Figure heatmap(const StudyTable& study, const StudyRow& best) {
  Figure f;
  f.name = "design_heatmap";
  f.title = "Design study: the apex over " + study.parameters[0] + " and " + study.parameters[1];
  f.height = 540;
  const bool grid = study.kind == "grid";
  // Rows by the first parameter, then the second: gnuplot's image wants a sorted raster.
  std::vector<const StudyRow*> rows;
  for (const StudyRow& r : study.rows)
    if (onPlane(r, best, 2)) rows.push_back(&r);
  std::sort(rows.begin(), rows.end(), [](const StudyRow* a, const StudyRow* b) {
    return a->values[0] != b->values[0] ? a->values[0] < b->values[0] : a->values[1] < b->values[1];
  });
  std::set<double> xs, ys;
  for (const StudyRow* r : rows) {
    xs.insert(r->values[0]);
    ys.insert(r->values[1]);
  }
  const bool image =
      grid && xs.size() >= 2 && ys.size() >= 2 && rows.size() == xs.size() * ys.size();
  // Written by hand, not by Block: a missing value is "NaN" here, not "?", since gnuplot drops
  // a "?" point and then finds the image's scan lines of unequal length.
  std::string map = "$MAP << EOD\n";
  double last = kNaN;
  for (const StudyRow* r : rows) {
    if (image && std::isfinite(last) && r->values[0] != last) map += "\n";
    last = r->values[0];
    const double apex = r->point.solved() ? shownApex(*r) : kNaN;
    map += num(r->values[0]) + " " + num(r->values[1]) + " " +
           (std::isfinite(apex) ? num(apex) : std::string("NaN")) + "\n";
  }
  map += "EOD\n";
  Block mark("BEST");
  mark.row({best.values[0], best.values[1]});
  f.data = map + mark.str();
  f.script = clearMarks() + "set xlabel " + io::gnuplotString(study.parameters[0]) +
             "\nset ylabel " + io::gnuplotString(study.parameters[1]) +
             "\nset cblabel 'apex height [m]'\n" + kPalette +
             "set key tmargin center horizontal\nunset grid\n"
             "set object 1 rect from graph 0, graph 0 to graph 1, graph 1 fc rgb '#bbbbbb' fs "
             "solid 1.0 behind\n" +
             (image ? "set autoscale xfix\nset autoscale yfix\n" : "") + "plot $MAP using 1:2:3 " +
             (image ? "with image notitle" : "with points pt 7 ps 1.6 lc palette notitle") +
             ", \\\n     $BEST using 1:2 with points pt 6 ps 2.6 lw 3 lc rgb '#ff2020' title " +
             io::gnuplotString(fmt::format("best design: apex {:.4f} m", shownApex(best))) +
             "\nunset object 1\nset autoscale x\nset autoscale y\nset grid\n";
  std::string held;
  for (std::size_t p = 2; p < study.parameters.size(); ++p)
    held += fmt::format(", {} = {}", study.parameters[p], best.values[p]);
  f.caption = fmt::format(
      "The apex height of the optimal jump (the simulation's where it was verified) at each of "
      "the {} points over {} and {}{} (grey: not solved); the best design (least objective) "
      "marked.",
      rows.size(), study.parameters[0], study.parameters[1],
      held.empty() ? "" : " with the best design's" + held);
  f.axis_labels = {study.parameters[0], study.parameters[1]};
  return f;
}

Figure slice(const StudyTable& study, const StudyRow& best) {
  Figure f;
  f.name = "design_slice";
  f.title = "Design study: a slice along " + study.parameters[0];
  Block line("SLICE"), mark("BEST");
  std::vector<const StudyRow*> rows;
  for (const StudyRow& r : study.rows)
    if (r.point.solved() && onPlane(r, best, 1)) rows.push_back(&r);
  std::sort(rows.begin(), rows.end(),
            [](const StudyRow* a, const StudyRow* b) { return a->values[0] < b->values[0]; });
  for (const StudyRow* r : rows) line.row({r->values[0], shownApex(*r), r->point.energy});
  mark.row({best.values[0], shownApex(best), best.point.energy});
  f.data = line.str() + mark.str();
  f.script = clearMarks() + multiplotLayout(2, 1) + "set xlabel " +
             io::gnuplotString(study.parameters[0]) +
             "\nset ylabel 'apex height [m]'\nset key tmargin center horizontal\n"
             "plot $SLICE using 1:2 with linespoints pt 7 lw 2.2 lc rgb '#0072B2' title 'apex', "
             "\\\n     $BEST using 1:2 with points pt 6 ps 3 lw 2.5 lc rgb '#000000' title 'best'\n"
             "set ylabel 'motor energy [J]'\n"
             "plot $SLICE using 1:3 with linespoints pt 7 lw 2.2 lc rgb '#009E73' title 'energy', "
             "\\\n     $BEST using 1:3 with points pt 6 ps 3 lw 2.5 lc rgb '#000000' title 'best'\n"
             "unset multiplot\n";
  std::string held;
  for (std::size_t p = 1; p < study.parameters.size(); ++p)
    held += fmt::format("{}{} = {}", p > 1 ? ", " : "", study.parameters[p], best.values[p]);
  f.caption = fmt::format("The apex height and the motor energy of the solved points against {} "
                          "with {} (the best design's): {} points.",
                          study.parameters[0], held, rows.size());
  f.axis_labels = {study.parameters[0], "apex height [m]", "motor energy [J]"};
  return f;
}

Figure pareto(const StudyTable& study, const files::ParetoSpec& spec) {
  Figure f;
  f.name = "design_pareto";
  f.title = "Design study: the Pareto front of " + spec.first + " and " + spec.second;
  Block all("ALL"), front("FRONT");
  std::vector<std::pair<double, double>> on_front;
  for (const StudyRow& r : study.rows) {
    if (!r.point.solved()) continue;
    const double a = files::studyColumn(study, r, spec.first);
    const double b = files::studyColumn(study, r, spec.second);
    all.row({a, b});
    if (r.pareto) on_front.emplace_back(a, b);
  }
  std::sort(on_front.begin(), on_front.end());
  for (const auto& [a, b] : on_front) front.row({a, b});
  if (on_front.empty()) front.row({kNaN, kNaN});
  f.data = all.str() + front.str();
  f.script =
      clearMarks() + "set xlabel " +
      io::gnuplotString(spec.first + (spec.first_max ? " (more is better)" : " (less is better)")) +
      "\nset ylabel " +
      io::gnuplotString(spec.second +
                        (spec.second_max ? " (more is better)" : " (less is better)")) +
      "\nset key tmargin center horizontal\n"
      "plot $ALL using 1:2 with points pt 7 ps 0.9 lc rgb '#999999' title 'solved points', "
      "\\\n     $FRONT using 1:2 with linespoints pt 7 ps 1.4 lw 2 lc rgb '#d62728' title "
      "'Pareto front'\n";
  f.caption = fmt::format("Every solved point in {} against {}; the {} points no other point "
                          "beats in both are the Pareto front.",
                          spec.first, spec.second, on_front.size());
  f.axis_labels = {spec.first, spec.second};
  return f;
}

}  // namespace

std::vector<Figure> designStudyFigures(const StudyTable& study, std::vector<std::string>& notes) {
  std::vector<Figure> out;
  const int best = files::bestStudyRow(study);
  if (best < 0) {
    notes.push_back("design study: no solved point, so no heat map, slice or front");
    return out;
  }
  const StudyRow& b = study.rows[best];
  if (study.parameters.size() >= 2)
    out.push_back(heatmap(study, b));
  else
    notes.push_back("design study: one parameter, so no heat map (the slice shows it)");
  out.push_back(slice(study, b));
  if (!study.pareto.empty())
    out.push_back(pareto(study, files::parseParetoSpec(study.pareto, study)));
  else
    notes.push_back("design study: no --pareto columns, so no Pareto front");
  return out;
}

}  // namespace jumpopt::report::figure_detail
