// Affine forms (affine.h); in a RoundingGuard, compiled with -frounding-math.
#include "analysis/bounds/affine.h"

namespace apverify::analysis::bounds {

using I = Affine::I;

Affine operator*(const Affine& x, const Affine& y) {
  // x y = x0 y0 + x0 Dy + y0 Dx + Dx Dy, Dx = sum a_k eps_k + r_x the
  // deviation: the first-order terms stay, Dx Dy and the remainders' products
  // are bounded over the box.
  Affine z;
  z.m_ = std::max(x.m_, y.m_);
  z.x0_ = x.x0_ * y.x0_;
  for (int k = 0; k < z.m_; ++k) z.a_[k] = x.x0_ * y.coefficient(k) + y.x0_ * x.coefficient(k);
  const bool x_const = x.m_ == 0 && x.r_.is_point() && x.r_.inf() == 0;
  const bool y_const = y.m_ == 0 && y.r_.is_point() && y.r_.inf() == 0;
  if (x_const || y_const) {
    z.r_ = x.x0_ * y.r_ + y.x0_ * x.r_;
    return z;
  }
  z.r_ = x.Deviation() * y.Deviation() + x.x0_ * y.r_ + y.x0_ * x.r_;
  return z;
}

Affine Square(const Affine& x) {
  Affine z;
  z.m_ = x.m_;
  z.x0_ = CGAL::square(x.x0_);
  const I two_x0 = I(2) * x.x0_;
  for (int k = 0; k < z.m_; ++k) z.a_[k] = two_x0 * x.a_[k];
  z.r_ = CGAL::square(x.Deviation()) + two_x0 * x.r_;
  return z;
}

Affine Reciprocal(const Affine& x) {
  // 1/x = 1/c - (x - c)/c^2 + (x - c)^2 / (x c^2), exactly, for any c != 0
  // of x's sign: the last term bounded over x's range.
  const I X = x.Range();
  if (!(X.inf() > 0) && !(X.sup() < 0)) return Affine(I::largest());
  const double c = 0.5 * (x.x0_.inf() + x.x0_.sup());
  const I inv_c = I(1) / I(c);
  Affine d = x - Affine(c);
  Affine z = Affine(inv_c) - d * Affine(CGAL::square(inv_c));
  z.r_ += CGAL::square(d.Range()) * (I(1) / (X * CGAL::square(I(c))));
  return z;
}

Affine Sqrt(const Affine& x) {
  // sqrt x = s + (x - c)/(2 s) - (x - c)^2 / (2 s (sqrt x + s)^2), exactly,
  // s = sqrt c for any c > 0: the last term bounded over x's range.
  const I X = x.Range();
  if (!(X.inf() > 0)) return Affine(CGAL::sqrt(X));
  const double c = 0.5 * (x.x0_.inf() + x.x0_.sup());
  if (!(c > 0)) return Affine(CGAL::sqrt(X));
  const I s = CGAL::sqrt(I(c));
  Affine d = x - Affine(c);
  Affine z = Affine(s) + d * Affine(I(1) / (I(2) * s));
  z.r_ -= CGAL::square(d.Range()) / (I(2) * s * CGAL::square(CGAL::sqrt(X) + s));
  return z;
}

}  // namespace apverify::analysis::bounds
