// The knot solver (src/solve/kkt/) through MA27's entry points, called exactly as IPOPT 3.11's
// Ma27TSolverInterface calls them, against a dense reference (Eigen) on KKT-like matrices.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <vector>

#include "ma27_entry.hpp"

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

/// A symmetric matrix as MA27 triplets (1-based), upper or lower at random, some split in two.
struct Triplets {
  int n = 0;
  std::vector<int> rows, cols;
  std::vector<double> values;
};

Triplets toTriplets(const MatrixXd& a, const MatrixXd& pattern, std::mt19937& rng) {
  Triplets t;
  t.n = static_cast<int>(a.rows());
  std::bernoulli_distribution coin(0.5), split(0.1);
  for (int j = 0; j < t.n; ++j)
    for (int i = j; i < t.n; ++i) {
      if (pattern(i, j) == 0) continue;
      const bool upper = coin(rng);
      const int r = upper ? j : i, c = upper ? i : j;
      if (split(rng)) {  // a duplicate: MA27 sums them
        t.rows.push_back(r + 1), t.cols.push_back(c + 1), t.values.push_back(0.25 * a(i, j));
        t.rows.push_back(c + 1), t.cols.push_back(r + 1), t.values.push_back(0.75 * a(i, j));
      } else {
        t.rows.push_back(r + 1), t.cols.push_back(c + 1), t.values.push_back(a(i, j));
      }
    }
  return t;
}

/// The MA27 calls of Ma27TSolverInterface: analyse, size A and IW from INFO(5) and INFO(6),
/// factor with u = pivtol, then solve on request.
class Ma27Session {
 public:
  explicit Ma27Session(const Triplets& t) : t_(t) {
    jumpopt_kkt_ma27id(icntl_, cntl_);
    icntl_[0] = icntl_[1] = 0;
    int n = t.n, nz = static_cast<int>(t.values.size());
    liw_ = 2 * (2 * nz + 3 * n + 1);
    iw_.assign(liw_, 0);
    ikeep_.assign(3 * n, 0);
    std::vector<int> iw1(2 * n);
    int iflag = 0, info[20];
    double ops = 0;
    jumpopt_kkt_ma27ad(&n, &nz, t.rows.data(), t.cols.data(), iw_.data(), &liw_, ikeep_.data(),
                       iw1.data(), &nsteps_, &iflag, icntl_, cntl_, info, &ops);
    EXPECT_EQ(info[0], 0);
    liw_ = 5 * info[5];
    iw_.assign(liw_, 0);
    la_ = std::max(nz, 5 * info[4]);
    a_.assign(la_, 0.0);
  }

  /// Returns INFO(1); `negative` = INFO(15), `rank` = INFO(2).
  int factor(double pivtol, int& negative, int& rank) {
    int n = t_.n, nz = static_cast<int>(t_.values.size()), info[20];
    std::copy(t_.values.begin(), t_.values.end(), a_.begin());
    std::vector<int> iw1(2 * n);
    cntl_[0] = pivtol;
    jumpopt_kkt_ma27bd(&n, &nz, t_.rows.data(), t_.cols.data(), a_.data(), &la_, iw_.data(), &liw_,
                       ikeep_.data(), &nsteps_, &maxfrt_, iw1.data(), icntl_, cntl_, info);
    negative = info[14];
    rank = info[1];
    return info[0];
  }

  VectorXd solve(VectorXd rhs) {
    int n = t_.n;
    std::vector<double> w(maxfrt_);
    std::vector<int> iw1(nsteps_);
    jumpopt_kkt_ma27cd(&n, a_.data(), &la_, iw_.data(), &liw_, w.data(), &maxfrt_, rhs.data(),
                       iw1.data(), &nsteps_, icntl_, cntl_);
    return rhs;
  }

 private:
  const Triplets& t_;
  int icntl_[30];
  double cntl_[5];
  int liw_ = 0, la_ = 0, nsteps_ = 0, maxfrt_ = 0;
  std::vector<int> iw_, ikeep_;
  std::vector<double> a_;
};

