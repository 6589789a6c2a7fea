// The report page rendered by headless Chromium (Debian's `chromium`, see
// shared/DEPENDENCIES.md): the page's own self-check (drawn pixels of the animation canvas and of
// every figure, read back in the browser) must pass, and its screenshot must not be blank.

#include <sys/wait.h>

#include <cstdint>
#include <filesystem>
#include <regex>
#include <string>

#include <gtest/gtest.h>

#include "jumpopt/report/report.hpp"
#include "report/report_test_support.hpp"

namespace jr = jumpopt::report;
using jr::testing::readFile;
using jr::testing::run;

namespace {

const std::string kChromium = JUMPOPT_CHROMIUM;

/// Runs headless Chromium on `page` with a fresh profile; `mode` is "--dump-dom" or
/// "--screenshot=FILE". stdout goes to `out`.
int chromium(const std::filesystem::path& page, const std::string& mode,
             const std::filesystem::path& profile, const std::filesystem::path& out) {
  std::filesystem::remove_all(profile);
  std::filesystem::create_directories(profile);
  const std::string command =
      "timeout 120 " + kChromium +
      " --headless --no-sandbox --disable-gpu --no-first-run --disable-background-networking"
      " --disable-component-update --disable-sync --hide-scrollbars --virtual-time-budget=5000"
      " --user-data-dir=" +
      profile.string() + " --window-size=1280,1800 " + mode + " file://" +
      std::filesystem::absolute(page).string() + " > " + out.string() + " 2> " + out.string() +
      ".stderr";
  return run(command);
}

std::uint32_t bigEndian(const std::string& bytes, std::size_t at) {
  return (std::uint32_t(std::uint8_t(bytes[at])) << 24) |
         (std::uint32_t(std::uint8_t(bytes[at + 1])) << 16) |
         (std::uint32_t(std::uint8_t(bytes[at + 2])) << 8) |
         std::uint32_t(std::uint8_t(bytes[at + 3]));
}

class ReportInBrowser : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = jr::testing::fullResultFolder("report_browser");
    ASSERT_FALSE(dir_.empty());
    jr::writeReport(dir_);
  }
  static void TearDownTestSuite() { std::filesystem::remove_all(dir_); }
  static inline std::filesystem::path dir_;
};

}  // namespace

TEST_F(ReportInBrowser, FiguresAndAnimationAreDrawn) {
  ASSERT_FALSE(kChromium.empty()) << "chromium not found: install it (apt-get install chromium, "
                                     "or run scripts/setup.sh)";
  const std::filesystem::path dom = dir_ / "dom.html";
  ASSERT_EQ(chromium(dir_ / "report.html", "--dump-dom", dir_ / "profile", dom), 0)
      << readFile(dom.string() + ".stderr");
  const std::string html = readFile(dom);
  std::smatch match;
  ASSERT_TRUE(std::regex_search(html, match, std::regex("data-selfcheck=\"([^\"]*)\"")))
      << "the page's script did not run (no self-check in the DOM)";
  const std::string status = match[1];
  EXPECT_EQ(status.rfind("ok", 0), 0u) << status;
  // Every figure loaded and has ink; the canvas has a drawn robot.
  std::smatch counts;
  ASSERT_TRUE(
      std::regex_search(status, counts, std::regex("figures (\\d+)/(\\d+) \\| canvas (\\d+) px")))
      << status;
  EXPECT_EQ(counts[1], counts[2]) << status;
  EXPECT_GE(std::stoi(counts[2]), 8) << status;
  EXPECT_GT(std::stoi(counts[3]), 1000) << status;
}

TEST_F(ReportInBrowser, ScreenshotIsNotBlank) {
  ASSERT_FALSE(kChromium.empty()) << "chromium not found: install it (apt-get install chromium)";
  const std::filesystem::path shot = dir_ / "screenshot.png";
  ASSERT_EQ(chromium(dir_ / "report.html", "--screenshot=" + shot.string(), dir_ / "profile2",
                     dir_ / "shot.log"),
            0)
      << readFile((dir_ / "shot.log").string() + ".stderr");
  const std::string png = readFile(shot);
  ASSERT_GT(png.size(), 33u) << "no screenshot";
  ASSERT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(bigEndian(png, 16), 1280u);  // IHDR width
  EXPECT_EQ(bigEndian(png, 20), 1800u);  // IHDR height
  // A blank page of this size compresses to a few kilobytes; the report's tables, canvas and
  // figures to hundreds.
  EXPECT_GT(png.size(), 100000u) << "the screenshot looks blank (" << png.size() << " bytes)";
}

TEST(GaitReportInBrowser, FollowingCameraAndGroundAreDrawn) {
  // The 50-cycle gait: the camera follows the robot over the ground profile (the page's script
  // draws both; an error in it leaves no self-check, a blank view fails it).
  ASSERT_FALSE(kChromium.empty()) << "chromium not found: install it (apt-get install chromium)";
  const std::filesystem::path dir = jr::testing::scratch("report_browser_gait");
  const std::string log = (dir / "solve.log").string();
  ASSERT_EQ(run(std::string(JUMPOPT_CLI) + " solve " + JUMPOPT_SOURCE_DIR +
                "/examples/tasks/two_dof_leg_gait.yaml -o " + dir.string() + " > " + log + " 2>&1"),
            0)
      << readFile(log);
  ASSERT_NE(readFile(dir / "report.html").find("\"follow\":true"), std::string::npos);
  const std::filesystem::path dom = dir / "dom.html";
  ASSERT_EQ(chromium(dir / "report.html", "--dump-dom", dir / "profile", dom), 0)
      << readFile(dom.string() + ".stderr");
  const std::string html = readFile(dom);
  std::smatch match;
  ASSERT_TRUE(std::regex_search(html, match, std::regex("data-selfcheck=\"([^\"]*)\"")))
      << "the page's script did not run (no self-check in the DOM)";
  const std::string status = match[1];
  EXPECT_EQ(status.rfind("ok", 0), 0u) << status;
  std::smatch counts;
  ASSERT_TRUE(
      std::regex_search(status, counts, std::regex("figures (\\d+)/(\\d+) \\| canvas (\\d+) px")))
      << status;
  EXPECT_EQ(counts[1], counts[2]) << status;
  EXPECT_GT(std::stoi(counts[3]), 1000) << status;
  std::filesystem::remove_all(dir);
}
