// The process pool of the multistart (src/trajopt/start_processes.hpp, internal): every start's
// result comes back, and a start whose process throws or dies is a failed start with the reason,
// not a lost or hung multistart.
#include <gtest/gtest.h>

#include <cstdlib>
#include <stdexcept>

#include "../../src/trajopt/start_processes.hpp"

namespace {

using jumpopt::SolveResult;
using jumpopt::SolveStatus;

SolveResult solvedAt(int start) {
  SolveResult r;
  r.status = SolveStatus::Success;
  r.iterations = 10 + start;
  r.message = "start " + std::to_string(start);
  r.x = Eigen::VectorXd::Constant(3, 0.5 + start);
  r.lambda = Eigen::VectorXd::LinSpaced(4, 0.0, 1.0 * start);
  r.objective = -2.0 - start;
  return r;
}

TEST(StartProcesses, EveryStartComesBackWhateverItsProcessDid) {
  // Two at a time over five starts: start 1 aborts (SIGABRT), start 3 throws.
  const auto results = jumpopt::trajopt::detail::solveInChildProcesses(5, 2, [](int start) -> SolveResult {
    if (start == 1) std::abort();
    if (start == 3) throw std::runtime_error("the guess was not finite");
    return solvedAt(start);
  });
  ASSERT_EQ(results.size(), 5u);
  for (int start : {0, 2, 4}) {
    const SolveResult expected = solvedAt(start);
    EXPECT_EQ(results[start].status, SolveStatus::Success) << start;
    EXPECT_EQ(results[start].iterations, expected.iterations);
    EXPECT_EQ(results[start].message, expected.message);
    EXPECT_EQ(results[start].x, expected.x);  // bit for bit through the pipe
    EXPECT_EQ(results[start].lambda, expected.lambda);
    EXPECT_EQ(results[start].objective, expected.objective);
  }
  EXPECT_EQ(results[1].status, SolveStatus::InternalError);
  EXPECT_NE(results[1].message.find("signal 6"), std::string::npos) << results[1].message;
  EXPECT_EQ(results[3].status, SolveStatus::InternalError);
  EXPECT_NE(results[3].message.find("the guess was not finite"), std::string::npos) << results[3].message;
}

}  // namespace
