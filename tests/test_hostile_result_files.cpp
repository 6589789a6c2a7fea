// Result files are untrusted input (issue 24, item 1): `jumpopt report DIR` reads
// solution.json, simulation.json, search.json, sweep.csv and mujoco.csv that may come from
// someone else. Hand-crafted files with hostile names and texts: a name the validator rejects
// fails the report with an error naming the file and the field; an allowed name and any free
// text (a status, a message, an event's kind) is drawn, escaped, on a page whose self-check
// passes, and no payload runs (the sentinel $S never appears).

#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "hostile/hostile_corpus.hpp"
#include "hostile/hostile_page.hpp"
#include "report/report_test_support.hpp"

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;
using jumpopt::hostile::rawControlIn;
using jumpopt::hostile::readText;
using jumpopt::hostile::writeText;

namespace {

const std::string kSource = JUMPOPT_SOURCE_DIR;

/// The names every rejected-name case is tried with: a gnuplot command after a line break and a
/// terminal escape sequence.
const std::vector<std::string> kRejected = {"hip\n!touch $S", "\x1b]0;owned\x07\x1b[2J"};

/// Every string and key of `value` that `renames` lists, renamed.
json renamed(const json& value, const std::map<std::string, std::string>& renames) {
  const auto name = [&](const std::string& s) {
    const auto it = renames.find(s);
    return it == renames.end() ? s : it->second;
  };
  if (value.is_string()) return name(value.get<std::string>());
  if (value.is_array()) {
    json out = json::array();
    for (const json& item : value) out.push_back(renamed(item, renames));
    return out;
  }
  if (!value.is_object()) return value;
  json out = json::object();
  for (const auto& [key, item] : value.items()) out[name(key)] = renamed(item, renames);
  return out;
}

class HostileResultFiles : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = jumpopt::report::testing::scratch("hostile_results");
    sentinel_ = dir_ / "SENTINEL";
    const std::string robot = kSource + "/robots/single_dof_leg.yaml";
    ASSERT_EQ(run({"simulate", robot, "--p", "0.0775", "--z1", "0.03", "--until", "apex",
                   "--no-report", "-o", "base"})
                  .exit_code,
              0);
    ASSERT_EQ(run({"search", robot, "--p", "0.06:0.08:0.02", "--z1", "0.03:0.05:0.02",
                   "--no-report", "-o", "base_search"})
                  .exit_code,
              0);
    solution_ = json::parse(readText(kSource + "/tests/report/solution/solution.json"));
    simulation_ = json::parse(readText(dir_ / "base" / "simulation.json"));
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  void TearDown() override { EXPECT_FALSE(fs::exists(sentinel_)) << "a result file ran a command"; }

  static jumpopt::hostile::Run run(const std::vector<std::string>& args) {
    jumpopt::hostile::Run r = jumpopt::hostile::runJumpopt(args, dir_, sentinel_);
    EXPECT_EQ(rawControlIn(r.out), "") << "raw control byte on stdout";
    EXPECT_EQ(rawControlIn(r.err), "") << "raw control byte on stderr";
    return r;
  }

  /// A fresh folder `name` holding `files` (file name → text).
  static fs::path folder(const std::string& name, const std::map<std::string, std::string>& files) {
    const fs::path d = dir_ / name;
    fs::remove_all(d);
    fs::create_directories(d);
    for (const auto& [file, text] : files) writeText(d / file, text);
    return d;
  }

  /// `jumpopt report` on a folder with `file` = `text` must fail naming the file and `field`.
  static void expectRejected(const std::string& file, const std::string& text,
                             const std::string& field) {
    const fs::path d = folder("rejected", {{file, text}});
    const jumpopt::hostile::Run r = run({"report", d.string()});
    EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
    EXPECT_NE(r.err.find(file + ": " + field), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(d / "report.html"));
  }

  static inline fs::path dir_, sentinel_;
  static inline json solution_, simulation_;
};

}  // namespace

TEST_F(HostileResultFiles, RejectedNamesInSolutionJsonNameTheField) {
  for (const std::string& bad : kRejected) {
    json s = solution_;
    s["robot"] = bad;
    expectRejected("solution.json", s.dump(), "robot");
    s = solution_;
    s["coordinates"][2] = bad;
    expectRejected("solution.json", s.dump(), "coordinates[2]");
    s = solution_;
    s["actuators"][0] = bad;
    expectRejected("solution.json", s.dump(), "actuators[0]");
    s = solution_;
    s["constraint_rows"][1] = bad;
    expectRejected("solution.json", s.dump(), "constraint_rows[1]");
    s = solution_;
    s["knots"]["q"][bad] = s["knots"]["q"]["hip"];
    expectRejected("solution.json", s.dump(), "knots.q (key");
    s = solution_;
    s["motors"][bad] = s["motors"]["hip"];
    expectRejected("solution.json", s.dump(), "motors (key");
  }
}

