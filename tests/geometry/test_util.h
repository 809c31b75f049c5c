#pragma once
// Shared helpers of the geometry tests: shapes, random clouds and poses.
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "geometry/collision_world.h"
#include "geometry/convex_piece.h"

namespace apverify::geometry::test {

/// The eight corners of a box with half extents h, centred at c [m].
inline std::vector<Eigen::Vector3d> BoxPoints(const Eigen::Vector3d& h,
                                              const Eigen::Vector3d& c = Eigen::Vector3d::Zero()) {
  std::vector<Eigen::Vector3d> v;
  for (int i = 0; i < 8; ++i) {
    v.emplace_back(c + Eigen::Vector3d((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(),
                                       (i & 4) ? h.z() : -h.z()));
  }
  return v;
}

inline ConvexPiece Box(const Eigen::Vector3d& h, const std::string& what = "box") {
  return ConvexPiece::FromPoints(BoxPoints(h), what);
}

/// A prism with a regular n-gon of circumradius r as cross-section, axis z,
/// half length hz [m].
inline ConvexPiece Prism(int n, double r, double hz, const std::string& what = "prism") {
  std::vector<Eigen::Vector3d> v;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * i / n;
    v.emplace_back(r * std::cos(t), r * std::sin(t), -hz);
    v.emplace_back(r * std::cos(t), r * std::sin(t), hz);
  }
  return ConvexPiece::FromPoints(v, what);
}

/// n random points in a random ellipsoid of semi-axes in [0.05, 0.5] m
/// (uniform in the ball, then scaled), offset by a random centre in [-0.2, 0.2]^3.
inline std::vector<Eigen::Vector3d> RandomCloud(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> u(-1, 1), axis(0.05, 0.5), off(-0.2, 0.2);
  const Eigen::Vector3d s(axis(rng), axis(rng), axis(rng));
  const Eigen::Vector3d c(off(rng), off(rng), off(rng));
  std::vector<Eigen::Vector3d> v;
  while (static_cast<int>(v.size()) < n) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    if (p.squaredNorm() <= 1) v.push_back(c + s.cwiseProduct(p));
  }
  return v;
}

inline Eigen::Quaterniond RandomRotation(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  q.normalize();
  return q;
}

/// A pose with a uniformly random rotation and a translation in [-t, t]^3.
inline Eigen::Isometry3d RandomPose(std::mt19937_64& rng, double t) {
  std::uniform_real_distribution<double> u(-t, t);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = RandomRotation(rng).toRotationMatrix();
  X.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng));
  return X;
}

/// Largest signed distance [m] of p_P (piece frame) beyond the hull's face
/// planes: <= 0 inside, about 0 on the boundary.
inline double MaxFacePlaneExcess(const ConvexPiece& piece, const Eigen::Vector3d& p_P) {
  double worst = -1e300;
  for (const Eigen::Vector3i& t : piece.triangles()) {
    const Eigen::Vector3d& a = piece.vertices()[t[0]];
    const Eigen::Vector3d n =
        (piece.vertices()[t[1]] - a).cross(piece.vertices()[t[2]] - a).normalized();
    worst = std::max(worst, n.dot(p_P - a));
  }
  return worst;
}

/// A random world of `num_bodies` bodies with 1..4 random pieces each and
/// `num_pairs` distinct random pairs.
inline CollisionWorld RandomWorld(std::mt19937_64& rng, int num_bodies, int num_pairs) {
  std::uniform_int_distribution<int> npieces(1, 4), npoints(6, 16), body(0, num_bodies - 1);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  std::vector<CollisionBody> bodies(num_bodies);
  for (int i = 0; i < num_bodies; ++i) {
    bodies[i].name = "body" + std::to_string(i);
    const int n = npieces(rng);
    for (int k = 0; k < n; ++k) {
      std::vector<Eigen::Vector3d> pts = RandomCloud(rng, npoints(rng));
      const Eigen::Vector3d shift(u(rng), u(rng), u(rng));
      for (Eigen::Vector3d& p : pts) p += shift;
      bodies[i].pieces.push_back(ConvexPiece::FromPoints(
          pts, "bodies[" + std::to_string(i) + "] collision[" + std::to_string(k) + "]"));
    }
  }
  std::vector<std::pair<int, int>> pairs;
  const int max_pairs = num_bodies * (num_bodies - 1) / 2;
  while (static_cast<int>(pairs.size()) < std::min(num_pairs, max_pairs)) {
    int a = body(rng), b = body(rng);
    if (a == b) continue;
    if (a > b) std::swap(a, b);
    bool dup = false;
    for (const auto& p : pairs) dup = dup || (p.first == a && p.second == b);
    if (!dup) pairs.emplace_back(a, b);
  }
  return CollisionWorld(std::move(bodies), std::move(pairs));
}

inline std::vector<Eigen::Isometry3d> RandomPoses(std::mt19937_64& rng, int n, double t) {
  std::vector<Eigen::Isometry3d> X(n);
  for (auto& x : X) x = RandomPose(rng, t);
  return X;
}

}  // namespace apverify::geometry::test
