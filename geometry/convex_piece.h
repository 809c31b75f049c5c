#pragma once
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace apverify::geometry {

namespace internal {
struct FastGeometry;  // the fast tier's copy of a piece; defined in fast_distance.cc
struct PieceAccess;   // gives the distance code access to FastGeometry
}  // namespace internal

/// Bad user-supplied geometry. The message names the body and the piece
/// (the `what` string handed to the factory) and the rule broken.
class GeometryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The largest |coordinate| of a piece's point [m]. The exact tier squares
/// coordinates (CGAL's Polytope_distance_d overflows near 1e154 and then
/// reads out of bounds): a physical bound keeps every product finite. Robot
/// descriptions check the same bound with the key located.
constexpr double kMaxCoordinate = 1e4;

/// A convex polytope: the convex hull of a point set, in the frame of the body
/// that carries it. Immutable once made.
class ConvexPiece {
 public:
  /// Hull of `points` [m]. `what` names the piece in messages, for example
  /// "bodies[3] (shovel) collision[1]".
  /// Mesh files are read by model::ReadMesh (bounded) and handed here.
  /// @throws GeometryError if a coordinate is NaN or infinite or above
  ///         kMaxCoordinate in magnitude, or if there are fewer than four
  ///         points that are not coplanar.
  static ConvexPiece FromPoints(const std::vector<Eigen::Vector3d>& points,
                                const std::string& what);

  /// Vertices of the hull (only the extreme points) [m], in lexicographic
  /// order of (x, y, z): the same points give the same piece in any process.
  const std::vector<Eigen::Vector3d>& vertices() const { return vertices_; }
  /// Triangles of the hull, indices into vertices(), counter-clockwise seen
  /// from outside.
  const std::vector<Eigen::Vector3i>& triangles() const { return triangles_; }
  /// Centre and radius of a sphere that contains the hull [m].
  const Eigen::Vector3d& bounding_center() const { return center_; }
  double bounding_radius() const { return radius_; }
  /// Volume of the hull [m^3] > 0.
  double volume() const { return volume_; }

 private:
  friend struct internal::PieceAccess;
  ConvexPiece() = default;
  std::vector<Eigen::Vector3d> vertices_;
  std::vector<Eigen::Vector3i> triangles_;
  Eigen::Vector3d center_{Eigen::Vector3d::Zero()};
  double radius_{0};
  double volume_{0};
  // The fast tier's shape (vertices and faces in FCL's format), built once by
  // the factory and shared by copies; immutable.
  std::shared_ptr<const internal::FastGeometry> fast_;
};

}  // namespace apverify::geometry
