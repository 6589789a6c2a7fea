// One writer per output folder, as the sweep and solve commands use it: a run into a folder
// another process holds fails at once, --overwrite deletes only what a sweep wrote, and
// --resume removes the temporary files a killed run left.
#include <sys/wait.h>
#include <unistd.h>

#include <signal.h>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "../test_support.hpp"
#include "jumpopt/files/sweep_files.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/io/folder_lock.hpp"
#include "jumpopt/study/sweep_runner.hpp"

namespace jumpopt {
namespace {

namespace fs = std::filesystem;
using test::freshDir;
using test::readFile;

const std::string kTask =
    std::string(JUMPOPT_SOURCE_DIR) + "/examples/tasks/single_leg_max_height.yaml";

study::SweepRequest smallSweep() {
  study::SweepSetup setup;
  setup.task_path = kTask;
  setup.vary = "guide_friction=0,1";
  setup.knots = 10;
  setup.no_verify = true;
  return study::prepareSweep(setup);
}

study::SweepRun runInto(const fs::path& dir, study::ExistingSweep existing) {
  study::SweepRunOptions options;
  options.output = dir;
  options.existing = existing;
  options.processes = 1;
  return study::runSweep(smallSweep(), options);
}

void touch(const fs::path& file, const std::string& text = "mine\n") {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
}

TEST(SweepFolder, OverwriteDeletesOnlyWhatASweepWrote) {
  const fs::path dir = freshDir("overwrite");
  // The case: a folder without a sweep whose points/ is the user's.
  const fs::path users[] = {dir / "points" / "photos" / "a.jpg", dir / "points" / "readme.txt",
                            dir / "notes.txt"};
  for (const fs::path& f : users) touch(f);
  ASSERT_EQ(runInto(dir, study::ExistingSweep::Overwrite).table.rows.size(), 2u);
  for (const fs::path& f : users) EXPECT_TRUE(fs::exists(f)) << f;
  ASSERT_TRUE(fs::exists(dir / "points" / study::pointFolderName(0, 0) / "solution.json"));

  // Over an existing sweep: its files go, a user's file inside a point folder keeps the folder.
  const fs::path inside = dir / "points" / study::pointFolderName(1, 1) / "my_plot.png";
  touch(inside);
  touch(dir / "points" / study::pointFolderName(0, 0) / "knots.csv.tmp-Ab12Cd");
  ASSERT_EQ(runInto(dir, study::ExistingSweep::Overwrite).table.rows.size(), 2u);
  for (const fs::path& f : users) EXPECT_TRUE(fs::exists(f)) << f;
  EXPECT_TRUE(fs::exists(inside));
  EXPECT_FALSE(fs::exists(dir / "points" / study::pointFolderName(0, 0) / "knots.csv.tmp-Ab12Cd"));
  EXPECT_EQ(files::readSweepCsv(dir / "sweep.csv").rows.size(), 2u);
  fs::remove_all(dir);
}

TEST(SweepFolder, ResumeRemovesTheTemporaryFilesOfAKilledRun) {
  const fs::path dir = freshDir("resume_temporaries");
  ASSERT_EQ(runInto(dir, study::ExistingSweep::Refuse).table.rows.size(), 2u);
  // What a run killed inside writeFileAtomically leaves: NAME.tmp-XXXXXX beside NAME.
  const fs::path left[] = {dir / "sweep.csv.tmp-q1W2e3", dir / "points" /
                                                             study::pointFolderName(1, 1) /
                                                             "solution.json.tmp-9zY8xW"};
  for (const fs::path& f : left) touch(f, "half a fi");
  touch(dir / "keep.tmp-1");  // not the writer's pattern
  const study::SweepRun resumed = runInto(dir, study::ExistingSweep::Resume);
  EXPECT_EQ(resumed.plan.finished, 2);
  for (const fs::path& f : left) EXPECT_FALSE(fs::exists(f)) << f;
  EXPECT_TRUE(fs::exists(dir / "keep.tmp-1"));
  fs::remove_all(dir);
}

/// A child process holding `dir` (io::FolderLock) until it is sent SIGKILL.
pid_t holdInChild(const fs::path& dir) {
  int ready[2];
  EXPECT_EQ(::pipe(ready), 0);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const io::FolderLock claim = io::FolderLock::claim(dir);
    [[maybe_unused]] const ssize_t w = ::write(ready[1], "1", 1);
    for (;;) ::pause();
  }
  ::close(ready[1]);
  char byte = 0;
  EXPECT_EQ(::read(ready[0], &byte, 1), 1);
  ::close(ready[0]);
  return pid;
}

void endChild(pid_t pid) {
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
}

TEST(SweepFolder, ASecondRunIntoAHeldFolderFailsAtOnceAndWritesNothing) {
  const fs::path dir = freshDir("held_sweep");
  const pid_t holder = holdInChild(dir);
  const std::string error = test::errorOf([&] { runInto(dir, study::ExistingSweep::Refuse); });
  EXPECT_NE(error.find("pid " + std::to_string(holder)), std::string::npos) << error;
  EXPECT_FALSE(fs::exists(dir / "sweep.csv"));
  EXPECT_FALSE(fs::exists(dir / "points"));
  endChild(holder);
  fs::remove_all(dir);
}

TEST(SolveCli, ASecondRunIntoAHeldFolderFailsAtOnceNamingTheFolderAndThePid) {
  const fs::path dir = freshDir("held_solve");
  const fs::path out = dir / "out";
  const pid_t holder = holdInChild(out);
  const test::CliResult r =
      test::runCli("solve '" + kTask + "' --no-report -o '" + out.string() + "'", dir);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find(out.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("another jumpopt run (pid " + std::to_string(holder) + ")"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.out.find("status"), std::string::npos) << "it solved before claiming: " << r.out;
  EXPECT_FALSE(fs::exists(out / "solution.json"));
  endChild(holder);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace jumpopt
