#include "jumpopt/io/escape.hpp"

#include <fmt/format.h>

#include "utf8.hpp"

namespace jumpopt::io {

namespace {

/// Calls `shown(piece)` for every piece of `text` that can be shown as it is (one code point)
/// and appends the visible form of every other one to `out`: `\xNN` for a byte (an ASCII
/// control, DEL, a byte of invalid UTF-8), `\uNNNN` for a multi-byte control. `keep` lets a
/// caller keep some ASCII controls (a terminal's line break) as they are.
template <typename Shown>
void walk(std::string_view text, std::string& out, Shown shown, char keep = '\0') {
  for (std::size_t at = 0; at < text.size();) {
    const auto [cp, length] = detail::decodeUtf8(text, at);
    if (length == 0) {
      out += fmt::format("\\x{:02X}", static_cast<unsigned char>(text[at]));
      ++at;
      continue;
    }
    if (detail::isLayoutControl(cp) && !(keep != '\0' && cp == static_cast<char32_t>(keep))) {
      if (length == 1)
        out += fmt::format("\\x{:02X}", static_cast<unsigned>(cp));
      else
        out += fmt::format("\\u{:04X}", static_cast<unsigned>(cp));
    } else {
      shown(text.substr(at, length));
    }
    at += length;
  }
}

}  // namespace

std::string gnuplotString(std::string_view text) {
  std::string out = "'";
  walk(text, out, [&](std::string_view piece) { out += piece == "'" ? "''" : piece; });
  return out + "'";
}

std::string htmlText(std::string_view text) {
  std::string out;
  walk(text, out, [&](std::string_view piece) {
    if (piece == "&")
      out += "&amp;";
    else if (piece == "<")
      out += "&lt;";
    else if (piece == ">")
      out += "&gt;";
    else if (piece == "\"")
      out += "&quot;";
    else if (piece == "'")
      out += "&#39;";
    else
      out += piece;
  });
  return out;
}

std::string scriptJson(std::string_view json_text) {
  std::string out;
  out.reserve(json_text.size());
  for (std::size_t at = 0; at < json_text.size(); ++at) {
    const char c = json_text[at];
    if (c == '<')
      out += "\\u003c";
    else if (c == '>')
      out += "\\u003e";
    else if (c == '&')
      out += "\\u0026";
    else if (json_text.compare(at, 3, "\xE2\x80\xA8") == 0)
      out += "\\u2028", at += 2;
    else if (json_text.compare(at, 3, "\xE2\x80\xA9") == 0)
      out += "\\u2029", at += 2;
    else
      out += c;
  }
  return out;
}

std::string csvField(std::string_view text, CsvQuoting quoting) {
  const bool needed =
      text.find_first_of(",\"\r\n") != std::string_view::npos ||
      (!text.empty() && (text.front() == '#' || text.front() == ' ' || text.back() == ' '));
  if (!needed && quoting == CsvQuoting::WhenNeeded) return std::string(text);
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"')
      out += "\"\"";
    else if (c == '\n' || c == '\r')
      out += ' ';
    else
      out += c;
  }
  return out + "\"";
}

namespace {

bool plainYamlWord(std::string_view text) {
  const auto letter = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
  };
  if (text.empty() || !letter(text.front())) return false;
  for (const char c : text)
    if (!letter(c) && !(c >= '0' && c <= '9') && c != '.' && c != '-') return false;
  // Words a YAML reader may take for null or a boolean (YAML 1.1 and 1.2).
  for (const char* word :
       {"null", "Null", "NULL", "true", "True", "TRUE", "false", "False", "FALSE",
        "yes",  "Yes",  "YES",  "no",   "No",   "NO",   "on",    "On",    "ON",
        "off",  "Off",  "OFF",  "y",    "Y",    "n",    "N"})
    if (text == word) return false;
  return true;
}

}  // namespace

std::string yamlString(std::string_view text) {
  if (plainYamlWord(text)) return std::string(text);
  std::string out = "\"";
  for (std::size_t at = 0; at < text.size();) {
    const auto [cp, length] = detail::decodeUtf8(text, at);
    if (length == 0) {
      // YAML text is Unicode: an invalid byte is written as the visible text \xNN (an escaped
      // backslash), as gnuplot and HTML show it.
      out += fmt::format("\\\\x{:02X}", static_cast<unsigned char>(text[at]));
      ++at;
      continue;
    }
    if (cp == '"' || cp == '\\') {
      out += '\\';
      out += static_cast<char>(cp);
    } else if (detail::isLayoutControl(cp))
      out += cp < 0x100 ? fmt::format("\\x{:02X}", static_cast<unsigned>(cp))
                        : fmt::format("\\u{:04X}", static_cast<unsigned>(cp));
    else
      out += text.substr(at, length);
    at += length;
  }
  return out + "\"";
}

std::string yamlComment(std::string_view text) {
  std::string out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t end = text.find('\n', start);
    out +=
        "# " +
        terminalText(text.substr(start, end == std::string_view::npos ? end : end - start), false) +
        "\n";
    if (end == std::string_view::npos) return out;
    start = end + 1;
  }
}

std::string terminalText(std::string_view text, bool keep_line_breaks) {
  std::string out;
  walk(
      text, out, [&](std::string_view piece) { out += piece; }, keep_line_breaks ? '\n' : '\0');
  return out;
}

}  // namespace jumpopt::io
