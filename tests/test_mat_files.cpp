// The .mat writer (files/mat_files.hpp), read back through matio as MATLAB would see it: every
// variable of solution.mat and sweep.mat with its class, shape, names and values, the export of
// a folder, and the errors. Values are compared exactly: a double goes into the file as its 8
// bytes, so anything but equality is a bug (NaN included, for the file's nulls).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "jumpopt/files/mat_files.hpp"
#include "jumpopt/files/solution_data.hpp"
#include "jumpopt/files/sweep_files.hpp"
#include "jumpopt/input_error.hpp"
#include "mat/mat_test_support.hpp"
#include "test_support.hpp"

namespace jumpopt {
namespace {

namespace fs = std::filesystem;
using files::SolutionData;
using test::dimsOf;
using test::doublesOf;
using test::fieldNamesOf;
using test::fieldOf;
using test::MatFileReader;
using test::MatVariable;
using test::textOf;
using test::textsOf;

const double kNaN = std::nan("");
const std::string kSource = JUMPOPT_SOURCE_DIR;

/// A solution with every field the writer reads, small enough to check value by value: three
/// samples, two coordinates, one actuator, two constraint rows; names and a message that are not
/// ASCII (UTF-16 in the file), and NaN where a file would have null.
SolutionData smallSolution() {
  SolutionData s;
  s.robot = "bein_\xc3\xbc";  // "bein_ü"
  s.task = "jump\xff";        // not UTF-8: written as U+FFFD
  s.status = "solved";
  s.message = "ok \xf0\x9f\xa6\x98";  // a kangaroo: beyond U+FFFF, written as U+FFFD
  s.solver_status = "Solve_Succeeded";
  s.objective_name = "-(body apex), eq. (11)";
  s.height_metric = "body";
  s.iterations = 23;
  s.solve_time_s = 0.5;
  s.objective = -0.75;
  s.constraint_violation = 1e-12;
  s.h_max_predicted = 0.75;
  s.h_max_simulated = kNaN;
  s.h_max_simulated_flight = 0.74;
  s.p = 0.08;
  s.z1 = 0.03;
  s.T = 0.2;
  s.simulated_stance_s = 0.199;
  s.max_constraint_drift_m = 1e-9;
  s.best_start = 2;
  s.energy = 12.5;
  s.electrical_energy = kNaN;
  s.simulated_energy = 12.6;
  s.coordinates = {"z", "knee"};
  s.actuators = {"knee"};
  s.constraint_rows = {"foot.x", "foot.z"};
  s.t = {0.0, 0.1, 0.2};
  s.q = {{"z", {1, 2, 3}}, {"knee", {4, 5, 6}}};
  s.qd = {{"z", {7, 8, 9}}, {"knee", {10, 11, 12}}};
  s.qdd = {{"z", {13, 14, 15}}, {"knee", {16, 17, 18}}};
  s.tau = {{"knee", {19, 20, 21}}};
  s.force = {{"foot.x", {22, 23, 24}}, {"foot.z", {25, 26, kNaN}}};
  s.feet_x = {0.08};
  s.tau_coefficients = {{"knee", {1.5, -2.5, 3.5}}};
  s.gear_ratio = {{"knee", {6.0, true}}};
  s.link_lengths = {{"shank", {0.3, false}}, {"thigh", {0.25, true}}};
  s.motors = {{"knee", {30.0, 5.0, 40.0, MotorBraking::Mirrored}}};
  s.robot_motor_envelope = true;
  return s;
}

void expectDoubles(matvar_t* v, std::vector<std::size_t> dims, const std::vector<double>& values,
                   const std::string& what) {
  ASSERT_NE(v, nullptr) << what;
  EXPECT_EQ(dimsOf(v), dims) << what;
  const std::vector<double> got = doublesOf(v);
  ASSERT_EQ(got.size(), values.size()) << what;
  for (std::size_t i = 0; i < got.size(); ++i)
    EXPECT_TRUE(test::sameNumber(got[i], values[i])) << what << "[" << i << "] " << got[i];
}

void expectTexts(matvar_t* v, std::vector<std::size_t> dims, const std::vector<std::string>& values,
                 const std::string& what) {
  ASSERT_NE(v, nullptr) << what;
  EXPECT_EQ(dimsOf(v), dims) << what;
  EXPECT_EQ(textsOf(v), values) << what;
}

TEST(SolutionMat, TrajectoryIsOneRowPerSampleAndOneColumnPerName) {
  const fs::path dir = test::freshDir("mat_trajectory");
  files::writeSolutionMat(dir / "solution.mat", smallSolution());
  const MatFileReader mat(dir / "solution.mat");
  ASSERT_TRUE(mat.open());
  EXPECT_EQ(mat.names(),
            (std::vector<std::string>{"format", "version", "robot", "task", "t", "q", "qd", "qdd",
                                      "tau", "forces", "coordinates", "actuators",
                                      "constraint_rows", "feet_x", "tau_coefficients", "summary",
                                      "design", "motors"}));
  EXPECT_EQ(textOf(mat.read("format").get()), "jumpopt-solution-mat");
  expectDoubles(mat.read("version").get(), {1, 1}, {1}, "version");
  EXPECT_EQ(textOf(mat.read("robot").get()), "bein_\xc3\xbc");
  EXPECT_EQ(textOf(mat.read("task").get()), "jump\xef\xbf\xbd");
  expectDoubles(mat.read("t").get(), {3, 1}, {0.0, 0.1, 0.2}, "t");
  // Column-major: each column is one name's samples.
  expectDoubles(mat.read("q").get(), {3, 2}, {1, 2, 3, 4, 5, 6}, "q");
  expectDoubles(mat.read("qd").get(), {3, 2}, {7, 8, 9, 10, 11, 12}, "qd");
  expectDoubles(mat.read("qdd").get(), {3, 2}, {13, 14, 15, 16, 17, 18}, "qdd");
  expectDoubles(mat.read("tau").get(), {3, 1}, {19, 20, 21}, "tau");
  expectDoubles(mat.read("forces").get(), {3, 2}, {22, 23, 24, 25, 26, kNaN}, "forces");
  expectTexts(mat.read("coordinates").get(), {1, 2}, {"z", "knee"}, "coordinates");
  expectTexts(mat.read("actuators").get(), {1, 1}, {"knee"}, "actuators");
  expectTexts(mat.read("constraint_rows").get(), {1, 2}, {"foot.x", "foot.z"}, "rows");
  expectDoubles(mat.read("feet_x").get(), {1, 1}, {0.08}, "feet_x");
  expectDoubles(mat.read("tau_coefficients").get(), {1, 3}, {1.5, -2.5, 3.5}, "coefficients");
}

TEST(SolutionMat, SummaryIsAStructOfTheJsonScalars) {
  const fs::path dir = test::freshDir("mat_summary");
  files::writeSolutionMat(dir / "solution.mat", smallSolution());
  const MatFileReader mat(dir / "solution.mat");
  const MatVariable summary = mat.read("summary");
  ASSERT_NE(summary, nullptr);
  EXPECT_EQ(dimsOf(summary.get()), (std::vector<std::size_t>{1, 1}));
  const std::vector<std::pair<std::string, std::string>> texts = {{"status", "solved"},
                                                                  {"message", "ok \xef\xbf\xbd"},
                                                                  {"solver_status",
                                                                   "Solve_Succeeded"},
                                                                  {"objective_name",
                                                                   "-(body apex), eq. (11)"},
                                                                  {"height_metric", "body"},
                                                                  {"motor_envelope", "robot"}};
  const std::vector<std::pair<std::string, double>> numbers = {{"iterations", 23},
                                                               {"solve_time_s", 0.5},
                                                               {"objective", -0.75},
                                                               {"constraint_violation", 1e-12},
                                                               {"h_max_predicted", 0.75},
                                                               {"h_max_simulated", kNaN},
                                                               {"h_max_simulated_flight", 0.74},
                                                               {"p", 0.08},
                                                               {"z1", 0.03},
                                                               {"T", 0.2},
                                                               {"simulated_stance_s", 0.199},
                                                               {"max_constraint_drift_m", 1e-9},
                                                               {"best_start", 2},
                                                               {"energy_J", 12.5},
                                                               {"electrical_energy_J", kNaN},
                                                               {"simulated_energy_J", 12.6},
                                                               {"flight_time_s", kNaN}};
  std::vector<std::string> expected_fields;
  for (const auto& [name, value] : texts) {
    expected_fields.push_back(name);
    ASSERT_NE(fieldOf(summary.get(), name), nullptr) << name;
    EXPECT_EQ(textOf(fieldOf(summary.get(), name)), value) << name;
  }
  for (const auto& [name, value] : numbers) {
    expected_fields.push_back(name);
    expectDoubles(fieldOf(summary.get(), name), {1, 1}, {value}, name);
  }
  EXPECT_EQ(fieldNamesOf(summary.get()), expected_fields);
}

TEST(SolutionMat, DesignAndMotorsAreValuesWithTheirNames) {
  const fs::path dir = test::freshDir("mat_design");
  files::writeSolutionMat(dir / "solution.mat", smallSolution());
  const MatFileReader mat(dir / "solution.mat");
  const MatVariable design = mat.read("design");
  ASSERT_NE(design, nullptr);
  EXPECT_EQ(fieldNamesOf(design.get()),
            (std::vector<std::string>{"gear_ratio", "gear_ratio_names", "gear_ratio_free",
                                      "link_lengths", "link_lengths_names", "link_lengths_free"}));
  expectDoubles(fieldOf(design.get(), "gear_ratio"), {1, 1}, {6.0}, "gear_ratio");
  expectTexts(fieldOf(design.get(), "gear_ratio_names"), {1, 1}, {"knee"}, "gear names");
  expectDoubles(fieldOf(design.get(), "link_lengths"), {1, 2}, {0.3, 0.25}, "link_lengths");
  expectTexts(fieldOf(design.get(), "link_lengths_names"), {1, 2}, {"shank", "thigh"}, "links");
  matvar_t* free = fieldOf(design.get(), "link_lengths_free");
  ASSERT_NE(free, nullptr);
  EXPECT_EQ(free->class_type, MAT_C_UINT8);
  EXPECT_TRUE(free->isLogical);
  ASSERT_EQ(dimsOf(free), (std::vector<std::size_t>{1, 2}));
  EXPECT_EQ(static_cast<const std::uint8_t*>(free->data)[0], 0);
  EXPECT_EQ(static_cast<const std::uint8_t*>(free->data)[1], 1);

  const MatVariable motors = mat.read("motors");
  ASSERT_NE(motors, nullptr);
  expectTexts(fieldOf(motors.get(), "names"), {1, 1}, {"knee"}, "motor names");
  expectDoubles(fieldOf(motors.get(), "tau_peak"), {1, 1}, {30.0}, "tau_peak");
  expectDoubles(fieldOf(motors.get(), "omega_c"), {1, 1}, {5.0}, "omega_c");
  expectDoubles(fieldOf(motors.get(), "omega_max"), {1, 1}, {40.0}, "omega_max");
  expectTexts(fieldOf(motors.get(), "braking"), {1, 1}, {"mirrored"}, "braking");
}

TEST(SolutionMat, AbsentValuesAreEmptyOrNaNWithTheSameShapes) {
  SolutionData s = smallSolution();
  s.qdd.clear();  // a file without knots.qdd
  s.tau_coefficients.clear();
  s.gear_ratio.clear();
  s.message.clear();
  const fs::path dir = test::freshDir("mat_absent");
  files::writeSolutionMat(dir / "solution.mat", s);
  const MatFileReader mat(dir / "solution.mat");
  expectDoubles(mat.read("qdd").get(), {3, 2}, std::vector<double>(6, kNaN), "qdd");
  expectDoubles(mat.read("tau_coefficients").get(), {0, 0}, {}, "coefficients");
  const MatVariable design = mat.read("design");
  expectDoubles(fieldOf(design.get(), "gear_ratio"), {1, 0}, {}, "gear_ratio");
  expectTexts(fieldOf(design.get(), "gear_ratio_names"), {1, 0}, {}, "gear names");
  const MatVariable summary = mat.read("summary");
  matvar_t* message = fieldOf(summary.get(), "message");
  ASSERT_NE(message, nullptr);
  EXPECT_EQ(dimsOf(message), (std::vector<std::size_t>{0, 0}));  // MATLAB's ''
}

TEST(SweepMat, OneColumnPerSweepCsvColumnWithTheirNames) {
  const files::SweepTable table = files::readSweepCsv(kSource + "/tests/report/sweep/sweep.csv");
  ASSERT_GE(table.rows.size(), 3u);
  const fs::path dir = test::freshDir("mat_sweep");
  files::writeSweepMat(dir / "sweep.mat", table);
  const MatFileReader mat(dir / "sweep.mat");
  ASSERT_TRUE(mat.open());
  EXPECT_EQ(textOf(mat.read("format").get()), "jumpopt-sweep-mat");
  EXPECT_EQ(textOf(mat.read("parameter").get()), table.parameter);
  EXPECT_EQ(textOf(mat.read("task_fingerprint").get()), table.task_fingerprint);
  expectDoubles(mat.read("points").get(), {1, 1}, {double(table.points)}, "points");
  const std::vector<std::string> columns = {"value",
                                            "status",
                                            "objective",
                                            "energy",
                                            "eta",
                                            "T",
                                            "iterations",
                                            "time_s",
                                            "simulated_apex",
                                            "index",
                                            "predicted_apex",
                                            "simulated_energy",
                                            "start",
                                            "message"};
  expectTexts(mat.read("columns").get(), {1, columns.size()}, columns, "columns");
  // The same names as sweep.csv's header line.
  std::string header;
  for (const std::string& c : columns) header += (header.empty() ? "" : ",") + c;
  EXPECT_NE(test::readFile(kSource + "/tests/report/sweep/sweep.csv").find("\n" + header + "\n"),
            std::string::npos);

  const MatVariable sweep = mat.read("sweep");
  ASSERT_NE(sweep, nullptr);
  EXPECT_EQ(fieldNamesOf(sweep.get()), columns);
  const std::size_t n = table.rows.size();
  std::vector<double> value, eta, iterations, index;
  std::vector<std::string> status, start, message;
  for (const files::SweepRow& r : table.rows) {
    value.push_back(r.value);
    eta.push_back(r.eta);
    iterations.push_back(r.iterations);
    index.push_back(r.index);
    status.push_back(r.status);
    start.push_back(r.start);
    message.push_back(r.message);
  }
  expectDoubles(fieldOf(sweep.get(), "value"), {n, 1}, value, "value");
  expectDoubles(fieldOf(sweep.get(), "eta"), {n, 1}, eta, "eta");
  expectDoubles(fieldOf(sweep.get(), "iterations"), {n, 1}, iterations, "iterations");
  expectDoubles(fieldOf(sweep.get(), "index"), {n, 1}, index, "index");
  expectTexts(fieldOf(sweep.get(), "status"), {n, 1}, status, "status");
  expectTexts(fieldOf(sweep.get(), "start"), {n, 1}, start, "start");
  expectTexts(fieldOf(sweep.get(), "message"), {n, 1}, message, "message");
}

TEST(ExportMat, WritesBesideTheCommittedSolutionAndSweep) {
  const fs::path dir = test::freshDir("mat_export");
  fs::copy_file(kSource + "/tests/report/solution/solution.json", dir / "solution.json");
  fs::copy_file(kSource + "/tests/report/sweep/sweep.csv", dir / "sweep.csv");
  const std::vector<fs::path> written = files::exportMatFiles(dir);
  EXPECT_EQ(written, (std::vector<fs::path>{dir / "solution.mat", dir / "sweep.mat"}));
  const SolutionData json = files::readSolutionJson(dir / "solution.json");
  const MatFileReader mat(dir / "solution.mat");
  const MatVariable q = mat.read("q");
  ASSERT_NE(q, nullptr);
  const std::size_t n = json.t.size();
  ASSERT_EQ(dimsOf(q.get()), (std::vector<std::size_t>{n, json.coordinates.size()}));
  const std::vector<double> values = doublesOf(q.get());
  for (std::size_t c = 0; c < json.coordinates.size(); ++c)
    for (std::size_t k = 0; k < n; ++k)
      EXPECT_EQ(values[c * n + k], json.q.at(json.coordinates[c])[k]) << json.coordinates[c];
  expectTexts(mat.read("coordinates").get(), {1, json.coordinates.size()}, json.coordinates,
              "coordinates");
  // Nothing but the results, the .mat files and the folder's claim (io::FolderLock's
  // .jumpopt.lock, which every jumpopt writer leaves): no temporary file is left behind.
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{".jumpopt.lock", "solution.json", "solution.mat",
                                             "sweep.csv", "sweep.mat"}));
}

