#include "option_conflicts.hpp"

#include <CLI/CLI.hpp>

#include "jumpopt/io/text.hpp"

namespace jumpopt::cli {

std::string settingName(const std::string& setting) {
  const auto equals = setting.find('=');
  return equals == std::string::npos ? std::string() : io::trim(setting.substr(0, equals));
}

void checkSettings(const std::vector<std::string>& settings, const std::string& option,
                   std::map<std::string, std::string> given) {
  for (const std::string& setting : settings) {
    const std::string name = settingName(setting);
    if (name.empty()) continue;
    const auto [it, inserted] = given.emplace(name, option + " " + setting);
    // Applied in order, the later one would silently win.
    if (!inserted)
      throw CLI::ValidationError(option, "'" + setting + "' sets " + name +
                                             ", which is already given by " + it->second);
  }
}

}  // namespace jumpopt::cli
