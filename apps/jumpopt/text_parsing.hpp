#pragma once
// Parsing of the command line's numbers and lists, shared by the subcommands. Errors are
// InputError naming the option (`what`) and quoting the text.

#include <string>
#include <utility>
#include <vector>

namespace jumpopt::cli {

/// The whole string as a finite double (surrounding blanks allowed).
double parseNumber(const std::string& text, const std::string& what);
/// Comma-separated finite numbers.
std::vector<double> parseList(const std::string& text, const std::string& what);

}  // namespace jumpopt::cli
