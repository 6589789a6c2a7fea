#pragma once
// Contradictory command-line settings that CLI11's excludes()/needs() cannot see, because they
// are in the values: two --set NAME=VALUE for one parameter, or a --set for a parameter that a
// flag of its own (--knots, --friction, --vary NAME) gives too. Each is a usage error (exit 2),
// found while parsing, before any work.

#include <map>
#include <string>
#include <vector>

namespace jumpopt::cli {

/// The NAME of a NAME=VALUE setting ("" without '=': its own parser reports that later).
std::string settingName(const std::string& setting);

/// Throws CLI::ValidationError naming `option` when two of `settings` name one parameter, or
/// one names a parameter in `given` (parameter name -> the flag that gives it).
void checkSettings(const std::vector<std::string>& settings, const std::string& option,
                   std::map<std::string, std::string> given);

}  // namespace jumpopt::cli
