#pragma once
/// @file
/// The interval scalar of the verified enclosures (docs/sampled_data.md):
/// CGAL's Interval_nt, each operation rounded outward by the library itself
/// (the protected variant sets the rounding mode around every operation), and
/// rigorous enclosures of sin and cos over an interval of angles from MPFR's
/// correctly rounded functions. A translation unit that computes with it must
/// be compiled with -frounding-math (CGAL's requirement under GCC; the
/// libraries that use it set it).

#include <CGAL/Interval_nt.h>

namespace apverify::model {

/// An interval [inf, sup] of doubles; every arithmetic operation and sqrt
/// encloses the exact result of the operation on any points of its operands.
using Interval = CGAL::Interval_nt<true>;

/// The interval [lo, hi] (lo <= hi, both finite).
inline Interval MakeInterval(double lo, double hi) { return Interval(lo, hi); }

/// The largest magnitude of x: max(|inf|, |sup|).
inline double Magnitude(const Interval& x) { return CGAL::magnitude(x); }

/// x^2, tighter than x * x for an x that contains 0.
inline Interval Square(const Interval& x) { return CGAL::square(x); }

/// The intersection of two intervals that both hold the same value (two
/// enclosures of one quantity), no rounding involved.
inline Interval Intersect(const Interval& a, const Interval& b) {
  const double lo = a.inf() > b.inf() ? a.inf() : b.inf();
  const double hi = a.sup() < b.sup() ? a.sup() : b.sup();
  return lo <= hi ? Interval(lo, hi) : a;  // disjoint only through a caller's bug: keep a
}

/// sqrt of the non-negative part of x (x's true value is known to be >= 0:
/// a sum of squares).
inline Interval SqrtNonNegative(const Interval& x) { return CGAL::sqrt(x); }

/// Encloses {sin t : t in [lo, hi]} and {cos t : t in [lo, hi]} (radians,
/// lo <= hi, both finite): the values at the ends rounded outward by MPFR
/// (correctly rounded down and up), and +-1 wherever an extremum of the
/// function may lie within [lo, hi] (decided on pi enclosed by MPFR at 128
/// bits, erring towards including it).
void EncloseSinCos(double lo, double hi, Interval* sin_out, Interval* cos_out);

}  // namespace apverify::model
