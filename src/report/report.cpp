#include "jumpopt/report/report.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "html_page.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/io/atomic_file.hpp"
#include "jumpopt/io/escape.hpp"
#include "jumpopt/io/folder_lock.hpp"
#include "jumpopt/io/robot_file.hpp"
#include "jumpopt/report/drawing.hpp"
#include "jumpopt/report/figures.hpp"
#include "jumpopt/report/gnuplot.hpp"
#include "jumpopt/report/results.hpp"
#include "jumpopt/report/sequence.hpp"
#include "jumpopt/report/summary.hpp"
#include "jumpopt/report/terrain.hpp"

namespace jumpopt::report {

namespace {

using json = nlohmann::ordered_json;

std::string readBytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read '" + file.string() + "'");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// A temporary folder, removed with everything in it when this goes out of scope.
class TempDir {
 public:
  explicit TempDir(const std::filesystem::path& parent) {
    std::random_device device;
    for (int attempt = 0; attempt < 100; ++attempt) {
      path_ = parent / fmt::format(".report-tmp-{}-{:08x}", ::getpid(), device());
      std::error_code ec;
      if (std::filesystem::create_directory(path_, ec)) return;
      if (ec)
        throw std::runtime_error("cannot create a temporary folder in '" + parent.string() +
                                 "': " + ec.message());
    }
    throw std::runtime_error("cannot create a temporary folder in '" + parent.string() + "'");
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

const char* kFont = "DejaVu Sans";

/// The whole script: the data once, then the figure for each terminal.
std::string figureScript(const Figure& f, const std::filesystem::path& svg,
                         const std::filesystem::path* png) {
  std::string s = "set encoding utf8\nset datafile missing '?'\n" + f.data;
  const std::string style =
      "set border lw 1.2 lc rgb '#333333'\nset grid lc rgb '#e0e0e0' lw 1 dt 1\n"
      "set tics out nomirror\nset key opaque box lc rgb '#cccccc' samplen 2.5 spacing 1.1\n";
  s += fmt::format("set term svg size {},{} font '{},15' noenhanced background '#ffffff'\n",
                   f.width, f.height, kFont);
  s += "set output " + io::gnuplotString(svg.string()) + "\n" + style + f.script + "set output\n";
  if (png) {
    s += "reset\n";
    s += fmt::format("set term pngcairo size {},{} font '{},15' fontscale 2 linewidth 2 noenhanced "
                     "background '#ffffff'\n",
                     2 * f.width, 2 * f.height, kFont);
    s +=
        "set output " + io::gnuplotString(png->string()) + "\n" + style + f.script + "set output\n";
  }
  return s;
}

std::string base64(std::string_view bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += table[(v >> 6) & 63];
    out += table[v & 63];
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8);
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += table[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

json rounded(double v, double scale = 1e5) {
  return std::isfinite(v) ? json(std::round(v * scale) / scale) : json(nullptr);
}

/// The animation: the robot's points at every sample (at most ~4000), its topology, the
/// ground, the guides and the phases.
json animationData(const Model& model, const std::vector<double>& t,
                   const std::vector<std::vector<double>>& q, const SimulationData* sim,
                   const GroundProfile& ground, double predicted_apex,
                   const std::string& predicted_label) {
  const RobotTopology top = robotTopology(model);
  json out;
  json times = json::array(), points = json::array();
  const std::size_t stride = std::max<std::size_t>(1, t.size() / 4000 + 1);
  double xmin = 1e9, xmax = -1e9, zmin = 0, zmax = 0;
  for (std::size_t k = 0; k < t.size();
       k += (k + stride < t.size() || k + 1 == t.size()) ? stride : t.size() - 1 - k) {
    const std::vector<Point2> pose = robotPose(model, q[k]);
    json row = json::array();
    for (const Point2& p : pose) {
      row.push_back(rounded(p.x));
      row.push_back(rounded(p.z));
      xmin = std::min(xmin, p.x);
      xmax = std::max(xmax, p.x);
      zmin = std::min(zmin, p.z);
      zmax = std::max(zmax, p.z);
    }
    times.push_back(rounded(t[k], 1e7));
    points.push_back(row);
    if (k + 1 == t.size()) break;
  }
  if (std::isfinite(predicted_apex)) zmax = std::max(zmax, predicted_apex);
  // The camera follows the robot when the run travels further than a few robot sizes (a forward
  // jump, a gait), else it shows the whole jump.
  const std::vector<Point2> first = robotPose(model, q.front());
  double x_lo = 1e9, x_hi = -1e9, z_lo = 1e9, z_hi = -1e9;
  for (const Point2& p : first) {
    x_lo = std::min(x_lo, p.x), x_hi = std::max(x_hi, p.x);
    z_lo = std::min(z_lo, p.z), z_hi = std::max(z_hi, p.z);
  }
  const double size = std::max({0.05, x_hi - x_lo, z_hi - z_lo});
  const bool follow = xmax - xmin > 3.0 * size;
  json terrain = json::array(), keep_out = json::array();
  for (const GroundSegment& g : ground.segments)
    terrain.push_back({rounded(g.x0), rounded(g.z0), rounded(g.x1), rounded(g.z1)});
  for (const KeepOutBox& k : ground.keep_out) {
    keep_out.push_back({rounded(k.x0), rounded(k.z0), rounded(k.x1), rounded(k.z1), k.label});
    if (!follow && k.x1 > xmin && k.x0 < xmax) zmax = std::max(zmax, k.z1);
  }
  const auto [ground_lo, ground_hi] = ground.heightRange(xmin, xmax);
  zmin = std::min(zmin, ground_lo);
  zmax = std::max(zmax, ground_hi);
  json segments = json::array();
  for (const auto& [a, b] : top.segments) segments.push_back({a, b});
  json guides = json::array();
  for (const auto& [vertical, value] : guideLines(model, q.front()))
    guides.push_back({vertical, value});
  json phases = json::array(), events = json::array();
  if (sim) {
    for (const SimulationPhase& p : sim->phases)
      phases.push_back({p.start_time, p.end_time, p.kind});
    for (const SimulationEvent& e : sim->events) events.push_back({e.time, e.kind});
  }
  out["t"] = times;
  out["points"] = points;
  out["segments"] = segments;
  out["feet"] = top.feet;
  out["body"] = top.body;
  out["com"] = top.com;
  out["joints"] = json::array();
  for (int j = 0; j < static_cast<int>(model.joints.size()); ++j)
    out["joints"].push_back(1 + 2 * j);
  out["guides"] = guides;
  out["phases"] = phases;
  out["events"] = events;
  out["bounds"] = {xmin, xmax, zmin, zmax};
  out["ground"] = terrain;
  out["keep_out"] = keep_out;
  out["follow"] = follow;
  out["predicted_apex"] = rounded(predicted_apex);
  out["predicted_label"] = predicted_label;
  out["robot"] = model.name;
  return out;
}

}  // namespace

ReportFiles writeReport(const std::filesystem::path& dir, const ReportOptions& options) {
  const ResultFolder folder = loadResultFolder(dir);
  if (folder.empty())
    throw InputError(dir.string(), "",
                     "no results to report: expected simulation.json, search.json, solution.json "
                     "sweep.csv or study.csv in the folder");
  const io::FolderLock claim = io::FolderLock::claim(dir);  // one writer per folder
  ReportFiles files;
  std::optional<Model> model;
  std::filesystem::path robot_file = options.robot;
  std::error_code ec;
  if (robot_file.empty() && std::filesystem::is_regular_file(dir / "robot.yaml", ec))
    robot_file = dir / "robot.yaml";
  if (!robot_file.empty())
    model = loadRobotFile(robot_file.string());
  else
    files.notes.push_back("no robot file (DIR/robot.yaml or --robot): the robot is not drawn");
  const SimulationData* sim = folder.simulation ? &*folder.simulation : nullptr;
  const std::optional<SolutionData> plan = sequencePlanOf(folder);  // a sequence's knots
  const SolutionData* sol = folder.solution ? &*folder.solution : plan ? &*plan : nullptr;
  if (model) {
    for (const std::string& robot :
         {sim ? sim->robot : std::string(), sol ? sol->robot : std::string()})
      if (!robot.empty() && robot != model->name)
        throw InputError(robot_file.string(), "name",
                         "the results are of robot '" + robot + "', the robot file describes '" +
                             model->name + "'");
    if (sim && sim->coordinates != model->coordinateNames())
      throw InputError(robot_file.string(), "",
                       "the robot file's coordinates do not match simulation.json's");
  }

  // Figures: gnuplot renders into a temporary folder, each file then goes in whole.
  const GroundProfile ground = options.ground ? *options.ground : folderGround(folder);
  std::vector<Figure> figures =
      buildFigures(folder, model ? &*model : nullptr, files.notes, &ground);
  struct Rendered {
    const Figure* figure;
    std::string svg;
  };
  std::vector<Rendered> rendered;
  if (!figures.empty()) {
    const std::filesystem::path gnuplot = findGnuplot(options.gnuplot);
    const std::filesystem::path figure_dir = dir / "figures";
    std::filesystem::create_directories(figure_dir, ec);
    if (ec)
      throw std::runtime_error("cannot create '" + figure_dir.string() + "': " + ec.message());
    TempDir tmp(dir);
    for (const Figure& f : figures) {
      const std::filesystem::path svg = tmp.path() / (f.name + ".svg");
      const std::filesystem::path png = tmp.path() / (f.name + ".png");
      const std::filesystem::path script = tmp.path() / (f.name + ".gp");
      // gnuplot runs in the temporary folder (runGnuplot), so its outputs are named from there:
      // the folder's own path may be relative to this process's working directory.
      const std::filesystem::path svg_name = svg.filename(), png_name = png.filename();
      io::writeFileAtomically(script, figureScript(f, svg_name, options.png ? &png_name : nullptr));
      runGnuplot(gnuplot, script, tmp.path(), f.name);
      rendered.push_back({&f, readBytes(svg)});
      io::writeFileAtomically(figure_dir / (f.name + ".svg"), rendered.back().svg);
      files.figures.push_back(figure_dir / (f.name + ".svg"));
      if (options.png) {
        io::writeFileAtomically(figure_dir / (f.name + ".png"), readBytes(png));
        files.figures.push_back(figure_dir / (f.name + ".png"));
      }
    }
  }

  std::string robot_name = model           ? model->name
                           : sim           ? sim->robot
                           : sol           ? sol->robot
                           : folder.search ? folder.search->robot
                                           : "";

  // Animation: the simulation's samples, else the NLP's knots.
  json animation = nullptr;
  if (model) {
    std::vector<double> t;
    std::vector<std::vector<double>> q;
    if (sim && sim->samples()) {
      t = *sim->column("t");
      for (std::size_t k = 0; k < t.size(); ++k) {
        std::vector<double> row;
        for (const std::string& c : sim->coordinates) row.push_back((*sim->column("q." + c))[k]);
        q.push_back(row);
      }
    } else if (sol && sol->coordinates == model->coordinateNames()) {
      t = sol->t;
      for (std::size_t k = 0; k < t.size(); ++k) {
        std::vector<double> row;
        for (const std::string& c : sol->coordinates) row.push_back(sol->q.at(c)[k]);
        q.push_back(row);
      }
    }
    if (!t.empty()) {
      double apex = kNaN;
      std::string label;
      if (sol && std::isfinite(sol->h_max_predicted)) {
        apex = sol->h_max_predicted;
        label = fmt::format("NLP's predicted h_max {:.3f} m", apex);
      } else if (sim && std::isfinite(sim->ballistic_body_apex)) {
        apex = sim->ballistic_body_apex;
        label = fmt::format("predicted body apex (eq. 11) {:.3f} m", apex);
      }
      animation =
          animationData(*model, t, q, sim && sim->samples() ? sim : nullptr, ground, apex, label);
      // A planned sequence plays with its own phases, named as the task names them.
      // Each phase also lists its feet down (indices into the model's feet, as "feet" is):
      // in a rear-pair push the front feet are in the air.
      if (!(sim && sim->samples()) && folder.sequence) {
        animation["phases"] = json::array();
        const std::vector<PhaseInterval> intervals = sequencePhaseIntervals(*folder.sequence);
        for (std::size_t i = 0; i < intervals.size(); ++i) {
          json down = json::array();
          for (int f = 0; f < static_cast<int>(model->feet.size()); ++f)
            for (const std::string& name : folder.sequence->phases[i].contacts)
              if (name == model->feet[f].name) down.push_back(f);
          animation["phases"].push_back(
              {intervals[i].start, intervals[i].end, intervals[i].label, down});
        }
      }
    }
  }
  if (animation.is_null())
    files.notes.push_back("animation: needs the robot file and a simulation (or solution) history");

  // The page.
  PageContent page;
  page.title =
      "jumpopt report: " + io::htmlText(robot_name.empty() ? dir.filename().string() : robot_name);
  page.subtitle = io::htmlText(std::filesystem::absolute(dir).lexically_normal().string());
  page.summary = summaryTablesHtml(summaryTables(folder, model ? &*model : nullptr));
  for (const Rendered& r : rendered) {
    PageFigure pf;
    pf.name = r.figure->name;
    pf.title = io::htmlText(r.figure->title);
    pf.caption = io::htmlText(r.figure->caption);
    pf.data_uri = "data:image/svg+xml;base64," + base64(r.svg);
    pf.width = r.figure->width;
    pf.height = r.figure->height;
    pf.png = options.png;
    page.figures.push_back(pf);
  }
  for (const std::string& n : files.notes) page.notes.push_back(io::htmlText(n));
  // Names in the animation come from files that may be anyone's: invalid UTF-8 is replaced (not
  // thrown on), and the text is made safe inside its <script> element.
  page.animation_json =
      animation.is_null()
          ? std::string("null")
          : io::scriptJson(animation.dump(-1, ' ', false, json::error_handler_t::replace));
  files.html = dir / "report.html";
  io::writeFileAtomically(files.html, renderPage(page));
  return files;
}

}  // namespace jumpopt::report