/// A collocation-like KKT matrix: `knots` knots of `nx` variables (Hessian block, indefinite
/// unless `convex`) and `nc` constraint rows coupling knot k with knot k + 1 (zero diagonal: a
/// saddle point, whose rows need 2×2 pivots or a partner in the next block), plus `design`
/// variables coupled to everything. The rows are shuffled so that no order is given away.
struct Kkt {
  MatrixXd a, pattern;
};

Kkt makeKkt(int knots, int nx, int nc, int design, bool convex, std::mt19937& rng) {
  std::normal_distribution<double> normal;
  const int nxs = knots * nx, ncs = (knots - 1) * nc, n = nxs + ncs + design;
  MatrixXd a = MatrixXd::Zero(n, n), pattern = MatrixXd::Zero(n, n);
  auto put = [&](int i, int j, double v) {
    a(i, j) = a(j, i) = v;
    pattern(i, j) = pattern(j, i) = 1;
  };
  for (int k = 0; k < knots; ++k)
    for (int i = 0; i < nx; ++i)
      for (int j = 0; j <= i; ++j)
        put(k * nx + i, k * nx + j,
            i == j ? (convex ? 3.0 + normal(rng) * 0.5 : normal(rng)) : 0.3 * normal(rng));
  for (int k = 0; k + 1 < knots; ++k)
    for (int r = 0; r < nc; ++r) {
      const int row = nxs + k * nc + r;
      for (int j = 0; j < 2 * nx; ++j) put(row, k * nx + j, normal(rng));
      pattern(row, row) = 1;  // structurally present, numerically zero (IPOPT's -δc slot)
    }
  for (int d = 0; d < design; ++d) {
    const int col = nxs + ncs + d;
    for (int i = 0; i < n; ++i) put(i, col, i == col ? 1.0 + normal(rng) : 0.1 * normal(rng));
  }
  std::vector<int> shuffle(n);
  for (int i = 0; i < n; ++i) shuffle[i] = i;
  std::shuffle(shuffle.begin(), shuffle.end(), rng);
  Kkt out{MatrixXd(n, n), MatrixXd(n, n)};
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      out.a(i, j) = a(shuffle[i], shuffle[j]);
      out.pattern(i, j) = pattern(shuffle[i], shuffle[j]);
    }
  return out;
}

int negativeEigenvalues(const MatrixXd& a) {
  const VectorXd eig = Eigen::SelfAdjointEigenSolver<MatrixXd>(a).eigenvalues();
  return static_cast<int>((eig.array() < 0).count());
}

/// Backward stability of the solve: the residual against ‖A‖‖x‖ + ‖b‖. Bunch–Kaufman inside a
/// block is backward stable; the multipliers into the rest are at most 1/u = 1e8 (the threshold
/// test), which can amplify rounding (1e-16) to about 1e-8 in the worst case. A wrong solve leaves
/// a relative residual of order 1, so 1e-7 separates the two.
double relativeResidual(const MatrixXd& a, const VectorXd& x, const VectorXd& b) {
  return (a * x - b).norm() / (a.norm() * x.norm() + b.norm());
}

TEST(KktFactor, InertiaAndSolveMatchDenseOnRandomKkt) {
  std::mt19937 rng(7);
  int delayed = 0;
  double worst = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int knots = 3 + trial % 9, nx = 2 + trial % 4, nc = 1 + trial % nx, design = trial % 3;
    const Kkt kkt = makeKkt(knots, nx, nc, design, trial % 2 == 0, rng);
    const Triplets t = toTriplets(kkt.a, kkt.pattern, rng);
    Ma27Session session(t);
    int negative = -1, rank = -1;
    ASSERT_EQ(session.factor(1e-8, negative, rank), 0) << "trial " << trial;
    EXPECT_EQ(negative, negativeEigenvalues(kkt.a)) << "trial " << trial;
    delayed += jumpopt::kkt::lastMa27Statistics().delayed_pivots;
    const VectorXd b = VectorXd::Random(t.n);
    const double res = relativeResidual(kkt.a, session.solve(b), b);
    worst = std::max(worst, res);
    EXPECT_LT(res, 1e-7) << "trial " << trial;
  }
  // The saddle-point rows must have sent some pivots on to the next front: else delaying went
  // untested here.
  EXPECT_GT(delayed, 0);
  std::printf("worst relative residual %.3g, %d delayed pivots\n", worst, delayed);
}

