// The search and simulation result files (files/search_files.hpp, files/simulation_files.hpp,
// files/torque_samples.hpp): each written and read back equal, and a file of another format or
// version refused with an error that names the file and what was expected. Also the errors of
// the workflows that write them (study/search.hpp, study/simulate_run.hpp), which name their
// setup's fields.

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "jumpopt/files/format.hpp"
#include "jumpopt/files/search_files.hpp"
#include "jumpopt/files/simulation_files.hpp"
#include "jumpopt/files/torque_samples.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/io/atomic_file.hpp"
#include "jumpopt/io/robot_file.hpp"
#include "jumpopt/io/text.hpp"
#include "jumpopt/study/search.hpp"
#include "jumpopt/study/simulate_run.hpp"
#include "test_support.hpp"

namespace jumpopt {
namespace {

namespace fs = std::filesystem;
using test::freshDir;

const std::string kLeg = std::string(JUMPOPT_SOURCE_DIR) + "/robots/single_dof_leg.yaml";

/// The files hold numbers in a form that reads back to the same double (shortest round-trip in
/// CSV, 17 digits in JSON), so "equal" is exact; NaN (no value) equals NaN.
bool same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

void expectSamePoint(const files::SearchPoint& read, const sim::JumpPoint& written) {
  EXPECT_TRUE(same(read.p, written.p)) << read.p << " " << written.p;
  EXPECT_TRUE(same(read.z1, written.z1));
  EXPECT_EQ(read.feasible, written.feasible);
  EXPECT_EQ(read.reason, written.reason);
  EXPECT_TRUE(same(read.h_com, written.h_max_com));
  EXPECT_TRUE(same(read.h_body, written.h_max_body));
  EXPECT_TRUE(same(read.take_off_time, written.take_off_time));
  EXPECT_TRUE(same(read.take_off_z, written.take_off_z));
  EXPECT_TRUE(same(read.take_off_zd, written.take_off_zd));
  EXPECT_EQ(read.steps, written.steps);
}

void expectSamePoints(const std::vector<files::SearchPoint>& read,
                      const std::vector<sim::JumpPoint>& written) {
  ASSERT_EQ(read.size(), written.size());
  for (std::size_t k = 0; k < read.size(); ++k) {
    SCOPED_TRACE(k);
    expectSamePoint(read[k], written[k]);
  }
}

/// The message of the InputError `f` throws ("" and a failure if it throws none).
std::string inputError(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError";
  return "";
}

/// A 3 x 3 grid around the paper's optimum whose z1 = 0.43 m row is out of the leg's reach
/// (2 l = 0.4 m), so infeasible rows with a reason are written too.
study::SearchSetup smallSearch() {
  study::SearchSetup setup;
  setup.robot = loadRobotFile(kLeg);
  setup.robot_file = kLeg;
  setup.p = {0.05, 0.10, 0.025};
  setup.z1 = {0.03, 0.43, 0.2};
  setup.metric = sim::HeightMetric::Body;
  setup.threads = 2;
  return setup;
}

TEST(SearchFiles, CsvReadsBackEveryPoint) {
  const study::SearchResult result = study::searchGrid(smallSearch());
  ASSERT_TRUE(result.feasible());
  ASSERT_LT(result.grid.feasibleCount(), 9);  // the reasons of infeasible points are written too
  const fs::path file = freshDir("search_csv") / "search.csv";
  io::writeFileAtomically(file, files::searchCsv(result.grid));
  expectSamePoints(files::readSearchCsv(file), result.grid.points);
}

TEST(SearchFiles, FolderReadsBackWithItsCalibration) {
  const study::SearchSetup uncalibrated = smallSearch();
  study::SearchResult result = study::searchGrid(uncalibrated);
  ASSERT_TRUE(result.feasible());
  study::SearchSetup setup = uncalibrated;
  // A target 2 % below the frictionless optimum: reachable with a small d_f > 0.
  setup.calibrate_to = 0.98 * result.grid.refined.point.h_max_body;
  study::calibrateSearch(setup, result);
  ASSERT_TRUE(result.calibration);
  const fs::path dir = freshDir("search_folder");
  files::writeSearchFolder(dir, setup, result);
  EXPECT_TRUE(fs::exists(dir / "robot.yaml"));

  const files::SearchData read = files::readSearchJson(dir / "search.json");
  EXPECT_EQ(read.robot, result.model.name);
  EXPECT_EQ(read.robot_file, kLeg);
  EXPECT_EQ(read.metric, "body");
  EXPECT_EQ(read.relative_tolerance, setup.rtol);
  EXPECT_EQ(read.resolution, setup.resolution);
  EXPECT_EQ(read.threads, 2);
  EXPECT_EQ(read.joint_seed, result.options.joint_seed);
  EXPECT_EQ(read.friction, 0.0);
  EXPECT_EQ(read.p.start, setup.p.start);
  EXPECT_EQ(read.p.stop, setup.p.stop);
  EXPECT_EQ(read.z1.step, setup.z1.step);
  const sim::GridSearchResult& grid = result.grid;
  EXPECT_EQ(read.grid_seconds, grid.grid_seconds);
  EXPECT_EQ(read.refine_seconds, grid.refine_seconds);
  EXPECT_EQ(read.feasible, grid.feasibleCount());
  expectSamePoint(read.best, grid.points[grid.best]);
  expectSamePoint(read.refined, grid.refined.point);
  EXPECT_EQ(read.refine_evaluations, grid.refined.evaluations);
  EXPECT_EQ(read.refine_final_step, grid.refined.final_step);
  expectSamePoints(read.points, grid.points);

  ASSERT_TRUE(read.calibration);
  const files::SearchCalibrationData& c = *read.calibration;
  const sim::HeightCalibration& written = result.calibration->result;
  EXPECT_EQ(c.target, *setup.calibrate_to);
  EXPECT_EQ(c.friction, written.calibration.friction);
  EXPECT_GT(c.friction, 0.0);
  EXPECT_EQ(c.converged, written.calibration.converged);
  EXPECT_EQ(c.iterations, written.calibration.iterations);
  EXPECT_EQ(c.rounds, written.rounds);
  expectSamePoint(c.optimum, written.calibration.optimum.point);
  ASSERT_EQ(c.trace.size(), written.calibration.trace.size());
  for (std::size_t k = 0; k < c.trace.size(); ++k) {
    EXPECT_EQ(c.trace[k].first, written.calibration.trace[k].first);
    EXPECT_TRUE(same(c.trace[k].second, written.calibration.trace[k].second));
  }
  EXPECT_EQ(c.check_friction, written.calibration.friction);
  expectSamePoint(c.check_refined, written.grid.refined.point);
  expectSamePoints(c.check_points, written.grid.points);
}

/// The paper's max-torque jump of the single leg, to the apex.
struct Jump {
  Model model = loadRobotFile(kLeg);
  sim::SimulationResult result;
  Jump() {
    study::SimulateSetup setup;
    setup.model = model;
    setup.start = study::startAtPosture(model, 0.0775, 0.03);
    result = study::runSimulation(setup).result;
  }
};

const Jump& jump() {
  static const Jump once;
  return once;
}

TEST(SimulationFiles, JsonReadsBack) {
  const Jump& j = jump();
  ASSERT_TRUE(j.result.ok()) << j.result.message;
  const fs::path file = freshDir("simulation_json") / "simulation.json";
  files::writeSimulationJson(file, j.model, j.result);
  const files::SimulationData read = files::readSimulationJson(file);
  EXPECT_EQ(read.robot, j.model.name);
  EXPECT_EQ(read.status, sim::toString(j.result.status));
  EXPECT_EQ(read.coordinates, j.model.coordinateNames());
  EXPECT_EQ(read.actuators, std::vector<std::string>{"hip"});
  ASSERT_EQ(read.phases.size(), j.result.phases.size());
  for (std::size_t k = 0; k < read.phases.size(); ++k) {
    const sim::PhaseSummary& phase = j.result.phases[k];
    EXPECT_EQ(read.phases[k].kind, phase.kind == sim::PhaseKind::Stance ? "stance" : "flight");
    EXPECT_EQ(read.phases[k].start_time, phase.start_time);
    EXPECT_EQ(read.phases[k].end_time, phase.end_time);
    EXPECT_TRUE(same(read.phases[k].body_apex_height, phase.body_apex_height));
  }
  ASSERT_EQ(read.events.size(), j.result.events.size());
  for (std::size_t k = 0; k < read.events.size(); ++k) {
    EXPECT_EQ(read.events[k].kind, sim::toString(j.result.events[k].kind));
    EXPECT_EQ(read.events[k].time, j.result.events[k].time);
  }
  const sim::PhaseSummary* take_off = files::takeOffPhase(j.result);
  ASSERT_NE(take_off, nullptr);
  EXPECT_EQ(read.take_off_time, take_off->end_time);
  EXPECT_EQ(read.ballistic_body_apex, sim::ballisticBodyApex(j.model, take_off->end));
  EXPECT_EQ(read.body_apex, j.result.bodyApex());
  EXPECT_EQ(read.com_apex, j.result.comApex());
  EXPECT_EQ(read.motor_energy.at("hip"), study::energyTotals(j.model, j.result).motor_energy[0]);
  ASSERT_EQ(read.samples(), j.result.history.size());
  const std::vector<double>& t = *read.column("t");
  const std::vector<double>& z = *read.column("q.z");
  for (std::size_t k = 0; k < t.size(); ++k) {
    EXPECT_EQ(t[k], j.result.history[k].time);
    EXPECT_EQ(z[k], j.result.history[k].q[j.model.bodyIndex(BodyAxis::Z)]);
  }
  EXPECT_EQ(read.units.at("q.hip"), "rad");
}

TEST(SimulationFiles, CsvReadsBackTheHistory) {
  const Jump& j = jump();
  const fs::path dir = freshDir("simulation_csv");
  files::writeSimulationCsv(dir / "simulation.csv", j.model, j.result);
  files::writeSimulationJson(dir / "simulation.json", j.model, j.result);
  const files::SimulationHistory csv = files::readSimulationCsv(dir / "simulation.csv");
  const std::vector<files::Column> columns = files::historyColumns(j.model);
  ASSERT_EQ(csv.columns.size(), columns.size());
  for (std::size_t c = 0; c < columns.size(); ++c) {
    EXPECT_EQ(csv.columns[c].name, columns[c].name);
    EXPECT_EQ(csv.columns[c].unit, columns[c].unit);
  }
  // The two files hold the same history: every column of the CSV equals the JSON's array.
  const files::SimulationData json = files::readSimulationJson(dir / "simulation.json");
  for (const files::Column& column : columns) {
    SCOPED_TRACE(column.name);
    const std::vector<double>* from_csv = csv.column(column.name);
    const std::vector<double>* from_json = json.column(column.name);
    ASSERT_NE(from_csv, nullptr);
    ASSERT_NE(from_json, nullptr);
    ASSERT_EQ(from_csv->size(), j.result.history.size());
    ASSERT_EQ(from_csv->size(), from_json->size());
    for (std::size_t k = 0; k < from_csv->size(); ++k)
      EXPECT_TRUE(same((*from_csv)[k], (*from_json)[k])) << k;
  }
}

TEST(TorqueSamples, ReadBackEqual) {
  files::TorqueSamples samples;
  samples.columns = {"t [s]", "tau.hip [N m]", "tau.knee [N m]"};
  samples.times = {0.0, 0.01, 0.1 / 3};
  samples.torque.resize(3, 2);
  samples.torque << 1.0, -2.5, 0.1, 1e-7, 10.0 / 3, -4.0;
  const fs::path file = freshDir("torque_samples") / "torque.csv";
  io::writeFileAtomically(file, "# a comment line\n" + files::torqueSamplesCsv(samples));
  const files::TorqueSamples read = files::readTorqueSamplesCsv(file, 2);
  EXPECT_EQ(read.columns, samples.columns);
  EXPECT_EQ(read.times, samples.times);
  EXPECT_EQ(read.torque, samples.torque);
  // One actuator fewer than the file has columns for: the header is refused, naming the line.
  const std::string e = inputError([&] { files::readTorqueSamplesCsv(file, 1); });
  EXPECT_NE(e.find(file.string() + ": line 3: expected a header with 2 columns"), std::string::npos)
      << e;
}

TEST(SearchFiles, OtherFormatsAndVersionsAreRefused) {
  const study::SearchResult result = study::searchGrid(smallSearch());
  const fs::path dir = freshDir("search_formats");
  const std::string csv = files::searchCsv(result.grid);
  const std::string body = csv.substr(csv.find('\n') + 1);
  const fs::path file = dir / "search.csv";
  io::writeFileAtomically(file, files::csvFormatLine(files::kSimulationCsv) + body);
  std::string e = inputError([&] { files::readSearchCsv(file); });
  EXPECT_NE(e.find(file.string() + ": line 1: expected a jumpopt-search-grid file"),
            std::string::npos)
      << e;
  io::writeFileAtomically(file, files::csvFormatLine({files::kSearchCsv.name, 2}) + body);
  e = inputError([&] { files::readSearchCsv(file); });
  EXPECT_NE(e.find("line 1: expected version 1 of jumpopt-search-grid"), std::string::npos) << e;
  io::writeFileAtomically(file, body);  // a file written before the format line
  e = inputError([&] { files::readSearchCsv(file); });
  EXPECT_NE(e.find("got 'p [m],z1 [m]"), std::string::npos) << e;

  study::SearchSetup setup = smallSearch();
  files::writeSearchFolder(dir, setup, result);
  const std::string json = io::readTextFile((dir / "search.json").string());
  const std::string version = "\"version\": 1";
  ASSERT_NE(json.find(version), std::string::npos);
  std::string v2 = json;
  v2.replace(v2.find(version), version.size(), "\"version\": 2");
  io::writeFileAtomically(dir / "search.json", v2);
  e = inputError([&] { files::readSearchJson(dir / "search.json"); });
  EXPECT_NE(e.find("search.json: version: expected version 1"), std::string::npos) << e;
  io::writeFileAtomically(dir / "search.json", files::simulationJson(jump().model, jump().result));
  e = inputError([&] { files::readSearchJson(dir / "search.json"); });
  EXPECT_NE(e.find("search.json: format: expected \"jumpopt-search\", got \"jumpopt-simulation\""),
            std::string::npos)
      << e;
}

TEST(SimulationFiles, OtherFormatsAndVersionsAreRefused) {
  const Jump& j = jump();
  const fs::path dir = freshDir("simulation_formats");
  const std::string csv = files::simulationCsv(j.model, j.result);
  ASSERT_EQ(csv.rfind(files::csvFormatLine(files::kSimulationCsv), 0), 0u);
  const fs::path file = dir / "simulation.csv";
  io::writeFileAtomically(file,
                          files::csvFormatLine(files::kSearchCsv) + csv.substr(csv.find('\n') + 1));
  std::string e = inputError([&] { files::readSimulationCsv(file); });
  EXPECT_NE(e.find(file.string() + ": line 1: expected a jumpopt-simulation-history file"),
            std::string::npos)
      << e;
  io::writeFileAtomically(file, files::csvFormatLine({files::kSimulationCsv.name, 2}) +
                                    csv.substr(csv.find('\n') + 1));
  e = inputError([&] { files::readSimulationCsv(file); });
  EXPECT_NE(e.find("expected version 1 of jumpopt-simulation-history"), std::string::npos) << e;

  std::string json = files::simulationJson(j.model, j.result);
  const std::string version = "\"version\": 1";
  ASSERT_NE(json.find(version), std::string::npos);
  json.replace(json.find(version), version.size(), "\"version\": 3");
  io::writeFileAtomically(dir / "simulation.json", json);
  e = inputError([&] { files::readSimulationJson(dir / "simulation.json"); });
  EXPECT_NE(e.find("simulation.json: version: expected version 1"), std::string::npos) << e;
}

TEST(StudyErrors, NameTheSetupsFields) {
  study::SearchSetup setup = smallSearch();
  setup.friction = -1.0;
  EXPECT_NE(inputError([&] { study::validate(setup); }).find("friction: expected d_f >= 0"),
            std::string::npos);
  setup = smallSearch();
  setup.p = {0.1, 0.05, 0.01};
  EXPECT_NE(inputError([&] { study::searchGrid(setup); }).find("p: expected start <= stop"),
            std::string::npos);
  setup = smallSearch();
  setup.joint_seed = {-1.0};
  EXPECT_NE(inputError([&] {
              study::validate(setup);
            }).find("joint_seed: expected 2 joint angles, got 1"),
            std::string::npos);

  const Model model = loadRobotFile(kLeg);
  EXPECT_NE(inputError([&] {
              study::startAtCoordinates(model, {0.0, 0.03});
            }).find("q: expected 4 values (x, z, hip, knee), got 2"),
            std::string::npos);
  EXPECT_NE(inputError([&] {
              study::startAtPosture(model, 0.5, 0.03);
            }).find("p/z1: no start posture at p = 0.5 m"),
            std::string::npos);
  study::SimulateSetup simulate;
  simulate.model = model;
  simulate.start = study::startAtPosture(model, 0.0775, 0.03);
  simulate.flight_torque = study::FlightTorque::Pd;
  simulate.kd = -1.0;
  EXPECT_NE(inputError([&] {
              study::runSimulation(simulate);
            }).find("kd: expected a finite gain >= 0, got -1"),
            std::string::npos);
  sim::SimulationOptions options;
  EXPECT_NE(inputError([&] { study::setTolerances(options, 2.0); }).find("rtol: expected 0 < rtol"),
            std::string::npos);
}

}  // namespace
}  // namespace jumpopt
