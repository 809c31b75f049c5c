#pragma once
/// @file
/// Linear algebra on matrices of enclosures (model::Interval, or Affine
/// forms) for the verified bounds: the Cholesky test of definiteness and the
/// eigenvalue bounds built on it.
///
/// The one theorem used (Alefeld and Mayer, the interval Cholesky method):
/// run on a symmetric matrix of enclosures [A] (only its lower triangle is
/// read), each quantity of the factorisation encloses, by inclusion
/// isotonicity, that quantity of the point algorithm for every symmetric A
/// in [A]; if every pivot's enclosure lies above 0, every such A has positive
/// pivots, hence is positive definite, and its factor lies in [L]. Bounds on
/// eigenvalues follow from definiteness: lambda_min(A) > s if A - s I is
/// positive definite, lambda_max(A) < t if t I - A is. With affine forms the
/// pivots keep their first-order dependence on the box's coordinates, so the
/// test sees how the entries move together.
///
/// Matrices are dense, row major, n x n (std::vector of n * n entries).

#include <vector>

#include "analysis/bounds/affine.h"
#include "analysis/bounds/taylor2.h"
#include "model/interval.h"

namespace apverify::analysis::bounds {

/// The enclosure types' bounds (Interval and Affine alike).
inline double LowerOf(const model::Interval& x) { return x.inf(); }
inline double UpperOf(const model::Interval& x) { return x.sup(); }
inline double LowerOf(const Affine& x) { return x.Lower(); }
inline double UpperOf(const Affine& x) { return x.Upper(); }
inline double LowerOf(const Taylor2& x) { return x.Lower(); }
inline double UpperOf(const Taylor2& x) { return x.Upper(); }

/// The Cholesky factor of A - shift B (B = I if null; lower triangles read;
/// L lower triangular, its upper triangle set to 0). False (L unspecified)
/// when a pivot's enclosure is not entirely > 0: then nothing is shown.
template <class S>
bool CholeskyTest(const std::vector<S>& A, int n, double shift, std::vector<S>* L,
                  const std::vector<S>* B = nullptr);

/// The inverse of a lower triangular matrix whose diagonal excludes 0, by
/// forward substitution (encloses L^-1 for every L enclosed).
template <class S>
void InverseLowerTriangular(const std::vector<S>& L, int n, std::vector<S>* L_inv);

/// A verified lower bound on lambda_min over the symmetric matrices of A: the
/// largest shift s in [0, estimate] (bisection, `steps` halvings) for which
/// A - s B passes the Cholesky test (B = I if null). -inf when A itself does
/// not (A may then hold a matrix that is not positive definite). `estimate`:
/// a point estimate of lambda_min (of A's centre, say); a shift above it is
/// never tried. With A = C [M] C^T and B = C C^T for a nonsingular point
/// matrix C (a preconditioner: A - s B = C (M - s I) C^T), the bound is on
/// lambda_min of the matrices M of [M].
template <class S>
double LambdaMinLowerBound(const std::vector<S>& A, int n, double estimate, int steps = 12,
                           const std::vector<S>* B = nullptr);

/// A verified upper bound on lambda_max over the symmetric matrices of A: the
/// smallest t found by bisection between `estimate` and Gershgorin's bound
/// for which t I - A passes the Cholesky test (Gershgorin's bound itself,
/// rigorous by the circle theorem, if none does).
template <class S>
double LambdaMaxUpperBound(const std::vector<S>& A, int n, double estimate, int steps = 12);

/// A verified upper bound on the spectral norm max |lambda| of the symmetric
/// matrices of A (both ends bounded as above; `estimate` of the norm).
template <class S>
double SymmetricNormUpperBound(const std::vector<S>& A, int n, double estimate, int steps = 12);

}  // namespace apverify::analysis::bounds
