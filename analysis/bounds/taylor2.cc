// Second-order Taylor forms (taylor2.h); in a RoundingGuard, compiled with
// -frounding-math.
#include "analysis/bounds/taylor2.h"

namespace apverify::analysis::bounds {

using I = Taylor2::I;

namespace {

I Symmetric(const I& magnitude_sum) { return I(-magnitude_sum.sup(), magnitude_sum.sup()); }
I Hull(const I& a, const I& b) {
  return I(std::min(a.inf(), b.inf()), std::max(a.sup(), b.sup()));
}

// The range of a e + b e^2 over e in [-1, 1] for every a in [a], b in [b]:
// the hull of its values at e = -1, 1 and, where it may lie inside, at the
// vertex e = -a / (2 b).
I ParabolaRange(const I& a, const I& b) {
  I h = Hull(b + a, b - a);
  const bool b_signed = b.inf() > 0 || b.sup() < 0;
  if (!b_signed) return a * I(-1, 1) + b * I(0, 1);
  const double a_min = a.inf() > 0 ? a.inf() : (a.sup() < 0 ? -a.sup() : 0.0);
  if (a_min <= 2 * CGAL::magnitude(b))
    h = Hull(h, -CGAL::square(a) / (I(4) * b));
  return h;
}

}  // namespace

Taylor2 Taylor2::Variable(const I& x0, const I& a, const I& b, int k, const I& r) {
  Taylor2 z(x0);
  z.m_ = k + 1;
  for (int j = 0; j <= k; ++j) z.a_[j] = I(0);
  for (int p = 0; p < Pair(k, k) + 1; ++p) z.b_[p] = I(0);
  z.a_[k] = a;
  z.b_[Pair(k, k)] = b;
  z.r_ = r;
  return z;
}

void Taylor2::CacheRanges() const {
  I lin(0), q(0), cross(0), parabola(0);
  for (int k = 0; k < m_; ++k) {
    const I& b_kk = b_[Pair(k, k)];
    lin += I(CGAL::magnitude(a_[k]));
    q += b_kk * I(0, 1);
    parabola += ParabolaRange(a_[k], b_kk);
    for (int j = 0; j < k; ++j) cross += I(CGAL::magnitude(b_[Pair(j, k)]));
  }
  linear_ = Symmetric(lin);
  quadratic_ = q + Symmetric(cross);
  deviation_ = parabola + Symmetric(cross) + r_;
  cached_ = true;
}

I Taylor2::LinearRange() const {
  if (!cached_) CacheRanges();
  return linear_;
}

I Taylor2::QuadraticRange() const {
  if (!cached_) CacheRanges();
  return quadratic_;
}

I Taylor2::Deviation() const {
  if (!cached_) CacheRanges();
  return deviation_;
}

Taylor2 Taylor2::operator-() const {
  Taylor2 z;
  z.m_ = m_;
  z.x0_ = -x0_;
  z.r_ = -r_;
  for (int k = 0; k < m_; ++k) z.a_[k] = -a_[k];
  for (int p = 0; p < Pair(0, m_); ++p) z.b_[p] = -b_[p];
  return z;
}

Taylor2 Taylor2::Add(const Taylor2& x, const Taylor2& y, int sign) {
  Taylor2 z;
  z.m_ = std::max(x.m_, y.m_);
  const auto op = [sign](const I& u, const I& v) { return sign > 0 ? u + v : u - v; };
  z.x0_ = op(x.x0_, y.x0_);
  z.r_ = op(x.r_, y.r_);
  for (int k = 0; k < z.m_; ++k) {
    z.a_[k] = op(k < x.m_ ? x.a_[k] : I(0), k < y.m_ ? y.a_[k] : I(0));
    for (int j = 0; j <= k; ++j) {
      const int p = Pair(j, k);
      z.b_[p] = op(k < x.m_ ? x.b_[p] : I(0), k < y.m_ ? y.b_[p] : I(0));
    }
  }
  return z;
}

Taylor2 Taylor2::Scaled(const I& s, const Taylor2& y) {
  Taylor2 z;
  z.m_ = y.m_;
  if (s.is_point()) {  // a constant: one sign to branch on
    const double d = s.inf();
    z.x0_ = d * y.x0_;
    z.r_ = d * y.r_;
    for (int k = 0; k < y.m_; ++k) z.a_[k] = d * y.a_[k];
    for (int p = 0; p < Pair(0, y.m_); ++p) z.b_[p] = d * y.b_[p];
    return z;
  }
  z.x0_ = s * y.x0_;
  z.r_ = s * y.r_;
  for (int k = 0; k < y.m_; ++k) z.a_[k] = s * y.a_[k];
  for (int p = 0; p < Pair(0, y.m_); ++p) z.b_[p] = s * y.b_[p];
  return z;
}

Taylor2 operator*(const Taylor2& x, const Taylor2& y) {
  if (x.IsConstant()) return Taylor2::Scaled(x.x0_, y);
  if (y.IsConstant()) return Taylor2::Scaled(y.x0_, x);
  // x = x0 + Lx + Qx + r, y = y0 + Ly + Qy + s: x0 y0, x0 Ly + y0 Lx and
  // x0 Qy + y0 Qx + Lx Ly are kept; the rest, of the third order and up,
  // goes to the remainder: x0 s + y0 r + Lx (Qy + s) + Qx (Ly + Qy + s)
  // + r (Ly + Qy + s).
  Taylor2 z;
  z.m_ = std::max(x.m_, y.m_);
  z.x0_ = x.x0_ * y.x0_;
  for (int k = 0; k < z.m_; ++k) {
    const I ak = x.coefficient(k), ck = y.coefficient(k);
    z.a_[k] = x.x0_ * ck + y.x0_ * ak;
    for (int j = 0; j <= k; ++j) {
      const int p = Taylor2::Pair(j, k);
      const I bx = k < x.m_ ? x.b_[p] : I(0), by = k < y.m_ ? y.b_[p] : I(0);
      I v = x.x0_ * by + y.x0_ * bx;
      if (j == k)
        v += ak * ck;
      else
        v += x.coefficient(j) * ck + ak * y.coefficient(j);
      z.b_[p] = v;
    }
  }
  const I Lx = x.LinearRange(), Qx = x.QuadraticRange(), Ly = y.LinearRange(),
          Qy = y.QuadraticRange();
  z.r_ = x.x0_ * y.r_ + y.x0_ * x.r_ + Lx * (Qy + y.r_) + Qx * (Ly + Qy + y.r_) +
         x.r_ * (Ly + Qy + y.r_);
  return z;
}

Taylor2 Reciprocal(const Taylor2& x) {
  // 1/x = u - d u^2 + d^2 u^3 - d^3 u^3 / x exactly, u = 1/c, d = x - c, for
  // any c != 0 of x's sign: the last term bounded over x's range.
  const I X = x.Range();
  if (!(X.inf() > 0) && !(X.sup() < 0)) return Taylor2(I::largest());
  const double c = 0.5 * (x.x0_.inf() + x.x0_.sup());
  const I u = I(1) / I(c);
  const I u2 = CGAL::square(u), u3 = u2 * u;
  const Taylor2 d = x - Taylor2(c);
  Taylor2 z = Taylor2(u) - Taylor2::Scaled(u2, d) + Taylor2::Scaled(u3, Square(d));
  const I D = d.Range();
  z.r_ -= D * D * D * (u3 / X);
  return z;
}

Taylor2 Sqrt(const Taylor2& x) {
  // sqrt x = s + d / (2 s) - d^2 / (8 s^3) + d^3 / (16 xi^(5/2)), s = sqrt c,
  // d = x - c, xi between c and x (Taylor with Lagrange's remainder), for
  // any c > 0 in x's range: the last term bounded over that range.
  const I X = x.Range();
  if (!(X.inf() > 0)) return Taylor2(CGAL::sqrt(X));
  const double c = 0.5 * (x.x0_.inf() + x.x0_.sup());
  if (!(c > 0)) return Taylor2(CGAL::sqrt(X));
  const I s = CGAL::sqrt(I(c));
  const Taylor2 d = x - Taylor2(c);
  Taylor2 z = Taylor2(s) + Taylor2::Scaled(I(1) / (I(2) * s), d) -
              Taylor2::Scaled(I(1) / (I(8) * s * CGAL::square(s)), Square(d));
  const I D = d.Range();
  z.r_ += D * D * D / (I(16) * CGAL::square(X) * CGAL::sqrt(X));
  return z;
}

}  // namespace apverify::analysis::bounds
