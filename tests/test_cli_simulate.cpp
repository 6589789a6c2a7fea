// `jumpopt simulate` and `jumpopt search` end to end, the result files, and atomic writing.

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "jumpopt/files/format.hpp"
#include "jumpopt/files/simulation_files.hpp"
#include "jumpopt/io/atomic_file.hpp"
#include "jumpopt/io/robot_file.hpp"
#include "jumpopt/sim/grid_search.hpp"
#include "test_support.hpp"

namespace jumpopt {
namespace {

namespace fs = std::filesystem;
using test::CliResult;
using test::freshDir;
using test::readFile;
using test::runCli;

const std::string kSourceDir = JUMPOPT_SOURCE_DIR;
const std::string kCli = JUMPOPT_CLI;
const std::string kLeg = kSourceDir + "/robots/single_dof_leg.yaml";

std::string firstLine(const std::string& text) { return text.substr(0, text.find('\n')); }

/// The header of a result CSV: the line after its format line (files::csvFormatLine()).
std::string headerLine(const std::string& csv, files::Format format) {
  EXPECT_EQ(firstLine(csv) + "\n", files::csvFormatLine(format));
  return firstLine(csv.substr(csv.find('\n') + 1));
}

TEST(CliSimulate, SingleLegToApex) {
  const fs::path dir = freshDir("simulate");
  const fs::path out = dir / "result";
  const CliResult r =
      runCli("simulate '" + kLeg + "' --p 0.0775 --z1 0.03 -o '" + out.string() + "'", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("status: completed"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("take-off: t ="), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ballistic apex"), std::string::npos) << r.out;
  ASSERT_TRUE(fs::exists(out / "simulation.csv"));
  ASSERT_TRUE(fs::exists(out / "simulation.json"));
  for (const auto& entry : fs::directory_iterator(out))  // no temporary file left behind
    EXPECT_EQ(entry.path().string().find(".tmp-"), std::string::npos) << entry.path();

  const std::string csv = readFile(out / "simulation.csv");
  const std::string header = headerLine(csv, files::kSimulationCsv);
  for (const std::string column : {"t [s]", "phase", "q.z [m]", "q.hip [rad]", "qd.hip [rad/s]",
                                   "qd.z [m/s]", "tau.hip [N m]", "foot.fx [N]", "foot.fz [N]",
                                   "guide.body.x [N]", "kinetic [J]", "potential [J]", "total [J]"})
    EXPECT_NE(header.find(column), std::string::npos) << column << " missing from: " << header;
  EXPECT_GT(std::count(csv.begin(), csv.end(), '\n'), 10);

  const nlohmann::json json = nlohmann::json::parse(readFile(out / "simulation.json"));
  EXPECT_EQ(json["status"], "completed");
  EXPECT_EQ(json["units"]["time"], "s");
  EXPECT_EQ(json["units"]["history"]["q.hip"], "rad");
  ASSERT_GE(json["phases"].size(), 2u);
  EXPECT_EQ(json["phases"][0]["kind"], "stance");
  EXPECT_EQ(json["phases"][1]["kind"], "flight");
  const double take_off = json["take_off"]["time"];
  EXPECT_GT(take_off, 0.05);
  EXPECT_LT(take_off, 0.2);
  const double body = json["apex"]["body"];
  const double ballistic_com = json["apex"]["ballistic_com"];
  EXPECT_GT(body, 0.5);
  // Without friction the CoM is ballistic: the simulated CoM apex is the ballistic one.
  EXPECT_NEAR(static_cast<double>(json["apex"]["com"]), ballistic_com, 1e-6);
  EXPECT_GT(static_cast<double>(json["phases"][0]["motor_energy"]["hip"]), 0.0);
  EXPECT_EQ(json["history"]["t"].size(), json["history"]["q.z"].size());
  EXPECT_FALSE(json["events"].empty());
}

TEST(CliSimulate, TorqueFileAndOptions) {
  const fs::path dir = freshDir("simulate_torque");
  const fs::path torque = dir / "torque.csv";
  // +hip torque pushes the leg straight (a negative one would fold it and drop the body).
  std::ofstream(torque) << "t [s],tau.hip [N m]\n0,10\n0.05,10\n0.1,5\n";
  const CliResult r =
      runCli("simulate '" + kLeg + "' --torque '" + torque.string() +
                 "' --q 0,0.05,-1.0,2.7 --until time:0.15 --flight pd -o '" + dir.string() + "'",
             dir);
  // --q puts the foot where it is: here 2 cm above the ground, so the leg starts in flight,
  // lands, and then pushes with the sampled torque (its clock restarts at the touch-down).
  EXPECT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("sampled torque"), std::string::npos) << r.out;
  const nlohmann::json json = nlohmann::json::parse(readFile(dir / "simulation.json"));
  ASSERT_GE(json["phases"].size(), 2u);
  EXPECT_EQ(json["phases"][0]["kind"], "flight");
  EXPECT_EQ(json["phases"][1]["kind"], "stance");
  EXPECT_EQ(json["events"][0]["kind"], "touch-down");

  // A foot below the ground is refused.
  const CliResult below =
      runCli("simulate '" + kLeg + "' --q 0,0.03,-1.0,2.7 -o '" + dir.string() + "'", dir);
  EXPECT_EQ(below.exit_code, 1);
  EXPECT_NE(below.err.find("below the ground"), std::string::npos) << below.err;
}

TEST(CliSimulate, BadArguments) {
  const fs::path dir = freshDir("simulate_bad");
  auto expectFailure = [&](const std::string& arguments, const std::string& message) {
    const CliResult r = runCli(arguments, dir);
    EXPECT_NE(r.exit_code, 0) << arguments;
    EXPECT_NE(r.err.find(message), std::string::npos) << arguments << "\n" << r.err;
  };
  expectFailure("simulate /no/such/robot.yaml", "cannot open");
  expectFailure("simulate '" + kLeg + "' --until never", "--until");
  expectFailure("simulate '" + kLeg + "' --until jumps:0", "jumps:N");
  expectFailure("simulate '" + kLeg + "' --q 1,2", "--q: expected 4 values");
  expectFailure("simulate '" + kLeg + "' --q ''",
                "--q: expected 4 values (x, z, hip, knee), got 0");  // not the default posture
  expectFailure("simulate '" + kLeg + "' --p 0.5 --z1 0.03", "no start posture");
  expectFailure("simulate '" + kLeg + "' --flight maybe", "--flight");
  expectFailure("simulate '" + kLeg + "' --torque /no/such/torque.csv",
                "cannot open the torque file");
  expectFailure("simulate '" + kLeg + "' --rtol abc", "rtol");
  expectFailure("simulate '" + kLeg + "' --friction -1", "--friction");
  const fs::path torque = dir / "bad_torque.csv";
  std::ofstream(torque) << "t,tau\n0,1\n0,2\n";
  expectFailure("simulate '" + kLeg + "' --torque '" + torque.string() + "'", "increase strictly");
  expectFailure("simulate '" + kLeg + "' --flight pd --kp nan",
                "--kp: expected a finite gain >= 0, got nan");
  expectFailure("simulate '" + kLeg + "' --flight pd --kd -1",
                "--kd: expected a finite gain >= 0, got -1");
  // A robot without a free body z cannot be placed by --p/--z1 (the error named "grid search").
  const fs::path pinned = dir / "pinned.yaml";
  {
    std::ifstream in(kLeg);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string free_z = "z: {mode: free, friction: 0.0}";
    ASSERT_NE(text.find(free_z), std::string::npos);
    text.replace(text.find(free_z), free_z.size(), "z: {mode: fixed, value: 0.3}");
    std::ofstream(pinned) << text;
  }
  expectFailure("simulate '" + pinned.string() + "'",
                pinned.string() + ": body.coordinates.z: the start posture from --p/--z1");
  const fs::path word = dir / "word_torque.csv";
  std::ofstream(word) << "t,tau\n0,abc\n";
  expectFailure("simulate '" + kLeg + "' --torque '" + word.string() + "'",
                word.string() + ": line 2: expected a finite number, got 'abc'");
}

TEST(CliSearch, BadRangesAndSeedsAreNamedOnce) {
  const fs::path dir = freshDir("search_bad");
  const CliResult range =
      runCli("search '" + kLeg + "' --p 0.1:0.05:0.025 -o '" + dir.string() + "'", dir);
  EXPECT_EQ(range.exit_code, 1);
  EXPECT_NE(range.err.find("error: --p: expected start <= stop"), std::string::npos) << range.err;
  // Without --seed the default seed is the single leg's: the error says so and what to give.
  const CliResult seed =
      runCli("search '" + kSourceDir + "/robots/biped.yaml' -o '" + dir.string() + "'", dir);
  EXPECT_EQ(seed.exit_code, 1);
  EXPECT_NE(seed.err.find("give --seed with 4 joint angles"), std::string::npos) << seed.err;
}

TEST(CliSearch, SmallGrid) {
  const fs::path dir = freshDir("search");
  const CliResult r = runCli("search '" + kLeg +
                                 "' --p 0.05:0.10:0.025 --z1 0.03:0.43:0.2 "
                                 "--threads 2 -o '" +
                                 dir.string() + "'",
                             dir);
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("refined optimum: h_max"), std::string::npos) << r.out;
  const std::string csv = readFile(dir / "search.csv");
  const std::string header = headerLine(csv, files::kSearchCsv);
  EXPECT_EQ(header.rfind("p [m],z1 [m],feasible,h_max_com [m]", 0), 0u) << header;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 2 + 3 * 3);  // infeasible rows kept
  EXPECT_NE(csv.find("inverse kinematics"), std::string::npos);    // z1 = 0.43 > 2 l
  const nlohmann::json json = nlohmann::json::parse(readFile(dir / "search.json"));
  EXPECT_EQ(json["search"]["points"], 9);
  EXPECT_TRUE(json["search"]["refined"]["feasible"]);

