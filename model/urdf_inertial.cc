#include "model/urdf_inertial.h"

#include <cmath>

#include <Eigen/Eigenvalues>

#include "model/number_format.h"

namespace apverify::model::internal {

bool LinkInertia(double mass, const Eigen::Matrix3d& I, const Eigen::Isometry3d& X_LI,
                 const std::string& at, std::vector<std::string>* errors, double* mass_out,
                 Eigen::Vector3d* com, Eigen::Matrix3d* I_L) {
  const auto num = [](double x) { return FormatNumber(x); };
  if (!std::isfinite(mass) || mass < 0) {
    errors->push_back(at + "inertial mass = " + num(mass) + "; must be >= 0");
    return false;
  }
  if (mass == 0) return false;  // a frame
  if (!I.allFinite()) {
    errors->push_back(at + "inertia has a non-finite entry; every entry must be finite");
    return false;
  }
  // URDF gives the inertia about the inertial frame's origin (the centre of
  // mass) in the inertial frame's axes: rotate it into the link's axes.
  Eigen::Matrix3d R = X_LI.linear() * I * X_LI.linear().transpose();
  R = 0.5 * (R + R.transpose()).eval();
  const Eigen::Vector3d m = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(R).eigenvalues();
  if (m[0] <= 0 || m[0] + m[1] < m[2] * (1 - 1e-9)) {
    errors->push_back(at + "inertia principal moments " + num(m[0]) + ", " + num(m[1]) + ", " +
                      num(m[2]) +
                      "; must be > 0 and satisfy the triangle inequality I1 + I2 >= I3");
    return false;
  }
  *mass_out = mass;
  *com = X_LI.translation();
  *I_L = R;
  return true;
}

}  // namespace apverify::model::internal
