#pragma once
// The hostile-name corpus of test_hostile_names.cpp: names the validator rejects, names it
// allows (each a payload for one output language), a robot and a task file that carry them,
// and a run of the CLI with the sentinel's path in $S (so a payload that ran would create it).

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <fmt/format.h>

namespace jumpopt::hostile {

/// Names the validator must reject, with what they carry. Every payload that could run writes
/// the sentinel $S.
inline const std::vector<std::pair<std::string, std::string>>& rejectedNames() {
  static const std::vector<std::pair<std::string, std::string>> names = {
      {"newline then a gnuplot shell command", "hip\n!touch $S"},
      {"carriage return", "hip\rknee"},
      {"tab", "hip\tknee"},
      {"ANSI escape", "\x1b[31mhip\x1b[0m"},
      {"NUL", std::string("hip\0knee", 8)},
      {"invalid UTF-8", "hip\xFF\xFE"},
      {"line separator U+2028", "hip\xE2\x80\xA8knee"},
      {"right-to-left override", "hip\xE2\x80\xAEknee"},
      {"leading space", " hip"},
      {"too long", std::string(65, 'n')},
  };
  return names;
}

/// The allowed names, one per slot of the robot and task: quotes of both kinds, gnuplot's `!`,
/// system(), backticks, $(...), HTML and a <script>, CSV delimiters, a leading '#', brackets
/// that look like a unit, and non-ASCII text.
struct AllowedNames {
  std::string robot = "r'; system(\"touch $S\"); a='";
  std::string body = "$(touch $S)";
  std::string hip = "#h'ip \"a,b\" `touch $S`";
  std::string knee = "</script><script>alert(1)</script>";
  std::string femur = "fe,mur \"q\" [x]";
  std::string tibia = "!touch $S";
  std::string foot = "föot τ 😀 &amp; @x \\x0A <b>";
  std::string task = "t$(touch $S)<i>,\"";
};

/// `text` as a YAML double-quoted scalar: quotes and backslashes escaped, ASCII controls as
/// \xNN, U+2028/U+2029 as \u escapes; every other byte (invalid UTF-8 too) as it is.
inline std::string yamlQuoted(const std::string& text) {
  std::string out = "\"";
  for (std::size_t i = 0; i < text.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c < 0x20 || c == 0x7F) {
      out += fmt::format("\\x{:02X}", c);
    } else if (text.compare(i, 3, "\xE2\x80\xA8") == 0 || text.compare(i, 3, "\xE2\x80\xA9") == 0) {
      out += text[i + 2] == '\xA8' ? "\\u2028" : "\\u2029";
      i += 2;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out + "\"";
}

/// The single-DOF leg (robots/single_dof_leg.yaml) with the names of `n`.
inline std::string robotYaml(const AllowedNames& n) {
  const auto q = yamlQuoted;
  return fmt::format(R"(name: {0}
gravity: 9.81
body:
  name: {1}
  mass: 0.88
  inertia: 0.0
  com: [0, 0]
  coordinates:
    x: {{mode: guided, value: 0.0}}
    z: {{mode: free, friction: 0.0}}
    alpha: {{mode: fixed, value: 0.0}}
joints:
  - name: {2}
    parent: {1}
    position: [0, 0]
    limits: [-90 deg, 180 deg]
    motor: {{gear_ratio: 24, tau_max: 0.42, omega_c: 1755, omega_max: 1910}}
    link: {{name: {4}, mass: 0.085, length: 0.2, com: [0.1, 0], inertia: 4.3e-4}}
  - name: {3}
    parent: {4}
    position: [0.2, 0]
    limits: [0 deg, 180 deg]
    link: {{name: {5}, mass: 0.085, length: 0.2, com: [0.1, 0], inertia: 4.3e-4}}
feet:
  - name: {6}
    link: {5}
    position: [0.2, 0]
    rail: {{held: x, friction: 0.0}}
)",
                     q(n.robot), q(n.body), q(n.hip), q(n.knee), q(n.femur), q(n.tibia), q(n.foot));
}

/// examples/tasks/single_leg_max_height.yaml for robot.yaml beside it, with the names of `n`.
inline std::string taskYaml(const AllowedNames& n) {
  const auto q = yamlQuoted;
  return fmt::format(R"(robot: robot.yaml
name: {0}
knots: 15
order: 5
transcription: acceleration
objective: {{body_height: 1.0}}
feet:
  {1}: {{x: 0.0775, free: true, bounds: [0.0, 0.3]}}
duration: {{initial: 0.09, free: true, bounds: [0.03, 0.2]}}
initial_body_height: {{initial: 0.03, free: true, bounds: [0.03, 0.35]}}
seed_posture: {{{2}: -1.0, {3}: 2.7}}
guide_friction: 0.0
starts: 1
solver: {{mu_init: 1e-3}}
)",
                     q(n.task), q(n.foot), q(n.hip), q(n.knee));
}

inline void writeText(const std::filesystem::path& file, const std::string& text) {
  std::ofstream(file, std::ios::binary) << text;
}

inline std::string readText(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// `text` as one word for sh: in single quotes, a quote as '\''.
inline std::string shellWord(const std::string& text) {
  std::string out = "'";
  for (const char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

struct Run {
  int exit_code = -1;
  std::string out, err;
};

/// `jumpopt ARGS...` with the working directory `cwd` and $S set to `sentinel`.
inline Run runJumpopt(const std::vector<std::string>& args, const std::filesystem::path& cwd,
                      const std::filesystem::path& sentinel) {
  std::string command = "cd " + shellWord(cwd.string()) + " && S=" + shellWord(sentinel.string()) +
                        " " + shellWord(JUMPOPT_CLI);
  for (const std::string& a : args) command += " " + shellWord(a);
  command += " >stdout.txt 2>stderr.txt";
  const int status = std::system(command.c_str());
  Run run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = readText(cwd / "stdout.txt");
  run.err = readText(cwd / "stderr.txt");
  return run;
}

/// The first byte of `text` a terminal would act on or that no UTF-8 text holds, as
/// "\xNN at OFFSET": a C0 control other than a line break, DEL, a C1 control (U+0080–U+009F,
/// C2 80–C2 9F), or a byte that never occurs in UTF-8 (C0, C1, F5–FF). Empty if there is none.
inline std::string rawControlIn(const std::string& text) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    const bool c1 = c == 0xC2 && i + 1 < text.size() &&
                    static_cast<unsigned char>(text[i + 1]) >= 0x80 &&
                    static_cast<unsigned char>(text[i + 1]) <= 0x9F;
    if ((c < 0x20 && c != '\n') || c == 0x7F || c1 || c == 0xC0 || c == 0xC1 || c >= 0xF5)
      return fmt::format("\\x{:02X} at {}", c, i);
  }
  return {};
}

}  // namespace jumpopt::hostile