  const CliResult bad =
      runCli("search '" + kLeg + "' --p 0.1:0.0:0.01 -o '" + dir.string() + "'", dir);
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("--p"), std::string::npos) << bad.err;
}

// --- result files ------------------------------------------------------------------------------

TEST(AtomicFile, WritesWholeFiles) {
  const fs::path dir = freshDir("atomic");
  const fs::path path = dir / "a.txt";
  io::writeFileAtomically(path, "first");
  io::writeFileAtomically(path, "second");
  EXPECT_EQ(readFile(path), "second");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

TEST(AtomicFile, UnwritableDirectoryLeavesNothing) {
  const fs::path dir = freshDir("atomic_readonly");
  const fs::path path = dir / "result.csv";
  fs::permissions(dir, fs::perms::owner_read | fs::perms::owner_exec);
  // As root, directory permissions are not enforced: use a directory nobody can create files
  // in instead (/proc).
  const bool enforced = ::access(dir.c_str(), W_OK) != 0;
  const fs::path target = enforced ? path : fs::path("/proc/self/jumpopt_result.csv");
  try {
    io::writeFileAtomically(target, "content");
    ADD_FAILURE() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(target.string()), std::string::npos) << e.what();
  }
  fs::permissions(dir, fs::perms::owner_all);
  EXPECT_FALSE(fs::exists(target));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 0);
  // A missing directory, too.
  EXPECT_THROW(io::writeFileAtomically(dir / "missing" / "x.json", "{}"), std::runtime_error);
}

