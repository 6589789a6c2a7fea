// The second-order jet (include/jumpopt/autodiff/jet.hpp): jets of different spans mix, and the
// result has the derivatives of the function, whichever operand spans further.
#include <gtest/gtest.h>

#include <cmath>

#include "jumpopt/autodiff/jet.hpp"

namespace {

using jumpopt::Jet;
using J = Jet<4>;

// Every value below is a short chain of exactly rounded operations on numbers of order one:
// a few ulps. 1e-13 leaves room for that and still catches any wrong or missing term (of order
// one, or a whole entry set to zero).
constexpr double kTolerance = 1e-13;

TEST(Jet, VariableSpansItsDirectionAndTheDirectionsBeforeIt) {
  const J x = J::variable(2.0, 2, 4);
  EXPECT_EQ(x.size(), 3);
  EXPECT_EQ(x.gradient(0), 0.0);
  EXPECT_EQ(x.gradient(2), 1.0);
  EXPECT_EQ(x.gradient(3), 0.0);  // beyond the span
  EXPECT_EQ(x.hessian(3, 1), 0.0);
  EXPECT_EQ(J(5.0).size(), 0);
}

// f(x, y, z) = sin(x) y + z² x / y at (0.3, 1.7, -0.8), seeded x, y, z = directions 0, 1, 3:
// the products mix spans 1, 2 and 4 in both operand orders.
TEST(Jet, MixedSpansGiveTheDerivativesOfTheFunction) {
  const double x0 = 0.3, y0 = 1.7, z0 = -0.8;
  const J x = J::variable(x0, 0, 4), y = J::variable(y0, 1, 4), z = J::variable(z0, 3, 4);
  const J f = sin(x) * y + z * z * x / y;
  const J g = y * sin(x) + x * (z * z) / y;  // the same, operands swapped
  EXPECT_EQ(f.size(), 4);
  const double s = std::sin(x0), c = std::cos(x0);
  const double value = s * y0 + z0 * z0 * x0 / y0;
  // gradient in (x, y, -, z) and the Hessian's lower triangle, by hand
  const double grad[4] = {c * y0 + z0 * z0 / y0, s - z0 * z0 * x0 / (y0 * y0), 0.0,
                          2.0 * z0 * x0 / y0};
  const double hess[4][4] = {{-s * y0, 0, 0, 0},
                             {c - z0 * z0 / (y0 * y0), 2.0 * z0 * z0 * x0 / (y0 * y0 * y0), 0, 0},
                             {0, 0, 0, 0},
                             {2.0 * z0 / y0, -2.0 * z0 * x0 / (y0 * y0), 0, 2.0 * x0 / y0}};
  for (const J& jet : {f, g}) {
    EXPECT_NEAR(jet.value(), value, kTolerance);
    for (int i = 0; i < 4; ++i) {
      EXPECT_NEAR(jet.gradient(i), grad[i], kTolerance) << i;
      for (int j = 0; j <= i; ++j) {
        EXPECT_NEAR(jet.hessian(i, j), hess[i][j], kTolerance) << i << ", " << j;
        EXPECT_EQ(jet.hessian(j, i), jet.hessian(i, j));
      }
    }
  }
}

// A function of the leading directions only keeps their span: the saving the span exists for.
TEST(Jet, AFunctionOfTheLeadingDirectionsKeepsTheirSpan) {
  const J q = J::variable(0.5, 0, 4), v = J::variable(2.0, 2, 4);
  const J mass_like = cos(q) * 3.0 + q * q;
  EXPECT_EQ(mass_like.size(), 1);
  const J momentum = mass_like * v;
  EXPECT_EQ(momentum.size(), 3);
  EXPECT_NEAR(momentum.hessian(2, 0), -3.0 * std::sin(0.5) + 2.0 * 0.5, kTolerance);
  EXPECT_EQ(momentum.hessian(2, 2), 0.0);
  const J sum = v + mass_like;  // the longer operand first, and the shorter
  EXPECT_EQ(sum.size(), 3);
  EXPECT_NEAR(sum.gradient(0), -3.0 * std::sin(0.5) + 1.0, kTolerance);
  EXPECT_EQ((mass_like + v).gradient(2), 1.0);
  EXPECT_EQ((mass_like - v).gradient(2), -1.0);
}

}  // namespace
