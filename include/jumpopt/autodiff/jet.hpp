#pragma once
/// @file
/// A forward-mode automatic-differentiation number of second order: value, gradient and Hessian
/// with respect to up to `Capacity` seed directions, stored inline (no allocation).
///
/// Why not Eigen's AutoDiffScalar: its derivative vector allocates unless fixed, and nesting it
/// for second order stores the full n x n Hessian with n+1 copies of the gradient. The NLP needs
/// the Hessian of small per-knot functions (the dynamics at one knot has 2 n inputs) thousands
/// of times per solve; the packed lower triangle here is about half the work, and a constant
/// (a model parameter, a literal) carries no derivative at all and costs a plain double.
///
/// A jet's size() is its span: the number of leading directions in which its gradient and
/// Hessian may be non-zero (0 for a constant); the entries beyond the span are zero and neither
/// stored nor computed. Direction d is seeded with span d + 1, and an operation's result spans
/// the longer of its operands. The transcription seeds a knot's q before its q̇, so the mass
/// matrix, the constraint Jacobian and the kinematic positions, which depend on q only, carry a
/// Hessian of n(n+1)/2 entries instead of 2n(2n+1)/2: a quarter of the work (bench/README.md,
/// "Derivatives"). Comparisons compare values only, as a taping-free forward mode must.
#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>

#include <Eigen/Core>

namespace jumpopt {

template <int Capacity>
class Jet {
 public:
  static constexpr int kCapacity = Capacity;
  static constexpr int kPacked = Capacity * (Capacity + 1) / 2;

  Jet() = default;
  Jet(double value) : value_(value) {}  // NOLINT: implicit, so that literals mix freely

  /// The variable number `direction` of `size` seeds, with value `value` (its span is
  /// direction + 1: the directions after it are zero).
  static Jet variable(double value, int direction, [[maybe_unused]] int size) {
    assert(size >= 0 && size <= Capacity && direction >= 0 && direction < size);
    Jet jet(value);
    jet.size_ = direction + 1;
    for (int i = 0; i < direction; ++i) jet.gradient_[i] = 0.0;
    jet.gradient_[direction] = 1.0;
    for (int i = 0; i < jet.packedSize(); ++i) jet.hessian_[i] = 0.0;
    return jet;
  }

  Jet(const Jet& other) { copyFrom(other); }
  Jet& operator=(const Jet& other) {
    copyFrom(other);
    return *this;
  }

  double value() const { return value_; }
  int size() const { return size_; }
  double gradient(int i) const { return i < size_ ? gradient_[i] : 0.0; }
  /// ∂²/∂x_i∂x_j, any order of i and j.
  double hessian(int i, int j) const {
    if (i < j) return hessian(j, i);
    return i < size_ ? hessian_[packed(i, j)] : 0.0;
  }
  static int packed(int i, int j) { return i * (i + 1) / 2 + j; }  // i >= j

  // --- arithmetic ---------------------------------------------------------------------------
  friend Jet operator+(const Jet& a, const Jet& b) {
    if (a.size_ < b.size_) return b + a;
    if (b.size_ == 0) return a + b.value_;
    Jet r(a);  // the longer span; the shorter adds to its leading entries
    r.value_ += b.value_;
    for (int i = 0; i < b.size_; ++i) r.gradient_[i] += b.gradient_[i];
    for (int i = 0; i < b.packedSize(); ++i) r.hessian_[i] += b.hessian_[i];
    return r;
  }
  friend Jet operator+(const Jet& a, double b) {
    Jet r(a);
    r.value_ += b;
    return r;
  }
  friend Jet operator+(double a, const Jet& b) { return b + a; }
  friend Jet operator-(const Jet& a) { return a * -1.0; }
  friend Jet operator-(const Jet& a, const Jet& b) { return a + (-b); }
  friend Jet operator-(const Jet& a, double b) { return a + (-b); }
  friend Jet operator-(double a, const Jet& b) { return (-b) + a; }

  friend Jet operator*(const Jet& a, double b) {
    Jet r(a.value_ * b);
    r.size_ = a.size_;
    for (int i = 0; i < r.size_; ++i) r.gradient_[i] = a.gradient_[i] * b;
    for (int i = 0; i < r.packedSize(); ++i) r.hessian_[i] = a.hessian_[i] * b;
    return r;
  }
  friend Jet operator*(double a, const Jet& b) { return b * a; }
  friend Jet operator*(const Jet& a, const Jet& b) {
    if (b.size_ == 0) return a * b.value_;
    if (a.size_ == 0) return b * a.value_;
    // Both span the first m directions, the longer one n: the other's entries beyond m are zero
    // and their terms are left out. The remaining terms are summed in the same order whichever
    // operand is longer, so the result is bit-identical to the sum with the zeros.
    const int n = std::max(a.size_, b.size_);
    const int m = std::min(a.size_, b.size_);
    const Jet& longer = a.size_ >= b.size_ ? a : b;
    const Jet& shorter = a.size_ >= b.size_ ? b : a;
    Jet r(a.value_ * b.value_);
    r.size_ = n;
    for (int i = 0; i < m; ++i)
      r.gradient_[i] = a.value_ * b.gradient_[i] + b.value_ * a.gradient_[i];
    for (int i = m; i < n; ++i) r.gradient_[i] = shorter.value_ * longer.gradient_[i];
    int k = 0;
    for (int i = 0; i < m; ++i) {
      const double ai = a.gradient_[i];
      const double bi = b.gradient_[i];
      for (int j = 0; j <= i; ++j, ++k) {
        r.hessian_[k] = a.value_ * b.hessian_[k] + b.value_ * a.hessian_[k] + ai * b.gradient_[j] +
                        bi * a.gradient_[j];
      }
    }
    for (int i = m; i < n; ++i) {  // rows where the shorter's gradient and Hessian are zero
      const double li = longer.gradient_[i];
      for (int j = 0; j < m; ++j, ++k)
        r.hessian_[k] = shorter.value_ * longer.hessian_[k] + li * shorter.gradient_[j];
      for (int j = m; j <= i; ++j, ++k) r.hessian_[k] = shorter.value_ * longer.hessian_[k];
    }
    return r;
  }
  friend Jet operator/(const Jet& a, double b) { return a * (1.0 / b); }
  friend Jet operator/(const Jet& a, const Jet& b) { return a * reciprocal(b); }
  friend Jet operator/(double a, const Jet& b) { return reciprocal(b) * a; }

