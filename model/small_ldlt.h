#pragma once
#include <cmath>
#include <type_traits>

#include <Eigen/Core>

namespace apverify::model {

/// M = L D L^T of a small symmetric positive definite matrix (a robot's mass
/// matrix: a handful of dofs), and solves with it. Plain loops (unrolled by
/// the compiler up to 8 dofs), no square roots, one division per row: for n
/// below about 10 several times faster than Eigen's blocked LLT. Sized once;
/// Compute and Solve allocate nothing.
class SmallLdlt {
 public:
  explicit SmallLdlt(int n = 0) { Resize(n); }
  void Resize(int n) {
    L_.setIdentity(n, n);
    d_.setOnes(n);
    inv_d_.setOnes(n);
    ld_.setZero(n);
  }
  int size() const { return static_cast<int>(d_.size()); }

  /// Factorises M (its lower triangle is read; size() x size()). False if a
  /// pivot is not positive and finite (M not positive definite, or an entry
  /// not finite).
  bool Compute(const Eigen::MatrixXd& M) {
    return BySize([&](auto N) { return Factor<decltype(N)::value>(M.data()); });
  }

  /// x = M^-1 b after Compute (x may be b; sized here if it is not).
  void Solve(const Eigen::VectorXd& b, Eigen::VectorXd* x) const {
    if (x->size() != size()) x->resize(size());
    BySize([&](auto N) { Substitute<decltype(N)::value>(b.data(), x->data()); });
  }

 private:
  // f(std::integral_constant<int, N>()) with N = size() for 1 to 8 (the
  // loops unrolled for the sizes of robot arms), N = 0 beyond.
  template <class F>
  auto BySize(F&& f) const -> decltype(f(std::integral_constant<int, 0>())) {
    switch (size()) {
      case 1: return f(std::integral_constant<int, 1>());
      case 2: return f(std::integral_constant<int, 2>());
      case 3: return f(std::integral_constant<int, 3>());
      case 4: return f(std::integral_constant<int, 4>());
      case 5: return f(std::integral_constant<int, 5>());
      case 6: return f(std::integral_constant<int, 6>());
      case 7: return f(std::integral_constant<int, 7>());
      case 8: return f(std::integral_constant<int, 8>());
      default: return f(std::integral_constant<int, 0>());
    }
  }
  // N > 0: the size, known to the compiler; 0: size(). The same operations
  // in the same order either way. M and L column major. For N > 0 the loops
  // are unrolled and the factor is built in local arrays (registers) and
  // stored once: a pivot's chain of divisions then does not wait on stores
  // and loads of the values it has just computed.
  template <int N>
  bool Factor(const double* M) {
    const int n = N > 0 ? N : size();
    // N > 0: in local arrays (registers), stored once at the end.
    constexpr int kLocal = N > 0 ? N : 1;
    double L_local[kLocal * kLocal], d_local[kLocal], inv_local[kLocal], ld_local[kLocal];
    double* L = N > 0 ? L_local : L_.data();
    double* dd = N > 0 ? d_local : d_.data();
    double* inv = N > 0 ? inv_local : inv_d_.data();
    double* ld = N > 0 ? ld_local : ld_.data();
#pragma GCC unroll 8
    for (int j = 0; j < n; ++j) {
      double d = M[j + j * n];
#pragma GCC unroll 8
      for (int k = 0; k < j; ++k) {
        ld[k] = L[j + k * n] * dd[k];
        d -= L[j + k * n] * ld[k];
      }
      if (!(d > 0) || !std::isfinite(d)) return false;
      dd[j] = d;
      inv[j] = 1 / d;
#pragma GCC unroll 8
      for (int i = j + 1; i < n; ++i) {
        double s = M[i + j * n];
#pragma GCC unroll 8
        for (int k = 0; k < j; ++k) s -= L[i + k * n] * ld[k];
        L[i + j * n] = s * inv[j];
      }
    }
    if constexpr (N > 0) {  // what Substitute reads: L and 1 / D
      double* Lm = L_.data();
      for (int j = 0; j < N; ++j) {
        inv_d_[j] = inv[j];
        for (int i = j + 1; i < N; ++i) Lm[i + j * N] = L[i + j * N];
      }
    }
    return true;
  }
  template <int N>
  void Substitute(const double* b, double* y) const {
    const int n = N > 0 ? N : size();
    const double* L = L_.data();
    const double* inv = inv_d_.data();
    // N > 0: the unknowns in a local array (registers), stored at the end.
    double x_local[N > 0 ? N : 1];
    double* x = N > 0 ? x_local : y;
#pragma GCC unroll 8
    for (int i = 0; i < n; ++i) {  // L y = b
      double s = b[i];
#pragma GCC unroll 8
      for (int k = 0; k < i; ++k) s -= L[i + k * n] * x[k];
      x[i] = s;
    }
#pragma GCC unroll 8
    for (int i = n - 1; i >= 0; --i) {  // L^T x = D^-1 y
      double s = x[i] * inv[i];
#pragma GCC unroll 8
      for (int k = i + 1; k < n; ++k) s -= L[k + i * n] * x[k];
      x[i] = s;
    }
    if constexpr (N > 0)
      for (int k = 0; k < N; ++k) y[k] = x[k];
  }
  Eigen::MatrixXd L_;
  // D, 1 / D, a row of L D; D and L D are the generic size's scratch (N > 0
  // keeps them in local arrays), 1 / D is what Substitute reads.
  Eigen::VectorXd d_, inv_d_, ld_;
};

}  // namespace apverify::model
