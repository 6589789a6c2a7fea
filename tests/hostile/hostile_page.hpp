#pragma once
// What the hostile-name tests check on a written report: the page in headless Chromium (its own
// self-check) and the page and figures as text (no <script> but the page's own, SVGs that are
// well-formed XML).

#include <cstdlib>
#include <filesystem>
#include <regex>
#include <string>

#include <gtest/gtest.h>

#include "hostile/hostile_corpus.hpp"
#include "report/report_test_support.hpp"

namespace jumpopt::hostile {

namespace fs = std::filesystem;

/// The page's self-check status in headless Chromium ("ok | figures ..." when it passes).
inline std::string selfCheck(const fs::path& page) {
  const std::string chromium = JUMPOPT_CHROMIUM;
  if (chromium.empty()) return "chromium not found (apt-get install chromium)";
  const fs::path profile = page.parent_path() / "profile";
  const fs::path dom = page.parent_path() / "dom.html";
  fs::remove_all(profile);
  fs::create_directories(profile);
  const std::string command =
      "timeout 120 " + chromium +
      " --headless --no-sandbox --disable-gpu --no-first-run --disable-background-networking"
      " --disable-component-update --disable-sync --virtual-time-budget=5000 --user-data-dir=" +
      shellWord(profile.string()) + " --dump-dom " +
      shellWord("file://" + fs::absolute(page).string() + "?paused") + " > " +
      shellWord(dom.string()) + " 2>/dev/null";
  if (std::system(command.c_str()) != 0) return "chromium failed";
  std::smatch match;
  const std::string html = readText(dom);
  if (!std::regex_search(html, match, std::regex("data-selfcheck=\"([^\"]*)\"")))
    return "the page's script did not run";
  return match[1];
}

/// Checks what a written page and its figures hold: the page's own two <script> elements and
/// no other, every SVG well-formed XML without a script.
inline void expectInertPage(const fs::path& dir) {
  const std::string html = readText(dir / "report.html");
  ASSERT_FALSE(html.empty()) << dir;
  std::size_t scripts = 0;
  for (std::size_t at = html.find("<script"); at != std::string::npos;
       at = html.find("<script", at + 1))
    ++scripts;
  EXPECT_EQ(scripts, 2u) << "a name opened a <script> element in " << dir;
  for (const auto& entry : fs::directory_iterator(dir / "figures")) {
    if (entry.path().extension() != ".svg") continue;
    const std::string svg = readText(entry.path());
    std::string error, text;
    EXPECT_TRUE(report::testing::wellFormedXml(svg, error, text)) << entry.path() << ": " << error;
    EXPECT_EQ(svg.find("<script"), std::string::npos) << entry.path();
  }
}

}  // namespace jumpopt::hostile