  Jet& operator+=(const Jet& b) { return *this = *this + b; }
  Jet& operator-=(const Jet& b) { return *this = *this - b; }
  Jet& operator*=(const Jet& b) { return *this = *this * b; }
  Jet& operator/=(const Jet& b) { return *this = *this / b; }

  // --- elementary functions: f(u) with f' and f'' -------------------------------------------
  /// The chain rule of second order: ∇f = f' ∇u, ∇²f = f' ∇²u + f'' ∇u ∇uᵀ.
  static Jet compose(const Jet& u, double f, double df, double d2f) {
    Jet r(f);
    const int n = u.size_;
    r.size_ = n;
    for (int i = 0; i < n; ++i) r.gradient_[i] = df * u.gradient_[i];
    int k = 0;
    for (int i = 0; i < n; ++i) {
      const double scaled = d2f * u.gradient_[i];
      for (int j = 0; j <= i; ++j, ++k)
        r.hessian_[k] = df * u.hessian_[k] + scaled * u.gradient_[j];
    }
    return r;
  }
  friend Jet reciprocal(const Jet& u) {
    const double inv = 1.0 / u.value_;
    return compose(u, inv, -inv * inv, 2.0 * inv * inv * inv);
  }
  friend Jet sin(const Jet& u) {
    const double s = std::sin(u.value_);
    return compose(u, s, std::cos(u.value_), -s);
  }
  friend Jet cos(const Jet& u) {
    const double c = std::cos(u.value_);
    return compose(u, c, -std::sin(u.value_), -c);
  }
  friend Jet sqrt(const Jet& u) {
    const double s = std::sqrt(u.value_);
    return compose(u, s, 0.5 / s, -0.25 / (s * u.value_));
  }
  friend Jet tanh(const Jet& u) {
    const double t = std::tanh(u.value_);
    const double dt = 1.0 - t * t;
    return compose(u, t, dt, -2.0 * t * dt);
  }
  /// |u| with the derivatives of the side it is on (the kink at 0 has none).
  friend Jet abs(const Jet& u) { return u.value_ < 0.0 ? -u : u; }
  friend bool isfinite(const Jet& u) { return std::isfinite(u.value_); }

  friend bool operator<(const Jet& a, const Jet& b) { return a.value_ < b.value_; }
  friend bool operator>(const Jet& a, const Jet& b) { return a.value_ > b.value_; }
  friend bool operator<=(const Jet& a, const Jet& b) { return a.value_ <= b.value_; }
  friend bool operator>=(const Jet& a, const Jet& b) { return a.value_ >= b.value_; }
  friend bool operator==(const Jet& a, const Jet& b) { return a.value_ == b.value_; }
  friend bool operator!=(const Jet& a, const Jet& b) { return a.value_ != b.value_; }

 private:
  int packedSize() const { return size_ * (size_ + 1) / 2; }
  void copyFrom(const Jet& other) {
    value_ = other.value_;
    size_ = other.size_;
    for (int i = 0; i < size_; ++i) gradient_[i] = other.gradient_[i];
    for (int i = 0; i < packedSize(); ++i) hessian_[i] = other.hessian_[i];
  }

  double value_ = 0.0;
  int size_ = 0;
  std::array<double, Capacity> gradient_;
  std::array<double, kPacked> hessian_;
};

/// The jet types the library instantiates the dynamics for: small robots (up to 8 directions:
/// the 2-DOF legs' q and q̇) and larger ones (the biped, the quadruped, design variables).
using SmallJet = Jet<8>;
using LargeJet = Jet<24>;

/// The value of a jet (found by argument-dependent lookup from code templated on the scalar,
/// such as ModelTpl::finalize()).
template <int C>
double toDouble(const Jet<C>& x) {
  return x.value();
}

}  // namespace jumpopt

namespace Eigen {
template <int C>
struct NumTraits<jumpopt::Jet<C>> : NumTraits<double> {
  using Real = jumpopt::Jet<C>;
  using NonInteger = jumpopt::Jet<C>;
  using Nested = jumpopt::Jet<C>;
  using Literal = jumpopt::Jet<C>;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 1,
    AddCost = 3 * C,
    MulCost = 3 * C
  };
};
}  // namespace Eigen
