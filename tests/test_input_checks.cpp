// Inputs that used to be accepted or reported by the wrong name (issue 24, "also found"): zero
// gravity, a huge body mass, an output path that is a file, result files of the wrong JSON
// shape, invalid UTF-8 in a path written to JSON, an unknown command, contradictory options, and
// a solution's torque.csv given to `simulate --torque`.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "jumpopt/files/format.hpp"
#include "jumpopt/files/simulation_files.hpp"
#include "jumpopt/files/solution_data.hpp"
#include "jumpopt/files/torque_samples.hpp"
#include "jumpopt/io/atomic_file.hpp"
#include "jumpopt/io/output_folder.hpp"
#include "jumpopt/io/robot_file.hpp"
#include "test_support.hpp"

namespace jumpopt {
namespace {

namespace fs = std::filesystem;
using test::CliResult;
using test::errorOf;
using test::freshDir;
using test::readFile;
using test::runCli;

const std::string kSourceDir = JUMPOPT_SOURCE_DIR;
const std::string kLeg = kSourceDir + "/robots/single_dof_leg.yaml";

/// The single leg's robot file with `from` (which must occur) replaced by `to`.
std::string legWith(const std::string& from, const std::string& to) {
  std::string text = readFile(kLeg);
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

void expectContains(const std::string& text, const std::string& piece) {
  EXPECT_NE(text.find(piece), std::string::npos) << "'" << piece << "' not in: " << text;
}

// --- gravity ------------------------------------------------------------------------------------

TEST(Gravity, ZeroNegativeAndNotANumberAreRefusedNamingTheField) {
  // Zero gravity used to pass and then fail inside IPOPT with a NaN gradient.
  for (const std::string value : {"0", "-9.81", "0.0e5", ".nan", "-0"}) {
    const std::string e =
        errorOf([&] { parseRobot(legWith("gravity: 9.81", "gravity: " + value), "leg.yaml"); });
    expectContains(e, "leg.yaml: gravity: expected ");
    expectContains(e, "gravity");
  }
  EXPECT_EQ(parseRobot(legWith("gravity: 9.81", "gravity: 1.62"), "leg.yaml").gravity, 1.62);
}

TEST(Gravity, ModelCheckFails) {
  const fs::path dir = freshDir("gravity_cli");
  io::writeFileAtomically(dir / "zero.yaml", legWith("gravity: 9.81", "gravity: 0"));
  const CliResult r = runCli("model check '" + (dir / "zero.yaml").string() + "'", dir);
  EXPECT_EQ(r.exit_code, 1) << r.out;
  expectContains(r.err, "zero.yaml: gravity: expected the magnitude of gravity, a number > 0");
}

// --- the mass matrix's messages -----------------------------------------------------------------

TEST(MassMatrix, AHugeBodyMassIsReportedAsSuchNotAsAJointWithoutMass) {
  // 1e15 kg puts the joints' entries 1e-17 below the body's: a scale problem, and the message
  // must say so (it used to say "joints[1] moves no mass", which is false).
  const std::string e =
      errorOf([&] { parseRobot(legWith("mass: 0.88", "mass: 1e15"), "huge.yaml"); });
  expectContains(e, "huge.yaml: joints[");
  expectContains(e, "too far apart for double precision");
  expectContains(e, "body.coordinates.");
  EXPECT_EQ(e.find("moves no mass"), std::string::npos) << e;
  // A heavy but representable body is accepted (entries 1e-8 apart).
  EXPECT_NO_THROW(parseRobot(legWith("mass: 0.88", "mass: 1e5"), "heavy.yaml"));
}

// --- the output folder --------------------------------------------------------------------------

TEST(OutputFolder, AFileIsNamedAsSuch) {
  const fs::path dir = freshDir("output_folder");
  const fs::path file = dir / "a_file";
  io::writeFileAtomically(file, "not a folder\n");
  expectContains(errorOf([&] { io::createOutputFolder(file); }),
                 "output folder '" + file.string() + "' is a file");
  expectContains(errorOf([&] { io::createOutputFolder(file / "sub"); }),
                 "output folder '" + (file / "sub").string() + "' cannot be created: '" +
                     file.string() + "' is a file");
  io::createOutputFolder(dir / "new" / "nested");
  EXPECT_TRUE(fs::is_directory(dir / "new" / "nested"));
  io::createOutputFolder(dir / "new" / "nested");  // a folder already: nothing to do

  // Through the CLI: not a raw "filesystem error".
  const CliResult r = runCli("simulate '" + kLeg + "' --no-report -o '" + file.string() + "'", dir);
  EXPECT_EQ(r.exit_code, 1);
  expectContains(r.err, "output folder '" + file.string() + "' is a file");
  EXPECT_EQ(r.err.find("filesystem error"), std::string::npos) << r.err;
}

// --- result files of the wrong shape ------------------------------------------------------------

/// A simulation folder written by the CLI.
fs::path simulatedFolder(const std::string& name) {
  const fs::path dir = freshDir(name);
  const CliResult r = runCli("simulate '" + kLeg + "' --no-report -o '" + dir.string() + "'", dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return dir;
}

TEST(JsonReaders, AnObjectOfTheWrongTypeIsNamed) {
  const fs::path dir = simulatedFolder("json_shapes");
  const fs::path file = dir / "simulation.json";
  const nlohmann::json good = nlohmann::json::parse(readFile(file));
  // Each of these used to read as "absent": the wrong type must be an error naming the field.
  for (const nlohmann::json& bad :
       {nlohmann::json(3), nlohmann::json("text"), nlohmann::json::array({1, 2})}) {
    nlohmann::json doc = good;
    doc["apex"] = bad;
    io::writeFileAtomically(file, doc.dump());
    expectContains(errorOf([&] { files::readSimulationJson(file); }),
                   file.string() + ": apex: expected an object");
  }
  nlohmann::json doc = good;
  doc["phases"][0] = 7;
  io::writeFileAtomically(file, doc.dump());
  expectContains(errorOf([&] { files::readSimulationJson(file); }),
                 file.string() + ": phases[0]: expected an object");
}

TEST(JsonReaders, ASolutionSummaryThatIsNotAnObject) {
  const fs::path dir = freshDir("json_summary");
  const fs::path file = dir / "solution.json";
  io::writeFileAtomically(file, R"({"format": "jumpopt-solution", "version": 1, "summary": [],
    "coordinates": ["z"], "actuators": [], "knots": {"t": [0], "q": {"z": [0]}}})");
  expectContains(errorOf([&] { files::readSolutionJson(file); }),
                 file.string() + ": summary: expected an object");
}

// --- bytes that are not UTF-8 in a path that reaches JSON ---------------------------------------

TEST(InvalidUtf8, ARobotPathIsWrittenWithReplacementNotAFailureAfterTheWork) {
  // search.json records the robot file's path; a path with the byte 0xFF used to end the search,
  // after all its work, with nlohmann's type_error.316. The path is written with U+FFFD.
  const fs::path dir = freshDir("utf8_path");
  const fs::path robot = dir / "leg\xff.yaml";
  io::writeFileAtomically(robot, readFile(kLeg));
  const CliResult r = runCli("search '" + robot.string() +
                                 "' --p 0.07:0.08:0.01 --z1 0.03:0.04:0.01 --no-report -o '" +
                                 (dir / "out").string() + "'",
                             dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json json = nlohmann::json::parse(readFile(dir / "out" / "search.json"));
  expectContains(json["robot_file"].get<std::string>(), "leg\xef\xbf\xbd.yaml");  // U+FFFD
}

// --- the command line ---------------------------------------------------------------------------

TEST(CommandLine, AnUnknownCommandIsNamedWithTheValidOnes) {
  const fs::path dir = freshDir("cli_unknown");
  const CliResult r = runCli("bogus", dir);
  EXPECT_EQ(r.exit_code, 2);
  expectContains(r.err, "unknown command 'bogus' for jumpopt; the commands are: model, simulate");
  expectContains(r.err, "solve, sweep");
  const CliResult model = runCli("model bogus", dir);
  EXPECT_EQ(model.exit_code, 2);
  expectContains(model.err, "unknown command 'bogus' for jumpopt model; the commands are:");
  expectContains(model.err, "check");
  // A command that needs no subcommand still takes its positional arguments.
  EXPECT_EQ(runCli("model check '" + kLeg + "'", dir).exit_code, 0);
}

TEST(CommandLine, ContradictoryOptionsAreUsageErrors) {
  const fs::path dir = freshDir("cli_conflicts");
  const std::string task = "'" + kSourceDir + "/examples/tasks/single_leg_max_height.yaml'";
  const std::string out = " -o '" + (dir / "out").string() + "'";
  const std::pair<std::string, std::string> cases[] = {
      {"sweep " + task + " --vary knots=10,12 --resume --overwrite", "--overwrite"},
      {"sweep " + task + " --vary knots=10,12 --cold --primal-warm-start", "--primal-warm-start"},
      {"sweep " + task + " --vary knots=10,12 --retry-failed", "--resume"},
      {"sweep " + task + " --vary knots=10,12 --no-verify --simulation-files",
       "--simulation-files"},
      {"solve " + task + " --threads 2 --processes 2", "--threads"},
      {"solve " + task + " --threads 2", "--processes"},
      {"solve " + task + " --set knots=10 --set knots=12", "--set knots=10"},
      {"solve " + task + " --knots 10 --set knots=12", "already given by --knots"},
      {"solve " + task + " --friction 1 --set guide_friction=2", "already given by --friction"},
      {"sweep " + task + " --vary knots=10,12 --knots 10", "--vary: varies knots"},
      {"sweep " + task + " --vary knots=10,12 --set knots=12", "already given by --vary"},
      {"simulate '" + kLeg + "' --q 0,0.05,-1,2.7 --p 0.07", "--p"},
      {"simulate '" + kLeg + "' --q 0,0.05,-1,2.7 --seed -1,2.7", "--seed"},
      {"simulate '" + kLeg + "' --kp 5", "--flight pd"},
      {"simulate '" + kLeg + "' --until time:0.1 --time-limit 1", "--until time:T"},
      {"model export '" + kLeg + "' --urdf --slope 10", "--slope requires --mjcf"},
  };
  for (const auto& [arguments, named] : cases) {
    const CliResult r = runCli(arguments + out, dir);
    EXPECT_EQ(r.exit_code, 2) << arguments << "\n" << r.err;
    expectContains(r.err, named);
    EXPECT_FALSE(fs::exists(dir / "out")) << arguments << ": ran";
  }
  // Each option alone (or with its partner) is accepted: the conflict is the pair.
  const CliResult pd = runCli("simulate '" + kLeg + "' --flight pd --kp 5 --no-report" + out, dir);
  EXPECT_EQ(pd.exit_code, 0) << pd.err;
}

// --- simulate --torque: samples and a solution's polynomial -------------------------------------

TEST(TorqueFiles, SamplesWithTheirFormatLineAndWithoutOne) {
  const fs::path dir = freshDir("torque_formats");
  const std::string samples = "t [s],tau.hip [N m]\n0,1\n0.1,2\n";
  io::writeFileAtomically(dir / "plain.csv", samples);
  io::writeFileAtomically(dir / "lined.csv",
                          files::csvFormatLine(files::kTorqueSamplesCsv) + samples);
  const files::TorqueSamples plain = files::readTorqueSamplesCsv(dir / "plain.csv", 1);
  const files::TorqueSamples lined = files::readTorqueSamplesCsv(dir / "lined.csv", 1);
  EXPECT_EQ(plain.times, lined.times);
  EXPECT_EQ(plain.torque, lined.torque);
  // Another format's line is refused by the samples reader, saying what it expected.
  io::writeFileAtomically(dir / "other.csv", files::csvFormatLine(files::kKnotsCsv) + samples);
  expectContains(errorOf([&] { files::readTorqueSamplesCsv(dir / "other.csv", 1); }),
                 "line 1: expected a jumpopt-torque-samples file");
}

TEST(TorqueFiles, SimulateReadsASolutionsTorquePolynomial) {
  // A solution's torque.csv (as files::torqueCsv writes it): 10 N m held, for the single leg.
  const fs::path dir = freshDir("torque_polynomial");
  const fs::path torque = dir / "torque.csv";
  io::writeFileAtomically(torque, files::csvFormatLine(files::kTorqueCsv) +
                                      "# tau(t) = sum_i c_i (t / T)^i, T = 0.1 s\n"
                                      "actuator,c0 [N m],c1 [N m]\nhip,10,0\n");
  const CliResult r = runCli("simulate '" + kLeg + "' --torque '" + torque.string() +
                                 "' --until time:0.05 --no-report -o '" + dir.string() + "'",
                             dir);
  // It used to fail with "expected a header with 2 columns".
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  expectContains(r.out, "polynomial torque of order 1");
  // Its actuators must be the robot's.
  io::writeFileAtomically(torque, files::csvFormatLine(files::kTorqueCsv) +
                                      "# tau(t) = sum_i c_i (t / T)^i, T = 0.1 s\n"
                                      "actuator,c0 [N m]\nknee,10\n");
  const CliResult wrong = runCli("simulate '" + kLeg + "' --torque '" + torque.string() +
                                     "' --no-report -o '" + dir.string() + "'",
                                 dir);
  EXPECT_EQ(wrong.exit_code, 1);
  expectContains(wrong.err, torque.string() + ": actuator: no row for the actuator 'hip'");
}

}  // namespace
}  // namespace jumpopt
