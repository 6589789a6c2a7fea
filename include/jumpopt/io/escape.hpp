#pragma once
/// @file
/// One escaping function per output language jumpopt writes text into. Names are validated
/// when they are read (names.hpp), but messages, paths and labels are free text, and a result
/// file may come from someone else: every string that reaches a gnuplot script, an HTML page,
/// the JSON inside a `<script>`, a CSV field or the terminal goes through the function of that
/// language, and through no other escaping. docs/security.md says what is trusted and why.
///
/// Text that cannot be shown as it is (a control character, invalid UTF-8, a line or paragraph
/// separator, a bidirectional control; see names.hpp) is written as visible text: a byte as
/// `\xNN` (C0 controls, DEL, each byte of invalid UTF-8), a code point as `\uNNNN` (C1 controls,
/// U+2028, U+2029, U+202A–U+202E, U+2066–U+2069).
#include <string>
#include <string_view>

namespace jumpopt::io {

/// A gnuplot string literal holding `text`: in single quotes, where gnuplot substitutes nothing
/// (no backquoted commands, no `@` macros, no backslash escapes) and a quote is written twice.
/// A line break would end the command, so it and every other control are written visibly
/// (`\x0A`), and so is invalid UTF-8 (which would break the SVG the figure is drawn in).
std::string gnuplotString(std::string_view text);

/// `text` as HTML character data, safe both between tags and inside an attribute value in
/// double or single quotes: `&`, `<`, `>`, `"` and `'` as character references, controls and
/// invalid UTF-8 visibly.
std::string htmlText(std::string_view text);

/// JSON text (valid UTF-8, as nlohmann's dump with error_handler_t::replace writes it) made safe
/// to place inside `<script type="application/json">`: `<`, `>` and `&` as \u003c, \u003e and
/// \u0026 (so no `</script>` or `<!--` can end or change the element) and U+2028, U+2029 as
/// \u2028, \u2029 (line terminators in older JavaScript). Outside strings JSON has none of
/// these characters, so the result parses to the same value.
std::string scriptJson(std::string_view json_text);

/// When csvField() encloses a field in double quotes.
enum class CsvQuoting {
  WhenNeeded,  ///< only if the field needs it (a comma, a quote, a leading '#', an outer space)
  Always,      ///< always (a free-text column, so that every row looks alike)
};

/// One field of a CSV record, RFC 4180: in double quotes, a quote written twice, when it holds
/// a comma or a quote, or begins with '#' or a space or ends with a space (the repo's readers,
/// io::splitCsvLine() and files::parseCsvTable(), take a line that begins with '#' for a comment
/// and trim outer blanks). They read one record per line, so a line break (CR, LF) in free text
/// is written as a space; a name cannot hold one. An ordinary name is written as it is.
std::string csvField(std::string_view text, CsvQuoting quoting = CsvQuoting::WhenNeeded);

/// `text` as a YAML scalar that reads back as the same string (robot files written by
/// `model import` and by a design solve): as it is when it is a plain word (a letter or '_',
/// then letters, digits, '_', '.', '-'; not a word YAML reads as null or a boolean), else in
/// double quotes with `"` and `\` escaped and controls as YAML's \xNN or \uNNNN escapes.
std::string yamlString(std::string_view text);

/// `text` as YAML comment lines, each "# " and one line of `text`: a line break starts the next
/// comment line, and every other control (a CR would end the line too) is written visibly.
std::string yamlComment(std::string_view text);

/// `text` for a terminal: no escape sequence (ESC, CSI) or other control reaches it raw; they,
/// and invalid UTF-8, are written visibly. Line breaks stay (a message may span lines) unless
/// `keep_line_breaks` is false.
std::string terminalText(std::string_view text, bool keep_line_breaks = true);

}  // namespace jumpopt::io