TEST(AtomicFile, FailedRenameLeavesNoTemporary) {
  // The target is a non-empty directory: the data is written, but the final rename fails.
  const fs::path dir = freshDir("atomic_rename");
  const fs::path target = dir / "taken";
  fs::create_directories(target / "inside");
  EXPECT_THROW(io::writeFileAtomically(target, "content"), std::runtime_error);
  EXPECT_TRUE(fs::is_directory(target));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

TEST(TrajectoryIo, CsvMatchesTheHistory) {
  const Model model = loadRobotFile(kLeg);
  sim::JumpSearchOptions o;
  const sim::StartPosture posture = sim::startPosture(model, 0.0775, 0.03, o);
  ASSERT_TRUE(posture.ok);
  const sim::MaxTorque push(model, sim::pushDirections(model, posture.state, {0}));
  const sim::ZeroTorque off(model);
  sim::SimulationOptions options;
  options.stop = sim::StopAt::TakeOff;
  const sim::SimulationResult result = sim::simulate(model, posture.state, {0}, push, off, options);
  ASSERT_TRUE(result.ok()) << result.message;
  ASSERT_NE(files::takeOffPhase(result), nullptr);
  const std::string csv = files::simulationCsv(model, result);
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')),
            2 + result.history.size());
  const std::vector<files::Column> columns = files::historyColumns(model);
  const std::string header = headerLine(csv, files::kSimulationCsv);
  EXPECT_EQ(static_cast<std::size_t>(std::count(header.begin(), header.end(), ',')) + 1,
            columns.size());
  const nlohmann::json json = nlohmann::json::parse(files::simulationJson(model, result));
  EXPECT_EQ(json["history"].size(), columns.size());
  EXPECT_EQ(json["take_off"]["time"], result.events.back().time);
}

}  // namespace
}  // namespace jumpopt