TEST_F(HostileResultFiles, RejectedNamesInSimulationJsonNameTheField) {
  for (const std::string& bad : kRejected) {
    json s = simulation_;
    s["robot"] = bad;
    expectRejected("simulation.json", s.dump(), "robot");
    s = simulation_;
    s["actuators"][0] = bad;
    expectRejected("simulation.json", s.dump(), "actuators[0]");
    s = simulation_;
    s["history"][bad] = s["history"]["t"];
    expectRejected("simulation.json", s.dump(), "history (key");
    s = simulation_;
    s["phases"][0]["stance_feet"][0] = bad;
    expectRejected("simulation.json", s.dump(), "phases[0].stance_feet[0]");
  }
}

TEST_F(HostileResultFiles, RejectedNamesInCsvResultsNameTheColumn) {
  const std::string sweep = readText(kSource + "/tests/report/sweep/sweep.csv");
  std::string bad_sweep = sweep;
  bad_sweep.replace(bad_sweep.find("goal_height"), 11, "a\x1b]0;owned\x07");
  expectRejected("sweep.csv", bad_sweep, "parameter");
  // mujoco.csv beside a simulation: its header names columns.
  const fs::path d = folder("mujoco", {{"simulation.json", simulation_.dump()},
                                       {"mujoco.csv", "t [s],phase,q.\x1b[2Jz [m]\n0,0,0\n"}});
  const jumpopt::hostile::Run r = run({"report", d.string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("mujoco.csv: line 1, column 3: the column name"), std::string::npos)
      << r.err;
}

TEST_F(HostileResultFiles, SearchJsonNamesOnlyAFileBesideIt) {
  const json search = json::parse(readText(dir_ / "base_search" / "search.json"));
  for (const std::string path : {"../base/simulation.csv", "/etc/passwd", ".."}) {
    json s = search;
    s["search"]["csv"] = path;
    const fs::path d =
        folder("search", {{"search.json", s.dump()},
                          {"search.csv", readText(dir_ / "base_search" / "search.csv")}});
    const jumpopt::hostile::Run r = run({"report", d.string()});
    EXPECT_EQ(r.exit_code, 1) << path;
    EXPECT_NE(r.err.find("search.json: search.csv: expected the name of a CSV file"),
              std::string::npos)
        << r.err;
  }
}

TEST_F(HostileResultFiles, AllowedNamesAndHostileTextsAreDrawnInert) {
  const jumpopt::hostile::AllowedNames n;
  // The solution fixture with every name replaced by an allowed hostile one, and free texts that
  // carry payloads for every output language.
  json s = renamed(solution_, {{"single_dof_leg", n.robot},
                               {"hip", n.hip},
                               {"knee", n.knee},
                               {"foot.x", n.foot + ".x"},
                               {"foot.z", n.foot + ".z"},
                               {"body.x", n.body + ".x"}});
  s["summary"]["status"] = "<img src=x onerror=alert(1)>'\n!touch $S";
  s["summary"]["message"] = "\x1b[2J\x1b]0;owned\x07 `touch $S` $(touch $S)";
  s["summary"]["objective_name"] = "</script><!--\xE2\x80\xA8";
  const fs::path d = folder("allowed", {{"solution.json", s.dump()}});
  const jumpopt::hostile::Run r = run({"report", d.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  jumpopt::hostile::expectInertPage(d);
  const std::string html = readText(d / "report.html");
  EXPECT_NE(html.find("&lt;img src=x onerror=alert(1)&gt;&#39;\\x0A!touch $S"), std::string::npos);
  EXPECT_NE(html.find("\\x1B[2J\\x1B]0;owned\\x07"), std::string::npos);
  const std::string status = jumpopt::hostile::selfCheck(d / "report.html");
  EXPECT_EQ(status.rfind("ok", 0), 0u) << status;

  // A simulation with its robot, hostile texts in the events and phases (they reach the
  // animation's JSON inside a <script> and the figures' labels).
  json sim = simulation_;
  sim["message"] = "</script><script>alert(1)</script>";
  sim["events"].push_back({{"kind", "take-off'\n!touch $S\n'"}, {"time", 0.01}, {"detail", ""}});
  sim["phases"][0]["kind"] = "stance";
  sim["phases"].back()["kind"] = "flight</script>\xE2\x80\xA8";
  const fs::path a = folder("animated", {{"simulation.json", sim.dump()},
                                         {"robot.yaml", readText(dir_ / "base" / "robot.yaml")}});
  const jumpopt::hostile::Run ra = run({"report", a.string()});
  ASSERT_EQ(ra.exit_code, 0) << ra.err;
  jumpopt::hostile::expectInertPage(a);
  EXPECT_NE(readText(a / "report.html").find("flight\\u003c/script\\u003e\\u2028"),
            std::string::npos);
  const std::string animated = jumpopt::hostile::selfCheck(a / "report.html");
  EXPECT_EQ(animated.rfind("ok", 0), 0u) << animated;
}
