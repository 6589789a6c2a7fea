// Result-file inputs that escaped their readers as something other than an InputError naming
// the file and the field, found while writing the fuzz harnesses (docs/fuzzing.md, "Findings"):
// a raw nlohmann::type_error, or a cast of a double outside int's range to int (undefined
// behaviour: UBSan's report under the fuzzers, an arbitrary count in a Release build). Each is the
// smallest change of a seed file (fuzz/corpus/) that shows it.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "jumpopt/files/search_files.hpp"
#include "jumpopt/files/solution_data.hpp"
#include "jumpopt/files/sweep_files.hpp"
#include "test_support.hpp"

namespace jumpopt {
namespace {

using test::errorOf;

const std::filesystem::path kCorpus = std::filesystem::path(JUMPOPT_SOURCE_DIR) / "fuzz/corpus";

/// `seed`'s text with its first `from` replaced by `to` (the test fails if there is none).
std::string edited(const std::filesystem::path& seed, const std::string& from,
                   const std::string& to) {
  std::string text = test::readFile(seed);
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from << " not in " << seed;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

/// Writes `text` as dir/name and returns the path.
std::filesystem::path written(const std::filesystem::path& dir, const std::string& name,
                              const std::string& text) {
  std::ofstream(dir / name, std::ios::binary) << text;
  return dir / name;
}

#define EXPECT_HAS(text, part) EXPECT_NE((text).find(part), std::string::npos) << (text)

TEST(FuzzFindings, SolutionIterationsOutsideIntAreAnError) {
  const auto dir = test::freshDir("fuzz_solution");
  const auto file = written(dir, "solution.json",
                            edited(kCorpus / "solution_json/report_fixture.json",
                                   "\"iterations\": 23", "\"iterations\": 1e300"));
  EXPECT_HAS(errorOf([&] { files::readSolutionJson(file); }),
             "summary.iterations: expected a whole number");
}

TEST(FuzzFindings, ANumberBeyondADoubleIsInvalidJson) {
  // nlohmann throws out_of_range.406, not parse_error, for it: every JSON reader let it escape.
  const auto dir = test::freshDir("fuzz_overflow");
  const auto file = written(dir, "solution.json",
                            edited(kCorpus / "solution_json/report_fixture.json",
                                   "\"iterations\": 23", "\"iterations\": 1e400"));
  EXPECT_HAS(errorOf([&] { files::readSolutionJson(file); }),
             "solution.json: not valid JSON: [json.exception.out_of_range.406] number overflow");
}

TEST(FuzzFindings, SearchJsonOfTheWrongShapeIsAnInputError) {
  const auto dir = test::freshDir("fuzz_search");
  for (const char* csv : {"search.csv", "search_calibrated.csv"})
    std::filesystem::copy_file(kCorpus / "search_csv" / csv, dir / csv);
  const std::filesystem::path seed = kCorpus / "search_json/search.json";
  // "search" a number: its optional parts were read with json::value(), type_error.306.
  const auto search =
      written(dir, "search.json", edited(seed, "\"search\": {", "\"search\": 5, \"x\": {"));
  EXPECT_HAS(errorOf([&] { files::readSearchJson(search); }), "search: expected an object");
  // "converged" a string: type_error.302.
  const auto converged =
      written(dir, "search.json", edited(seed, "\"converged\": true", "\"converged\": \"yes\""));
  EXPECT_HAS(errorOf([&] { files::readSearchJson(converged); }),
             "calibration.converged: expected true or false");
  // The CSV it names is a file beside it, not any path.
  const auto path = written(dir, "search.json",
                            edited(seed, "\"csv\": \"search.csv\"", "\"csv\": \"../search.csv\""));
  EXPECT_HAS(errorOf([&] { files::readSearchJson(path); }),
             "search.csv: expected the name of a CSV file in the same folder, without a path");
  const auto iterations =
      written(dir, "search.json", edited(seed, "\"iterations\": 15", "\"iterations\": -1e300"));
  EXPECT_HAS(errorOf([&] { files::readSearchJson(iterations); }),
             "calibration.iterations: expected a whole number");
}

TEST(FuzzFindings, ACsvHeaderNamingAColumnTwiceIsAnError) {
  // fuzz_search_csv: the rows were checked against the number of distinct names and read by the
  // header's positions, past the end of a row (ASan: SEGV). sweep.csv read its header the same way.
  const auto dir = test::freshDir("fuzz_header");
  const std::filesystem::path search_seed = kCorpus / "search_csv/search.csv";
  const auto search =
      written(dir, "search.csv", edited(search_seed, ",T [s],", ",T [s],feasible,h_max_com [m],"));
  EXPECT_HAS(
      errorOf([&] { files::readSearchCsv(search); }),
      "search.csv: line 2: expected a header of distinct column names, got 'feasible' twice");
  const auto steps = written(dir, "search.csv", edited(search_seed, ",22,", ",1e300,"));
  EXPECT_HAS(errorOf([&] { files::readSearchCsv(steps); }),
             "column steps: expected a whole number of steps");
  const std::string sweep =
      edited(kCorpus / "sweep_csv/sweep.csv", "value,status,", "value,status,value,");
  EXPECT_HAS(errorOf([&] { files::parseSweepCsv(sweep, "sweep.csv"); }),
             "sweep.csv: line 5: expected a header of distinct column names, got 'value' twice");
}

TEST(FuzzFindings, SweepCsvCountsOutsideIntAreAnError) {
  const std::filesystem::path seed = kCorpus / "sweep_csv/sweep.csv";
  const std::string iterations = edited(seed, ",13,0.073761713,", ",1e300,0.073761713,");
  EXPECT_HAS(errorOf([&] { files::parseSweepCsv(iterations, "sweep.csv"); }),
             "sweep.csv: line 6, column iterations: expected a whole number");
  const std::string index =
      edited(seed, ",nan,0,1.000000000000003,", ",nan,4e9,1.000000000000003,");
  EXPECT_HAS(errorOf([&] { files::parseSweepCsv(index, "sweep.csv"); }),
             "sweep.csv: line 6, column index: expected a whole number");
}

TEST(FuzzFindings, SweepSummaryOfTheWrongShapeIsAnInputError) {
  const auto dir = test::freshDir("fuzz_sweep_summary");
  const std::filesystem::path seed = kCorpus / "sweep_summary_json/sweep_summary.json";
  // A failed point without an index: the NaN was cast to int.
  const auto failed = written(dir, "sweep_summary.json",
                              edited(seed, "\"failed\": []", "\"failed\": [{\"value\": 1}]"));
  EXPECT_HAS(errorOf([&] { files::readSweepSummary(failed); }),
             "failed[0].index: expected a count");
  const auto index =
      written(dir, "sweep_summary.json", edited(seed, "\"index\": 1,", "\"index\": 1e300,"));
  EXPECT_HAS(errorOf([&] { files::readSweepSummary(index); }),
             "min_eta.grid.index: expected a count");
  // "refined" a string: type_error.302.
  const auto refined =
      written(dir, "sweep_summary.json", edited(seed, "\"refined\": false", "\"refined\": \"no\""));
  EXPECT_HAS(errorOf([&] { files::readSweepSummary(refined); }),
             "min_eta.refined.refined: expected true or false");
}

}  // namespace
}  // namespace jumpopt
