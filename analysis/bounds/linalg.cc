// Compiled with -frounding-math (apverify_interval_flags). The Affine
// instantiations run inside the caller's RoundingGuard.
#include "analysis/bounds/linalg.h"

#include <algorithm>
#include <cmath>

namespace apverify::analysis::bounds {
namespace {

model::Interval SqrtOf(const model::Interval& x) { return CGAL::sqrt(x); }
Affine SqrtOf(const Affine& x) { return Sqrt(x); }
model::Interval SquareOf(const model::Interval& x) { return CGAL::square(x); }
Affine SquareOf(const Affine& x) { return Square(x); }
double MagnitudeOf(const model::Interval& x) { return CGAL::magnitude(x); }
double MagnitudeOf(const Affine& x) { return CGAL::magnitude(x.Range()); }
Taylor2 SqrtOf(const Taylor2& x) { return Sqrt(x); }
Taylor2 SquareOf(const Taylor2& x) { return Square(x); }
double MagnitudeOf(const Taylor2& x) { return CGAL::magnitude(x.Range()); }

// Gershgorin's bound on lambda_max of the symmetric matrices of A, rounded
// up: max_i sup(A_ii + sum_{j != i} |A_ij|).
template <class S>
double Gershgorin(const std::vector<S>& A, int n) {
  double best = -INFINITY;
  for (int i = 0; i < n; ++i) {
    model::Interval r(UpperOf(A[i * n + i]));
    for (int j = 0; j < n; ++j)
      if (j != i) r += model::Interval(MagnitudeOf(i > j ? A[i * n + j] : A[j * n + i]));
    best = std::max(best, r.sup());
  }
  return best;
}

template <class S>
std::vector<S> Negated(const std::vector<S>& A) {
  std::vector<S> B(A.size());
  for (size_t k = 0; k < A.size(); ++k) B[k] = -A[k];
  return B;
}

}  // namespace

template <class S>
bool CholeskyTest(const std::vector<S>& A, int n, double shift, std::vector<S>* L_out,
                  const std::vector<S>* B) {
  std::vector<S>& L = *L_out;
  L.assign(static_cast<size_t>(n) * n, S(0));
  const S s(shift);
  for (int j = 0; j < n; ++j) {
    S pivot = A[j * n + j] - (B ? s * (*B)[j * n + j] : s);
    for (int k = 0; k < j; ++k) pivot -= SquareOf(L[j * n + k]);
    if (!(LowerOf(pivot) > 0)) return false;
    const S l_jj = SqrtOf(pivot);
    if (!(LowerOf(l_jj) > 0)) return false;
    L[j * n + j] = l_jj;
    for (int i = j + 1; i < n; ++i) {
      S x = A[i * n + j];
      if (B) x -= s * (*B)[i * n + j];
      for (int k = 0; k < j; ++k) x -= L[i * n + k] * L[j * n + k];
      L[i * n + j] = x / l_jj;
    }
  }
  return true;
}

template <class S>
void InverseLowerTriangular(const std::vector<S>& L, int n, std::vector<S>* out) {
  std::vector<S>& X = *out;
  X.assign(static_cast<size_t>(n) * n, S(0));
  for (int j = 0; j < n; ++j) {
    X[j * n + j] = S(1) / L[j * n + j];
    for (int i = j + 1; i < n; ++i) {
      S s(0);
      for (int k = j; k < i; ++k) s += L[i * n + k] * X[k * n + j];
      X[i * n + j] = -s / L[i * n + i];
    }
  }
}

template <class S>
double LambdaMinLowerBound(const std::vector<S>& A, int n, double estimate, int steps,
                           const std::vector<S>* B) {
  std::vector<S> L;
  if (!CholeskyTest(A, n, 0, &L, B)) return -INFINITY;
  if (!(estimate > 0)) return 0;
  if (CholeskyTest(A, n, estimate, &L, B)) return estimate;
  double lo = 0, hi = estimate;
  for (int s = 0; s < steps; ++s) {
    const double mid = 0.5 * (lo + hi);
    (CholeskyTest(A, n, mid, &L, B) ? lo : hi) = mid;
  }
  return lo;
}

template <class S>
double LambdaMaxUpperBound(const std::vector<S>& A, int n, double estimate, int steps) {
  const double gershgorin = Gershgorin(A, n);
  if (!std::isfinite(gershgorin)) return INFINITY;
  // t I - A = (-A) - (-t) I.
  const std::vector<S> B = Negated(A);
  std::vector<S> L;
  double lo = std::min(estimate, gershgorin);
  if (!std::isfinite(lo)) lo = gershgorin;
  if (lo < gershgorin && CholeskyTest(B, n, -lo, &L)) return lo;
  // A first bracket from the entries' spread: lambda_max(A) <= lambda_max(A_c)
  // + |A - A_c|_F for any A of the box (Weyl), tried at estimate + spread.
  double spread2 = 0;
  for (const S& x : A) {
    const double w = 0.5 * (UpperOf(x) - LowerOf(x));
    spread2 += w * w;
  }
  double hi = gershgorin;
  const double guess = lo + std::sqrt(spread2) * (1 + 1e-9) + 1e-300;
  if (guess < hi && CholeskyTest(B, n, -guess, &L)) hi = guess;
  for (int s = 0; s < steps && hi - lo > 0; ++s) {
    const double mid = 0.5 * (lo + hi);
    (CholeskyTest(B, n, -mid, &L) ? hi : lo) = mid;
  }
  return hi;
}

template <class S>
double SymmetricNormUpperBound(const std::vector<S>& A, int n, double estimate, int steps) {
  return std::max(LambdaMaxUpperBound(A, n, estimate, steps),
                  LambdaMaxUpperBound(Negated(A), n, estimate, steps));
}

#define APVERIFY_LINALG(S)                                                                   \
  template bool CholeskyTest<S>(const std::vector<S>&, int, double, std::vector<S>*,        \
                                const std::vector<S>*);                                     \
  template void InverseLowerTriangular<S>(const std::vector<S>&, int, std::vector<S>*);     \
  template double LambdaMinLowerBound<S>(const std::vector<S>&, int, double, int,           \
                                         const std::vector<S>*);                            \
  template double LambdaMaxUpperBound<S>(const std::vector<S>&, int, double, int);          \
  template double SymmetricNormUpperBound<S>(const std::vector<S>&, int, double, int);
APVERIFY_LINALG(model::Interval)
APVERIFY_LINALG(Affine)
APVERIFY_LINALG(Taylor2)
#undef APVERIFY_LINALG

}  // namespace apverify::analysis::bounds
