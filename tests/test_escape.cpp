// The escaping of every output language (jumpopt/io/escape.hpp) and the CSV column header
// writer/reader pair: exact expected bytes for each hostile kind of text, so a change in the
// rules shows here first.

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "jumpopt/files/csv_table.hpp"
#include "jumpopt/io/csv.hpp"
#include "jumpopt/io/escape.hpp"
#include "jumpopt/io/names.hpp"
#include "jumpopt/io/robot_file.hpp"

namespace io = jumpopt::io;
namespace files = jumpopt::files;

TEST(GnuplotString, QuotesAreDoubledInsideSingleQuotes) {
  EXPECT_EQ(io::gnuplotString("hip"), "'hip'");
  EXPECT_EQ(io::gnuplotString("hip'; system \"touch pwned\"; a='"),
            "'hip''; system \"touch pwned\"; a='''");
  // gnuplot substitutes nothing inside single quotes: these stay as they are.
  EXPECT_EQ(io::gnuplotString("`touch x` $(touch y) @macro \\n"),
            "'`touch x` $(touch y) @macro \\n'");
  EXPECT_EQ(io::gnuplotString("τ μ ż"), "'τ μ ż'");
}

TEST(GnuplotString, LineBreaksAndControlsCannotEndTheCommand) {
  // A raw newline would end the string and start a new command (`!cmd` runs a shell).
  EXPECT_EQ(io::gnuplotString("a\n!touch x"), "'a\\x0A!touch x'");
  EXPECT_EQ(io::gnuplotString("a\rb\tc\x1b[31m"), "'a\\x0Db\\x09c\\x1B[31m'");
  EXPECT_EQ(io::gnuplotString(std::string("a\0b", 3)), "'a\\x00b'");
  EXPECT_EQ(io::gnuplotString("a\xE2\x80\xA8"
                              "b"),
            "'a\\u2028b'");
  // Invalid UTF-8 would make gnuplot's SVG invalid XML: each bad byte is shown.
  EXPECT_EQ(io::gnuplotString("a\xFF\xC3"), "'a\\xFF\\xC3'");
}

TEST(HtmlText, EscapesMarkupForTextAndAttributes) {
  EXPECT_EQ(io::htmlText("<script>alert('x') & \"y\"</script>"),
            "&lt;script&gt;alert(&#39;x&#39;) &amp; &quot;y&quot;&lt;/script&gt;");
  EXPECT_EQ(io::htmlText("hip, knee"), "hip, knee");
  EXPECT_EQ(io::htmlText("a\x1b[2Jb\n"), "a\\x1B[2Jb\\x0A");
  EXPECT_EQ(io::htmlText("\xC0\xAF"), "\\xC0\\xAF");  // an overlong '/'
}

TEST(ScriptJson, NothingCanCloseTheScriptElement) {
  EXPECT_EQ(io::scriptJson(R"({"robot":"</script><script>alert(1)</script>"})"),
            R"({"robot":"\u003c/script\u003e\u003cscript\u003ealert(1)\u003c/script\u003e"})");
  EXPECT_EQ(io::scriptJson(R"(["<!--","a&b"])"), R"(["\u003c!--","a\u0026b"])");
  EXPECT_EQ(io::scriptJson("[\"a\xE2\x80\xA8"
                           "b\xE2\x80\xA9\"]"),
            R"(["a\u2028b\u2029"])");
  EXPECT_EQ(io::scriptJson(R"({"t":[0,1.5e-3],"ok":true})"), R"({"t":[0,1.5e-3],"ok":true})");
}

