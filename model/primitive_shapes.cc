#include "model/primitive_shapes.h"

#include <array>
#include <cmath>
#include <algorithm>
#include <limits>
#include <map>

#include <Eigen/Geometry>

namespace apverify::model::internal {

std::vector<Eigen::Vector3d> BoxPoints(const Eigen::Vector3d& size) {
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 8; ++i)
    pts.emplace_back((i & 1 ? 0.5 : -0.5) * size.x(), (i & 2 ? 0.5 : -0.5) * size.y(),
                     (i & 4 ? 0.5 : -0.5) * size.z());
  return pts;
}

std::vector<Eigen::Vector3d> CylinderPoints(double radius, double length, int sides) {
  std::vector<Eigen::Vector3d> pts;
  const double r = radius / std::cos(M_PI / sides);
  for (int k = 0; k < sides; ++k) {
    const double a = 2 * M_PI * (k + 0.5) / sides;
    for (double z : {-0.5 * length, 0.5 * length})
      pts.emplace_back(r * std::cos(a), r * std::sin(a), z);
  }
  return pts;
}

std::vector<Eigen::Vector3d> SpherePoints(double radius) {
  // Icosahedron on the unit sphere, each face split in four.
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<Eigen::Vector3d> v = {{-1, t, 0}, {1, t, 0},  {-1, -t, 0}, {1, -t, 0},
                                    {0, -1, t}, {0, 1, t},  {0, -1, -t}, {0, 1, -t},
                                    {t, 0, -1}, {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : v) p.normalize();
  const std::array<std::array<int, 3>, 20> ico = {{{0, 11, 5}, {0, 5, 1},  {0, 1, 7},  {0, 7, 10},
                                                   {0, 10, 11}, {1, 5, 9},  {5, 11, 4}, {11, 10, 2},
                                                   {10, 7, 6},  {7, 1, 8},  {3, 9, 4},  {3, 4, 2},
                                                   {3, 2, 6},   {3, 6, 8},  {3, 8, 9},  {4, 9, 5},
                                                   {2, 4, 11},  {6, 2, 10}, {8, 6, 7},  {9, 8, 1}}};
  std::map<std::pair<int, int>, int> middle;
  auto mid = [&](int a, int b) {
    const auto key = std::make_pair(std::min(a, b), std::max(a, b));
    auto it = middle.find(key);
    if (it != middle.end()) return it->second;
    v.push_back((v[a] + v[b]).normalized());
    return middle[key] = static_cast<int>(v.size()) - 1;
  };
  std::vector<std::array<int, 3>> faces;
  for (const auto& f : ico) {
    const int ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
    faces.push_back({f[0], ab, ca});
    faces.push_back({f[1], bc, ab});
    faces.push_back({f[2], ca, bc});
    faces.push_back({ab, bc, ca});
  }
  // The vertices lie on the unit sphere, so the faces are the hull's; the
  // nearest face plane is the inscribed radius h: scale by radius / h.
  double h = 1;
  for (const auto& f : faces) {
    const Eigen::Vector3d n = (v[f[1]] - v[f[0]]).cross(v[f[2]] - v[f[0]]).normalized();
    h = std::min(h, std::abs(n.dot(v[f[0]])));
  }
  // A few ulps more, so that rounding never leaves a face inside the sphere.
  const double scale = radius / h * (1 + 8 * std::numeric_limits<double>::epsilon());
  for (auto& p : v) p *= scale;
  return v;
}

}  // namespace apverify::model::internal
