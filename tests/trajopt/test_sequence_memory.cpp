// The sequence NLP's memory (issue 21, branch mem7): building the backflip's NLP and evaluating
// its derivatives once holds tens of megabytes, not the hundreds its linear rows took when
// their constant coefficients were evaluated in second-order jets (bench/README.md, "The
// sequence NLP's memory").
#include <gtest/gtest.h>

#include <malloc.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <new>
#include <string>

#include "jumpopt/io/task_file.hpp"
#include "jumpopt/trajopt/sequence_problem.hpp"

// Every allocation of this test binary counted by its usable size (glibc's malloc_usable_size,
// the same on allocation and release), so that a test can read the most held at once. GCC takes
// the replaced operator delete's free() for a mismatch with new wherever it inlines both.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
namespace {
std::atomic<long> held_bytes{0};
std::atomic<long> peak_bytes{0};

void count(void* p) {
  const long now = held_bytes += static_cast<long>(malloc_usable_size(p));
  long peak = peak_bytes.load();
  while (now > peak && !peak_bytes.compare_exchange_weak(peak, now)) {
  }
}
void release(void* p) {
  if (p == nullptr) return;
  held_bytes -= static_cast<long>(malloc_usable_size(p));
  std::free(p);
}
}  // namespace
void* operator new(std::size_t size) {
  void* p = std::malloc(size ? size : 1);
  if (p == nullptr) throw std::bad_alloc();
  count(p);
  return p;
}
void operator delete(void* p) noexcept { release(p); }
void operator delete(void* p, std::size_t) noexcept { release(p); }

namespace jumpopt::trajopt {
namespace {

const std::string kBackflip =
    std::string(JUMPOPT_SOURCE_DIR) + "/examples/tasks/biped_backflip.yaml";

/// The most bytes held at once by `work`, above what was held before it.
template <class Work>
long peakBytesOf(Work&& work) {
  const long before = held_bytes.load();
  peak_bytes = before;
  work();
  return peak_bytes.load() - before;
}

// The backflip: 28 knots, 483 linear rows over 298 variables (the continuity, force, motor and
// goal rows, one term). Its linear rows' coefficients in LargeJets (2.6 kB each) took
// 2 x 377 MB while the sparsity was found: this test measured 757 MB so; in doubles they take
// 1.2 MB, and the whole build and one evaluation of every derivative 5.7 MB. 64 MB leaves room
// for other growth and still fails on the jets.
TEST(SequenceMemory, TheBackflipsNlpAndItsDerivativesHoldLessThan64MB) {
  const JumpTask task = loadTaskFile(kBackflip).task;
  constexpr long kLimit = 64L << 20;
  const long peak = peakBytesOf([&] {
    SequenceProblem problem(task);
    const Eigen::VectorXd x = problem.guess();
    Eigen::VectorXd gradient(problem.numVariables());
    Eigen::VectorXd jacobian(problem.jacobianSparsity().size());
    Eigen::VectorXd hessian(problem.hessianSparsity().size());
    const Eigen::VectorXd lambda = Eigen::VectorXd::Ones(problem.numConstraints());
    problem.objectiveGradient(x, gradient);
    problem.jacobianValues(x, jacobian);
    problem.hessianValues(x, 1.0, lambda, hessian);
    EXPECT_TRUE(gradient.allFinite() && jacobian.allFinite() && hessian.allFinite());
  });
  EXPECT_LT(peak, kLimit) << "peak " << peak / 1e6 << " MB";
}

}  // namespace
}  // namespace jumpopt::trajopt
