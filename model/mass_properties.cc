#include "model/mass_properties.h"

namespace apverify::model::internal {

PlacedMass CombineMasses(const std::vector<PlacedMass>& parts) {
  if (parts.size() == 1 && parts[0].X_BL.matrix() == Eigen::Matrix4d::Identity()) {
    return parts[0];  // exact: no arithmetic
  }
  PlacedMass out;
  for (const PlacedMass& p : parts) {
    out.mass += p.mass;
    out.com += p.mass * (p.X_BL * p.com);
  }
  if (out.mass <= 0) return PlacedMass{};
  out.com /= out.mass;
  for (const PlacedMass& p : parts) {
    const Eigen::Matrix3d& R = p.X_BL.linear();
    const Eigen::Vector3d r = p.X_BL * p.com - out.com;
    out.inertia_com += R * p.inertia_com * R.transpose() +
                       p.mass * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
  }
  out.inertia_com = 0.5 * (out.inertia_com + out.inertia_com.transpose()).eval();
  return out;
}

}  // namespace apverify::model::internal