TEST(CsvField, QuotesOnlyWhenTheReadersNeedIt) {
  EXPECT_EQ(io::csvField("hip"), "hip");
  EXPECT_EQ(io::csvField("q.hip [rad]"), "q.hip [rad]");
  EXPECT_EQ(io::csvField("hip,knee"), "\"hip,knee\"");
  EXPECT_EQ(io::csvField("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(io::csvField("#hip"), "\"#hip\"");  // else a line starting with it is a comment
  EXPECT_EQ(io::csvField(" hip"), "\" hip\"");
  EXPECT_EQ(io::csvField("a\nb\rc"), "\"a b c\"");  // one record per line
  EXPECT_EQ(io::csvField("solved", io::CsvQuoting::Always), "\"solved\"");
}

TEST(CsvField, HostileFieldsRoundTripThroughTheRepoReader) {
  const std::vector<std::string> fields = {"hip",       "a,b",         "\"quoted\"", "x\"",
                                           "#first",    "$(touch x)",  "`ls`",       "<b>",
                                           "q.hip [x]", "tau.k,\"n\"", "",           "τ"};
  std::string line;
  for (const std::string& f : fields) line += (line.empty() ? "" : ",") + io::csvField(f);
  EXPECT_EQ(io::splitCsvLine(line), fields) << line;
}

TEST(ColumnHeader, NamesWithBracketsCommasAndQuotesRoundTrip) {
  struct Case {
    std::string name, unit, written;
  };
  const std::vector<Case> cases = {
      {"q.hip", "", "q.hip"},  // ordinary names: the bytes of every earlier version
      {"tau.hip", "N m", "tau.hip [N m]"},
      {"q.hip [x]", "", "q.hip [x] []"},
      {"tau.hip [x]", "N m", "tau.hip [x] [N m]"},
      {"tau.a,b", "N m", "\"tau.a,b [N m]\""},
      {"q.say \"hi\"", "", "\"q.say \"\"hi\"\"\""},
  };
  for (const Case& c : cases) {
    const std::string header = files::columnHeader(c.name, c.unit);
    EXPECT_EQ(header, c.written);
    const std::vector<std::string> fields = io::splitCsvLine(header + ",t [s]");
    ASSERT_EQ(fields.size(), 2u) << header;
    EXPECT_EQ(files::splitColumnHeader(fields[0]), std::make_pair(c.name, c.unit)) << header;
  }
}

TEST(TerminalText, NoEscapeSequenceReachesTheTerminal) {
  EXPECT_EQ(io::terminalText("hip"), "hip");
  EXPECT_EQ(io::terminalText("\x1b]0;title\x07\x1b[2J"), "\\x1B]0;title\\x07\\x1B[2J");
  EXPECT_EQ(io::terminalText("a\xC2\x9B"
                             "31m"),
            "a\\u009B31m");  // CSI as a C1 control
  EXPECT_EQ(io::terminalText("a\x9B"
                             "31m"),
            "a\\x9B31m");  // CSI as a raw byte
  EXPECT_EQ(io::terminalText("line 1\nline 2\r"), "line 1\nline 2\\x0D");
  EXPECT_EQ(io::terminalText("line 1\nline 2", false), "line 1\\x0Aline 2");
  EXPECT_EQ(io::terminalText("a\xE2\x80\xAE"
                             "cba"),
            "a\\u202Ecba");  // right-to-left override
}

TEST(NameProblem, OuterSpacesAndLabelLengths) {
  EXPECT_EQ(io::nameProblem("hip knee"), "");
  EXPECT_EQ(io::nameProblem(" hip"), "begins or ends with a space");
  EXPECT_EQ(io::nameProblem("hip "), "begins or ends with a space");
  const std::string label(100, 'a');
  EXPECT_NE(io::nameProblem(label), "");
  EXPECT_EQ(io::nameProblem(label, io::kMaxLabelBytes), "");
  EXPECT_EQ(io::nameProblem("q.a\nb", io::kMaxLabelBytes),
            "contains a control character (U+000A) at byte 3");
}

TEST(YamlString, PlainWordsStayAndEverythingElseIsQuoted) {
  EXPECT_EQ(io::yamlString("hip"), "hip");
  EXPECT_EQ(io::yamlString("single_dof_leg.v2-a"), "single_dof_leg.v2-a");
  EXPECT_EQ(io::yamlString("null"), "\"null\"");  // else read as no value
  EXPECT_EQ(io::yamlString("1"), "\"1\"");
  EXPECT_EQ(io::yamlString("#h'ip \"a,b\" `x`"), "\"#h'ip \\\"a,b\\\" `x`\"");
  EXPECT_EQ(io::yamlString("a\\b: c"), "\"a\\\\b: c\"");
  EXPECT_EQ(io::yamlString("a\nb\xE2\x80\xA8"), "\"a\\x0Ab\\u2028\"");
  EXPECT_EQ(io::yamlString("a\xFF"), "\"a\\\\xFF\"");  // shown: YAML text is Unicode
}

TEST(YamlComment, EveryLineIsAComment) {
  EXPECT_EQ(io::yamlComment("Copied from a.yaml"), "# Copied from a.yaml\n");
  EXPECT_EQ(io::yamlComment("one\ntwo"), "# one\n# two\n");
  EXPECT_EQ(io::yamlComment("path\rname: x"), "# path\\x0Dname: x\n");
}

TEST(YamlString, ARobotWithHostileNamesReadsBackFromItsOwnFile) {
  jumpopt::Model model =
      jumpopt::loadRobotFile(std::string(JUMPOPT_SOURCE_DIR) + "/robots/single_dof_leg.yaml");
  model.name = "r'; system(\"touch x\"); a='";
  model.body.name = "$(touch x) : {a: b}";
  model.joints[0].name = "#h'ip \"a,b\" `ls`";
  model.joints[1].link.name = "null";
  model.feet[0].name = "föot τ - [x], ~";
  const jumpopt::Model back = jumpopt::parseRobot(jumpopt::robotFileText(model, "a\nb"), "x");
  EXPECT_EQ(back.name, model.name);
  EXPECT_EQ(back.body.name, model.body.name);
  EXPECT_EQ(back.joints[0].name, model.joints[0].name);
  EXPECT_EQ(back.joints[1].link.name, "null");
  EXPECT_EQ(back.feet[0].name, model.feet[0].name);
  EXPECT_EQ(back.feet[0].frame, model.feet[0].frame);
}
