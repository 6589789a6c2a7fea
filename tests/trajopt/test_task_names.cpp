// One table of names per choice: the transcriptions and schemes (trajopt/jump_task.hpp) and the
// height metric (sim/height_metric.hpp), read by the task file, the CLI and written to
// solution.json from there.
#include <gtest/gtest.h>

#include <optional>
#include <string>

#include "jumpopt/input_error.hpp"
#include "jumpopt/io/task_file.hpp"
#include "jumpopt/sim/grid_search.hpp"
#include "jumpopt/sim/height_metric.hpp"
#include "jumpopt/trajopt/jump_task.hpp"

namespace jumpopt {
namespace {

using trajopt::Scheme;
using trajopt::Transcription;

TEST(TaskNames, EveryTranscriptionAndSchemeHasOneNameThatReadsBack) {
  for (const Transcription t :
       {Transcription::Consistent, Transcription::Paper, Transcription::AccelerationLevel}) {
    EXPECT_EQ(trajopt::transcriptionFromName(trajopt::transcriptionName(t)), t);
  }
  for (const Scheme s : {Scheme::Trapezoidal, Scheme::HermiteSimpson}) {
    EXPECT_EQ(trajopt::schemeFromName(trajopt::schemeName(s)), s);
  }
  EXPECT_STREQ(trajopt::transcriptionName(Transcription::Consistent), "projected");
  EXPECT_STREQ(trajopt::schemeName(Scheme::HermiteSimpson), "hermite_simpson");
  EXPECT_EQ(trajopt::transcriptionFromName("Acceleration"), std::nullopt);  // names are exact
  EXPECT_EQ(trajopt::schemeFromName(""), std::nullopt);
  EXPECT_EQ(trajopt::namesText(trajopt::kTranscriptionNames), "acceleration, projected or paper");
  EXPECT_EQ(trajopt::namesText(trajopt::kSchemeNames), "trapezoidal or hermite_simpson");
}

TEST(TaskNames, TheTaskFileReadsTheTablesNames) {
  const std::string robots = std::string(JUMPOPT_SOURCE_DIR) + "/robots";
  for (const auto& [value, name] : trajopt::kTranscriptionNames) {
    const TaskFile file =
        parseTaskFile(std::string("robot: two_dof_leg.yaml\ntranscription: ") + name + "\n",
                      "task.yaml", robots);
    EXPECT_EQ(file.task.transcription, value) << name;
  }
  for (const auto& [value, name] : trajopt::kSchemeNames) {
    const TaskFile file =
        parseTaskFile(std::string("robot: two_dof_leg.yaml\nscheme: ") + name + "\n", "task.yaml",
                      robots);
    EXPECT_EQ(file.task.scheme, value) << name;
  }
  try {
    parseTaskFile("robot: two_dof_leg.yaml\ntranscription: projection\n", "task.yaml", robots);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("expected one of acceleration, projected, paper"),
              std::string::npos)
        << e.what();
  }
}

TEST(TaskNames, OneHeightMetricWithEachCallersOwnDefault) {
  EXPECT_STREQ(sim::toString(sim::HeightMetric::Body), "body");
  EXPECT_STREQ(sim::toString(sim::HeightMetric::CentreOfMass), "com");
  EXPECT_EQ(sim::heightMetricFromName("com"), sim::HeightMetric::CentreOfMass);
  EXPECT_EQ(sim::heightMetricFromName("body"), sim::HeightMetric::Body);
  EXPECT_EQ(sim::heightMetricFromName("CoM"), std::nullopt);
  // The paper's search measures the CoM (eq. 10), a task the body (eq. 11), as before the two
  // enums became one.
  EXPECT_EQ(sim::JumpSearchOptions{}.metric, sim::HeightMetric::CentreOfMass);
  EXPECT_EQ(trajopt::JumpTask{}.height_metric, trajopt::HeightMetric::Body);
}

}  // namespace
}  // namespace jumpopt
