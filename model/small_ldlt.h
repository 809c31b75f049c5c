#pragma once
#include <cmath>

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
    switch (size()) {  // the loops unrolled for the sizes of robot arms
      case 1: return Factor<1>(M.data());
      case 2: return Factor<2>(M.data());
      case 3: return Factor<3>(M.data());
      case 4: return Factor<4>(M.data());
      case 5: return Factor<5>(M.data());
      case 6: return Factor<6>(M.data());
      case 7: return Factor<7>(M.data());
      case 8: return Factor<8>(M.data());
      default: return Factor<0>(M.data());
    }
  }

  /// x = M^-1 b after Compute (x may be b; sized here if it is not).
  void Solve(const Eigen::VectorXd& b, Eigen::VectorXd* x) const {
    if (x->size() != size()) x->resize(size());
    switch (size()) {
      case 1: return Substitute<1>(b.data(), x->data());
      case 2: return Substitute<2>(b.data(), x->data());
      case 3: return Substitute<3>(b.data(), x->data());
      case 4: return Substitute<4>(b.data(), x->data());
      case 5: return Substitute<5>(b.data(), x->data());
      case 6: return Substitute<6>(b.data(), x->data());
      case 7: return Substitute<7>(b.data(), x->data());
      case 8: return Substitute<8>(b.data(), x->data());
      default: return Substitute<0>(b.data(), x->data());
    }
  }

 private:
  // N > 0: the size, known to the compiler; 0: size(). The same operations
  // in the same order either way. M and L column major.
  template <int N>
  bool Factor(const double* M) {
    const int n = N > 0 ? N : size();
    double* L = L_.data();
    double* dd = d_.data();
    double* inv = inv_d_.data();
    double* ld = ld_.data();
    for (int j = 0; j < n; ++j) {
      double d = M[j + j * n];
      for (int k = 0; k < j; ++k) {
        ld[k] = L[j + k * n] * dd[k];
        d -= L[j + k * n] * ld[k];
      }
      if (!(d > 0) || !std::isfinite(d)) return false;
      dd[j] = d;
      inv[j] = 1 / d;
      for (int i = j + 1; i < n; ++i) {
        double s = M[i + j * n];
        for (int k = 0; k < j; ++k) s -= L[i + k * n] * ld[k];
        L[i + j * n] = s * inv[j];
      }
    }
    return true;
  }
  template <int N>
  void Substitute(const double* b, double* y) const {
    const int n = N > 0 ? N : size();
    const double* L = L_.data();
    const double* inv = inv_d_.data();
    for (int i = 0; i < n; ++i) {  // L y = b
      double s = b[i];
      for (int k = 0; k < i; ++k) s -= L[i + k * n] * y[k];
      y[i] = s;
    }
    for (int i = n - 1; i >= 0; --i) {  // L^T x = D^-1 y
      double s = y[i] * inv[i];
      for (int k = i + 1; k < n; ++k) s -= L[k + i * n] * y[k];
      y[i] = s;
    }
  }
  Eigen::MatrixXd L_;
  Eigen::VectorXd d_, inv_d_, ld_;  // D, 1 / D, a row of L D
};

}  // namespace apverify::model
