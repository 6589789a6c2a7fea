#pragma once
// Shared by the report tests: a result folder with every kind of result (built once per test
// program with the CLI and the fixtures in tests/report/), and a small XML well-formedness check.

#include <unistd.h>

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace jumpopt::report::testing {

inline std::string readFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

inline int run(const std::string& command) { return std::system(command.c_str()); }

inline std::filesystem::path scratch(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("jumpopt_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// A folder holding a simulation of the paper's max-torque jump (robot.yaml copied by the
/// command), the NLP solution fixture, a coarse grid search and the sweep fixture. Empty path
/// on failure.
inline std::filesystem::path fullResultFolder(const std::string& name) {
  const std::filesystem::path dir = scratch(name);
  const std::string cli = JUMPOPT_CLI;
  const std::string robot = std::string(JUMPOPT_SOURCE_DIR) + "/robots/single_dof_leg.yaml";
  const std::string fixtures = std::string(JUMPOPT_SOURCE_DIR) + "/tests/report";
  const std::string out = dir.string();
  if (run(cli + " simulate " + robot + " --p 0.0775 --z1 0.03 --until apex --no-report -o " + out +
          " > " + out + "/simulate.log 2>&1") != 0)
    return {};
  if (run(cli + " search " + robot +
          " --p 0:0.2:0.02 --z1 0.03:0.30:0.03 --metric body --no-report -o " + out + " > " + out +
          "/search.log 2>&1") != 0)
    return {};
  std::filesystem::copy_file(fixtures + "/solution/solution.json", dir / "solution.json");
  std::filesystem::copy_file(fixtures + "/sweep/sweep.csv", dir / "sweep.csv");
  return dir;
}

/// Well-formedness of an XML document (tags balanced and properly nested, attributes quoted,
/// comments, CDATA, declarations); on success `text` holds the character data, unescaped.
inline bool wellFormedXml(const std::string& xml, std::string& error, std::string& text) {
  std::vector<std::string> stack;
  std::size_t i = 0;
  bool root_seen = false;
  auto unescape = [](const std::string& s) {
    std::string out;
    for (std::size_t k = 0; k < s.size(); ++k) {
      if (s[k] != '&') {
        out += s[k];
        continue;
      }
      const std::size_t end = s.find(';', k);
      if (end == std::string::npos) return std::string("\x01");
      const std::string entity = s.substr(k + 1, end - k - 1);
      if (entity == "amp")
        out += '&';
      else if (entity == "lt")
        out += '<';
      else if (entity == "gt")
        out += '>';
      else if (entity == "quot")
        out += '"';
      else if (entity == "apos")
        out += '\'';
      else if (!entity.empty() && entity[0] == '#')
        out += '?';
      else
        return std::string("\x01");
      k = end;
    }
    return out;
  };
  while (i < xml.size()) {
    if (xml[i] != '<') {
      const std::size_t next = xml.find('<', i);
      const std::string chunk =
          xml.substr(i, next == std::string::npos ? std::string::npos : next - i);
      const std::string plain = unescape(chunk);
      if (plain == "\x01") {
        error = "bad entity near offset " + std::to_string(i);
        return false;
      }
      if (!stack.empty()) text += plain;
      if (next == std::string::npos) break;
      i = next;
      continue;
    }
    if (xml.compare(i, 4, "<!--") == 0) {
      const std::size_t end = xml.find("-->", i);
      if (end == std::string::npos) {
        error = "unterminated comment";
        return false;
      }
      i = end + 3;
    } else if (xml.compare(i, 9, "<![CDATA[") == 0) {
      const std::size_t end = xml.find("]]>", i);
      if (end == std::string::npos) {
        error = "unterminated CDATA";
        return false;
      }
      i = end + 3;
    } else if (xml.compare(i, 2, "<?") == 0 || xml.compare(i, 2, "<!") == 0) {
      const std::size_t end = xml.find('>', i);
      if (end == std::string::npos) {
        error = "unterminated declaration";
        return false;
      }
      i = end + 1;
    } else if (xml.compare(i, 2, "</") == 0) {
      const std::size_t end = xml.find('>', i);
      if (end == std::string::npos) {
        error = "unterminated end tag";
        return false;
      }
      std::string name = xml.substr(i + 2, end - i - 2);
      while (!name.empty() && std::isspace(static_cast<unsigned char>(name.back())))
        name.pop_back();
      if (stack.empty() || stack.back() != name) {
        error =
            "end tag </" + name + "> does not match <" + (stack.empty() ? "" : stack.back()) + ">";
        return false;
      }
      stack.pop_back();
      i = end + 1;
    } else {
      std::size_t k = i + 1;
      while (k < xml.size() && !std::isspace(static_cast<unsigned char>(xml[k])) && xml[k] != '>' &&
             xml[k] != '/')
        ++k;
      const std::string name = xml.substr(i + 1, k - i - 1);
      if (name.empty()) {
        error = "empty tag name at offset " + std::to_string(i);
        return false;
      }
      char quote = 0;
      for (; k < xml.size(); ++k) {
        if (quote) {
          if (xml[k] == quote) quote = 0;
        } else if (xml[k] == '"' || xml[k] == '\'')
          quote = xml[k];
        else if (xml[k] == '>')
          break;
      }
      if (k >= xml.size()) {
        error = "unterminated tag <" + name + ">";
        return false;
      }
      const bool empty = xml[k - 1] == '/';
      if (stack.empty()) {
        if (root_seen) {
          error = "more than one root element";
          return false;
        }
        root_seen = true;
      }
      if (!empty) stack.push_back(name);
      i = k + 1;
    }
  }
  if (!stack.empty()) {
    error = "unclosed <" + stack.back() + ">";
    return false;
  }
  if (!root_seen) {
    error = "no root element";
    return false;
  }
  return true;
}

}  // namespace jumpopt::report::testing