TEST(ExportMat, AFolderWithoutResultsIsAnErrorThatSaysWhatItExpected) {
  const fs::path dir = test::freshDir("mat_empty");
  const std::string error = test::errorOf([&] { files::exportMatFiles(dir); });
  EXPECT_NE(error.find(dir.string()), std::string::npos) << error;
  EXPECT_NE(error.find("no solution.json or sweep.csv"), std::string::npos) << error;
  const std::string missing = test::errorOf([&] { files::exportMatFiles(dir / "nowhere"); });
  EXPECT_NE(missing.find("expected a result folder"), std::string::npos) << missing;
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(ExportMat, AnUnreadableSolutionIsTheReadersErrorAndWritesNothing) {
  const fs::path dir = test::freshDir("mat_bad_json");
  std::ofstream(dir / "solution.json") << R"({"format": "jumpopt-search", "version": 1})";
  const std::string error = test::errorOf([&] { files::exportMatFiles(dir); });
  EXPECT_NE(error.find("jumpopt-solution"), std::string::npos) << error;
  EXPECT_FALSE(fs::exists(dir / "solution.mat"));
}

TEST(ExportMat, AnUnwritableFolderThrowsNamingTheFile) {
  const fs::path file = test::freshDir("mat_unwritable") / "missing" / "solution.mat";
  try {
    files::writeSolutionMat(file, smallSolution());
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace jumpopt
