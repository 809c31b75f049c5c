#pragma once
/// @file
/// Second-order Taylor forms over a box of configurations (Taylor models of
/// order 2 with interval coefficients): a quantity x(q) of the box
/// q = c + diag(rho) eps, eps in [-1, 1]^m, is held as
///     x(q) in x0 + sum_k a_k eps_k + sum_{j <= k} b_jk eps_j eps_k + r,
/// every coefficient an interval (for each q, some values in them make it an
/// equality). Sums are exact in this form; a product keeps every term up to
/// the second order and bounds the third and fourth into r; 1/x and
/// sqrt(x) keep their second-order Taylor polynomial and bound the rest by
/// the exact remainder over the range of x. A quantity's excess over its
/// true range then shrinks with the cube of the box's size: a kinematic
/// chain with arms of metres stays tight over boxes of a tenth of a radian,
/// where affine forms (affine.h) already lose their second-order terms'
/// signs.
///
/// Every computation with Taylor2 runs inside a RoundingGuard (affine.h).

#include <algorithm>
#include <array>

#include "analysis/bounds/affine.h"

namespace apverify::analysis::bounds {

class Taylor2 {
 public:
  static constexpr int kMaxSymbols = 8;  ///< dofs of a box at most
  static constexpr int kMaxPairs = kMaxSymbols * (kMaxSymbols + 1) / 2;
  using I = FastInterval;

  Taylor2() : x0_(0), r_(0) {}
  Taylor2(double d) : x0_(d), r_(0) {}  // NOLINT: a constant converts implicitly
  explicit Taylor2(const I& x) : x0_(x), r_(0) {}
  explicit Taylor2(const model::Interval& x) : x0_(x.inf(), x.sup()), r_(0) {}

  /// x0 + a eps_k + b eps_k^2 + r: a joint's sine, cosine or position.
  static Taylor2 Variable(const I& x0, const I& a, const I& b, int k, const I& r);

  const I& centre() const { return x0_; }
  const I& remainder() const { return r_; }
  int symbols() const { return m_; }
  I coefficient(int k) const { return k < m_ ? a_[k] : I(0); }

  /// Every value x - x0 takes over the box (enclosed): each variable's
  /// a_k eps + b_kk eps^2 by its exact range over [-1, 1], the cross terms by
  /// |b_jk|, and r.
  I Deviation() const;
  I Range() const { return x0_ + Deviation(); }
  double Lower() const { return Range().inf(); }
  double Upper() const { return Range().sup(); }

  Taylor2 operator-() const;
  Taylor2& operator+=(const Taylor2& y) { return *this = Add(*this, y, 1); }
  Taylor2& operator-=(const Taylor2& y) { return *this = Add(*this, y, -1); }
  Taylor2& operator*=(const Taylor2& y) { return *this = *this * y; }
  friend Taylor2 operator+(const Taylor2& x, const Taylor2& y) { return Add(x, y, 1); }
  friend Taylor2 operator-(const Taylor2& x, const Taylor2& y) { return Add(x, y, -1); }
  friend Taylor2 operator*(const Taylor2& x, const Taylor2& y);
  friend Taylor2 operator/(const Taylor2& x, const Taylor2& y) { return x * Reciprocal(y); }
  friend Taylor2 Square(const Taylor2& x) { return x * x; }
  /// 1/x, for x whose range excludes 0 (else every value: unbounded).
  friend Taylor2 Reciprocal(const Taylor2& x);
  /// sqrt(x), for x whose range lies above 0 (else sqrt of its range, as a
  /// constant form: x is then known to be >= 0, a sum of squares).
  friend Taylor2 Sqrt(const Taylor2& x);

 private:
  static int Pair(int j, int k) { return k * (k + 1) / 2 + j; }  // j <= k
  static Taylor2 Add(const Taylor2& x, const Taylor2& y, int sign);
  // x0 * y, for the interval x0 (y's every coefficient scaled).
  static Taylor2 Scaled(const I& x0, const Taylor2& y);
  // The ranges of the linear and of the quadratic part alone.
  I LinearRange() const;
  I QuadraticRange() const;
  bool IsConstant() const { return m_ == 0 && r_.inf() == 0 && r_.sup() == 0; }
  void CacheRanges() const;
  I x0_, r_;
  int m_{0};
  // LinearRange, QuadraticRange and Deviation, computed once when first
  // asked for (a form takes part in many products).
  mutable bool cached_{false};
  mutable I linear_, quadratic_, deviation_;
  std::array<I, kMaxSymbols> a_;
  std::array<I, kMaxPairs> b_;  // b_jk at Pair(j, k), for k < m_
};

}  // namespace apverify::analysis::bounds