TEST(KktFactor, WideFrontsMatchDenseAtEveryPivotTolerance) {
  // Fronts of up to about 150 variables with more candidates than one window of pivots (32), so
  // that the window grows and the panel's product updates the other candidates, and the rest of
  // each front (the next block and the border) is updated by one product at the end. The panels
  // mix 1×1 and 2×2 pivots (the zero-diagonal constraint rows), and u = 0.1 and 0.5 make the
  // threshold test reject enough pivots to delay some to the next front.
  std::mt19937 rng(13);
  int delayed = 0, largest = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const int knots = 4 + trial % 4, nx = 10 + 6 * (trial % 6), nc = 3 + trial % 8;
    const int design = trial % 4;
    const Kkt kkt = makeKkt(knots, nx, std::min(nc, nx), design, trial % 3 == 0, rng);
    const Triplets t = toTriplets(kkt.a, kkt.pattern, rng);
    const int expected = negativeEigenvalues(kkt.a);
    for (double u : {1e-8, 0.1, 0.5}) {
      Ma27Session session(t);
      int negative = -1, rank = -1;
      ASSERT_EQ(session.factor(u, negative, rank), 0) << "trial " << trial << " u " << u;
      EXPECT_EQ(negative, expected) << "trial " << trial << " u " << u;
      delayed += jumpopt::kkt::lastMa27Statistics().delayed_pivots;
      largest = std::max(largest, jumpopt::kkt::lastMa27Statistics().largest_front);
      const VectorXd b = VectorXd::Random(t.n);
      EXPECT_LT(relativeResidual(kkt.a, session.solve(b), b), 1e-7)
          << "trial " << trial << " u " << u;
    }
  }
  EXPECT_GT(delayed, 0);
  EXPECT_GE(largest, 80);  // else no front had candidates beyond the first window of 32
}

TEST(KktFactor, BorderTakesTheDesignRowsNotAKnotsDenseRows) {
  // A chain of knots whose variables each meet a few others of their knot and of the next one
  // (the sparse rows of a KKT matrix) with, at every knot, one dense constraint row over that
  // knot's and the next knot's variables (like a wide robot's dynamics row), and two design
  // variables that meet every knot. Both kinds have degrees far above the median (82 and n − 1
  // against about 14); only the design variables reach along the whole chain, and only they
  // belong in the border, which every front carries.
  std::mt19937 rng(17);
  std::normal_distribution<double> normal;
  const int knots = 12, nx = 40, design = 2;
  const int dense_rows = knots - 1, n = knots * nx + dense_rows + design;
  MatrixXd a = MatrixXd::Zero(n, n), pattern = MatrixXd::Zero(n, n);
  auto put = [&](int i, int j, double v) {
    a(i, j) = a(j, i) = v;
    pattern(i, j) = pattern(j, i) = 1;
  };
  std::uniform_int_distribution<int> pick(0, nx - 1);
  for (int k = 0; k < knots; ++k)
    for (int i = 0; i < nx; ++i) {
      const int v = k * nx + i;
      put(v, v, 4.0 + normal(rng));
      for (int c = 0; c < 3; ++c) {
        const int w = k * nx + pick(rng);
        if (w != v) put(v, w, 0.3 * normal(rng));
      }
      if (k + 1 < knots)
        for (int c = 0; c < 2; ++c) put(v, (k + 1) * nx + pick(rng), 0.3 * normal(rng));
    }
  for (int k = 0; k + 1 < knots; ++k) {
    const int row = knots * nx + k;
    for (int j = 0; j < 2 * nx; ++j) put(row, k * nx + j, normal(rng));
    pattern(row, row) = 1;
  }
  for (int d = 0; d < design; ++d) {
    const int col = n - design + d;
    for (int i = 0; i < n; ++i) put(i, col, i == col ? 1.0 + normal(rng) : 0.1 * normal(rng));
  }
  const Triplets t = toTriplets(a, pattern, rng);
  Ma27Session session(t);
  int negative = -1, rank = -1;
  ASSERT_EQ(session.factor(1e-8, negative, rank), 0);
  EXPECT_EQ(jumpopt::kkt::lastMa27Statistics().border, design);
  EXPECT_EQ(negative, negativeEigenvalues(a));
  const VectorXd b = VectorXd::Random(n);
  EXPECT_LT(relativeResidual(a, session.solve(b), b), 1e-7);
}

