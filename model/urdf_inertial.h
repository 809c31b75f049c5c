#pragma once
// Internal to apverify_model: a URDF link's <inertial>, checked and put in
// the link's axes.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace apverify::model::internal {

/// A URDF inertial: `mass`, the inertia `I` about the centre of mass in the
/// inertial frame's axes, the inertial frame X_LI in the link. Appends to
/// *errors, prefixed by `at` ("robot.urdf:12: link 'arm': "), a mass that
/// is not finite and >= 0, a non-finite inertia, or principal moments that
/// are not > 0 or break the triangle inequality. True (and *mass, the
/// centre of mass *com and the inertia *I_L about it in the link's axes
/// set) for a valid inertial with mass > 0; false for a frame (mass 0) or an
/// error.
bool LinkInertia(double mass, const Eigen::Matrix3d& I, const Eigen::Isometry3d& X_LI,
                 const std::string& at, std::vector<std::string>* errors, double* mass_out,
                 Eigen::Vector3d* com, Eigen::Matrix3d* I_L);

}  // namespace apverify::model::internal
