#pragma once
// Internal to apverify_model: the convex polytopes that stand for URDF's and
// the YAML format's primitive shapes. Cylinders and spheres are
// circumscribed, so a piece is never smaller than the shape it stands for.
#include <vector>

#include <Eigen/Core>

namespace apverify::model::internal {

/// Sides of the prism that stands for a URDF cylinder (the YAML format's default).
constexpr int kCylinderSides = 16;

/// The 8 corners of a box of `size` [m] centred on the origin.
std::vector<Eigen::Vector3d> BoxPoints(const Eigen::Vector3d& size);
/// A prism with `sides` faces around z, of height `length`, centred on the
/// origin, that circumscribes the cylinder of `radius` [m].
std::vector<Eigen::Vector3d> CylinderPoints(double radius, double length, int sides);
/// A polyhedron that circumscribes the sphere of `radius` [m] centred on the
/// origin: the once-subdivided icosahedron (42 vertices, 80 faces) scaled so
/// that its faces are tangent to or outside the sphere.
std::vector<Eigen::Vector3d> SpherePoints(double radius);

}  // namespace apverify::model::internal
