#pragma once
#include <cmath>

#include <Eigen/Core>

namespace apverify::model {

/// M = L D L^T of a small symmetric positive definite matrix (a robot's mass
/// matrix: a handful of dofs), and solves with it. Plain loops, no square
/// roots, one division per row: for n below about 10 several times faster
/// than Eigen's blocked LLT. Sized once; Compute and Solve allocate nothing.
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
    const int n = size();
    for (int j = 0; j < n; ++j) {
      double d = M(j, j);
      for (int k = 0; k < j; ++k) {
        ld_[k] = L_(j, k) * d_[k];
        d -= L_(j, k) * ld_[k];
      }
      if (!(d > 0) || !std::isfinite(d)) return false;
      d_[j] = d;
      inv_d_[j] = 1 / d;
      for (int i = j + 1; i < n; ++i) {
        double s = M(i, j);
        for (int k = 0; k < j; ++k) s -= L_(i, k) * ld_[k];
        L_(i, j) = s * inv_d_[j];
      }
    }
    return true;
  }

  /// x = M^-1 b after Compute (x may be b; sized here if it is not).
  void Solve(const Eigen::VectorXd& b, Eigen::VectorXd* x) const {
    const int n = size();
    if (x->size() != n) x->resize(n);
    Eigen::VectorXd& y = *x;
    for (int i = 0; i < n; ++i) {  // L y = b
      double s = b[i];
      for (int k = 0; k < i; ++k) s -= L_(i, k) * y[k];
      y[i] = s;
    }
    for (int i = n - 1; i >= 0; --i) {  // L^T x = D^-1 y
      double s = y[i] * inv_d_[i];
      for (int k = i + 1; k < n; ++k) s -= L_(k, i) * y[k];
      y[i] = s;
    }
  }

 private:
  Eigen::MatrixXd L_;
  Eigen::VectorXd d_, inv_d_, ld_;  // D, 1 / D, a row of L D
};

}  // namespace apverify::model
