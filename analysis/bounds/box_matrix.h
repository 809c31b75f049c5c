#pragma once
/// @file
/// Small dense products on matrices of enclosures shared by the box
/// evaluations of box_terms.h (row major std::vector, inside a RoundingGuard).

#include <algorithm>
#include <vector>

#include <CGAL/Interval_nt.h>

#include "analysis/bounds/affine.h"
#include "analysis/bounds/taylor2.h"

namespace apverify::analysis::bounds {

// L X for lower triangular L (n x n) and X (n x cols) given as X^T (row
// major: Xt[x * n + k] = X_kx); out row major n x cols.
template <class F>
void LowerTimes(const std::vector<F>& L, int n, const std::vector<F>& Xt, int cols,
                std::vector<F>* out) {
  out->assign(static_cast<size_t>(n) * cols, F(0));
  for (int r = 0; r < n; ++r)
    for (int x = 0; x < cols; ++x) {
      F s(0);
      for (int k = 0; k <= r; ++k) s += L[r * n + k] * Xt[x * n + k];
      (*out)[r * cols + x] = s;
    }
}

// A^T A for A (rows x cols, row major), symmetric cols x cols.
template <class F>
void Gram(const std::vector<F>& A, int rows, int cols, std::vector<F>* out) {
  out->assign(static_cast<size_t>(cols) * cols, F(0));
  for (int x = 0; x < cols; ++x)
    for (int y = 0; y <= x; ++y) {
      F s(0);
      for (int r = 0; r < rows; ++r)
        s += x == y ? Square(A[r * cols + x]) : A[r * cols + x] * A[r * cols + y];
      (*out)[x * cols + y] = (*out)[y * cols + x] = s;
    }
}

/// The upper end of sqrt over x's nonnegative part.
inline double SqrtUp(const FastInterval& x) {
  return CGAL::sqrt(FastInterval(std::max(0.0, x.inf()), std::max(0.0, x.sup()))).sup();
}

}  // namespace apverify::analysis::bounds
