#pragma once
// What the sequence NLP's tests share: the derivative check at a point and away from it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "jumpopt/solve/derivative_check.hpp"
#include "jumpopt/trajopt/sequence_problem.hpp"

namespace jumpopt::test {

/// As test_jump_problem's: central differences with a relative step of 1e-6 leave ≤ 1e-7 on rows
/// of forces ~10 N and accelerations ~100 m/s²; a wrong term gives ≥ 1e-3.
inline constexpr double kSequenceDerivativeTolerance = 1e-5;

/// The NLP's derivatives exact at x (usually the guess) and at x moved by up to 5 % of each
/// variable (at least 0.05): the guess's flight is a parabola and its stances are at rest, where
/// some terms' derivatives vanish.
inline void expectExactDerivatives(trajopt::SequenceProblem& problem, Eigen::VectorXd x,
                                   unsigned seed = 7) {
  const DerivativeCheckReport at_x = checkDerivatives(problem, x);
  EXPECT_TRUE(at_x.passes(kSequenceDerivativeTolerance)) << at_x.summary();
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> noise(-0.05, 0.05);
  for (int i = 0; i < x.size(); ++i) x[i] += noise(random) * std::max(1.0, std::abs(x[i]));
  const DerivativeCheckReport away = checkDerivatives(problem, x);
  EXPECT_TRUE(away.passes(kSequenceDerivativeTolerance)) << away.summary();
}

}  // namespace jumpopt::test