TEST(KktFactor, ZeroDiagonalChainNeedsTwoByTwoPivots) {
  // The path graph with a zero diagonal: every 1×1 pivot is zero; an even order is nonsingular
  // (eigenvalues 2 cos(kπ/(n+1)), half of them negative).
  std::mt19937 rng(3);
  for (int n : {2, 10, 64, 130}) {
    MatrixXd a = MatrixXd::Zero(n, n), pattern = MatrixXd::Zero(n, n);
    for (int i = 0; i + 1 < n; ++i) a(i, i + 1) = a(i + 1, i) = 1.0;
    pattern = a;
    pattern.diagonal().setOnes();
    const Triplets t = toTriplets(a, pattern, rng);
    Ma27Session session(t);
    int negative = -1, rank = -1;
    ASSERT_EQ(session.factor(1e-8, negative, rank), 0) << n;
    EXPECT_EQ(negative, n / 2) << n;
    const VectorXd b = VectorXd::Random(n);
    EXPECT_LT(relativeResidual(a, session.solve(b), b), 1e-7) << n;
  }
}

TEST(KktFactor, SingularMatrixReportsItsRank) {
  // A constraint row whose entries are all zero (a constraint with a vanishing gradient): rank
  // n − 1, which MA27 reports as INFO(1) = 3, INFO(2) = rank, so that IPOPT perturbs the
  // constraint block. Like MA27 (CNTL(3) = 0), only a pivot that is zero to far below rounding
  // counts: a row that merely repeats another leaves a pivot of rounding noise, whose sign IPOPT's
  // inertia check judges (see BlockLdlt::zero_pivot).
  std::mt19937 rng(11);
  Kkt kkt = makeKkt(6, 3, 2, 1, true, rng);
  const int n = static_cast<int>(kkt.a.rows());
  int row = -1;
  for (int i = 0; i < n && row < 0; ++i)
    if (kkt.a(i, i) == 0) row = i;  // a constraint row (zero diagonal)
  ASSERT_GE(row, 0);
  const MatrixXd regular = kkt.a;
  kkt.a.row(row).setZero();
  kkt.a.col(row).setZero();
  const Triplets t = toTriplets(kkt.a, kkt.pattern, rng);
  Ma27Session session(t);
  int negative = -1, rank = -1;
  EXPECT_EQ(session.factor(1e-8, negative, rank), 3);
  EXPECT_EQ(rank, n - 1);

  // Near-singular: the row's entries at 1e-7 of their values. Nonsingular, and the inertia is the
  // dense one's (the smallest eigenvalue, about 1e-14 · ‖A‖ ≈ 1e-13, is above rounding).
  MatrixXd near = kkt.a;
  near.row(row) = 1e-7 * regular.row(row);
  near.col(row) = near.row(row).transpose();
  const Triplets tn = toTriplets(near, kkt.pattern, rng);
  Ma27Session near_session(tn);
  ASSERT_EQ(near_session.factor(1e-8, negative, rank), 0);
  EXPECT_EQ(negative, negativeEigenvalues(near));
}

TEST(KktFactor, TwoSolversInOneProcessKeepTheirFactors) {
  // IPOPT may hold two MA27 instances (e.g. two solves in turn, or restoration): each finds its
  // own factor through the IW array.
  std::mt19937 rng(5);
  const Kkt first = makeKkt(8, 3, 2, 1, false, rng), second = makeKkt(5, 4, 3, 2, true, rng);
  const Triplets t1 = toTriplets(first.a, first.pattern, rng);
  const Triplets t2 = toTriplets(second.a, second.pattern, rng);
  Ma27Session s1(t1), s2(t2);
  int negative = 0, rank = 0;
  ASSERT_EQ(s1.factor(1e-8, negative, rank), 0);
  ASSERT_EQ(s2.factor(1e-8, negative, rank), 0);
  const VectorXd b1 = VectorXd::Random(t1.n), b2 = VectorXd::Random(t2.n);
  EXPECT_LT(relativeResidual(first.a, s1.solve(b1), b1), 1e-7);
  EXPECT_LT(relativeResidual(second.a, s2.solve(b2), b2), 1e-7);
}

}  // namespace
