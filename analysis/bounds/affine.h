#pragma once
/// @file
/// First-order affine forms over a box of configurations (affine arithmetic,
/// Comba and Stolfi, with interval coefficients): a quantity x(q) of the
/// box q = c + diag(rho) eps, eps in [-1, 1]^m, is held as
///     x(q) in x0 + sum_k a_k eps_k + r,
/// x0, a_k and r intervals (for each q, some values in them make it an
/// equality). Sums are exact in this form; a product keeps the first-order
/// terms and bounds the second-order ones into r; 1/x and sqrt(x) keep their
/// first-order Taylor term and bound the rest by the exact remainder formula
/// over the range of x. So a quantity's excess over its true range shrinks
/// with the square of the box's size, where plain intervals shrink it only
/// linearly (they forget that two entries move together as q moves).
///
/// The intervals are CGAL's unprotected Interval_nt: every computation with
/// Affine runs inside a RoundingGuard (the processor rounding upward, as
/// CGAL requires; doubles computed there round upward too).

#include <algorithm>
#include <array>

#include <CGAL/Interval_nt.h>

#include "model/interval.h"

namespace apverify::analysis::bounds {

/// Upward rounding for the scope (CGAL::Protect_FPU_rounding).
using RoundingGuard = CGAL::Protect_FPU_rounding<true>;
/// An interval whose operations assume upward rounding (in a RoundingGuard).
using FastInterval = CGAL::Interval_nt<false>;

class Affine {
 public:
  static constexpr int kMaxSymbols = 16;  ///< dofs of a box at most
  using I = FastInterval;

  Affine() : x0_(0), r_(0) {}
  Affine(double d) : x0_(d), r_(0) {}  // NOLINT: a constant converts implicitly
  explicit Affine(const I& x) : x0_(x), r_(0) {}
  explicit Affine(const model::Interval& x) : x0_(x.inf(), x.sup()), r_(0) {}

  /// x0 + a eps_k: a box's coordinate (centre x0, half width a).
  static Affine Symbol(const I& x0, const I& a, int k) {
    Affine z(x0);
    z.m_ = k + 1;
    for (int j = 0; j < k; ++j) z.a_[j] = I(0);
    z.a_[k] = a;
    return z;
  }
  /// x0 + a eps_k + b eps_k^2 + r (b eps_k^2 kept as b [0, 1] in r).
  static Affine Variable(const I& x0, const I& a, const I& b, int k, const I& r) {
    Affine z = Symbol(x0, a, k);
    z.r_ = r + b * I(0, 1);
    return z;
  }

  const I& centre() const { return x0_; }
  const I& remainder() const { return r_; }
  int symbols() const { return m_; }
  I coefficient(int k) const { return k < m_ ? a_[k] : I(0); }

  /// The deviation from the centre over the box: sum_k a_k eps_k + r.
  I Deviation() const {
    I s(0);
    for (int k = 0; k < m_; ++k) s += I(CGAL::magnitude(a_[k]));
    return I(-s.sup(), s.sup()) + r_;
  }
  /// Every value x takes over the box (enclosed).
  I Range() const { return x0_ + Deviation(); }
  double Lower() const { return Range().inf(); }
  double Upper() const { return Range().sup(); }

  Affine operator-() const {
    Affine z(*this);
    z.x0_ = -x0_;
    z.r_ = -r_;
    for (int k = 0; k < m_; ++k) z.a_[k] = -a_[k];
    return z;
  }
  Affine& operator+=(const Affine& y) { return *this = Add(*this, y, 1); }
  Affine& operator-=(const Affine& y) { return *this = Add(*this, y, -1); }
  Affine& operator*=(const Affine& y) { return *this = *this * y; }
  friend Affine operator+(const Affine& x, const Affine& y) { return Add(x, y, 1); }
  friend Affine operator-(const Affine& x, const Affine& y) { return Add(x, y, -1); }
  friend Affine operator*(const Affine& x, const Affine& y);
  friend Affine operator/(const Affine& x, const Affine& y) { return x * Reciprocal(y); }
  /// x^2: the second-order part bounded as a square (>= 0).
  friend Affine Square(const Affine& x);
  /// 1/x, for x whose range excludes 0 (else every value: an unbounded form).
  friend Affine Reciprocal(const Affine& x);
  /// sqrt(x), for x whose range lies above 0 (else sqrt of its range, as an
  /// interval: x is then known to be >= 0, a sum of squares).
  friend Affine Sqrt(const Affine& x);

 private:
  static Affine Add(const Affine& x, const Affine& y, int sign) {
    Affine z;
    z.m_ = std::max(x.m_, y.m_);
    z.x0_ = sign > 0 ? x.x0_ + y.x0_ : x.x0_ - y.x0_;
    z.r_ = sign > 0 ? x.r_ + y.r_ : x.r_ - y.r_;
    for (int k = 0; k < z.m_; ++k) {
      const I a = x.coefficient(k), b = y.coefficient(k);
      z.a_[k] = sign > 0 ? a + b : a - b;
    }
    return z;
  }
  I x0_, r_;
  int m_{0};
  std::array<I, kMaxSymbols> a_;
};

/// x's range as a (protected) model::Interval.
inline model::Interval RangeOf(const Affine& x) {
  const FastInterval r = x.Range();
  return model::Interval(r.inf(), r.sup());
}

}  // namespace apverify::analysis::bounds
