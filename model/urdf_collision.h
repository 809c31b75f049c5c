#pragma once
// Internal to apverify_model: one URDF collision element as a convex piece.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "model/description.h"
#include "model/package_path.h"

namespace apverify::model::internal {

/// What an import reports besides the description.
struct ImportLog {
  std::vector<std::string> errors;
  std::vector<std::string> notes;
  std::vector<std::string> input_files;
};

/// A URDF collision geometry, without urdfdom's types.
struct ShapeSpec {
  enum class Kind { kBox, kCylinder, kSphere, kMesh };
  Kind kind{Kind::kBox};
  Eigen::Vector3d size{Eigen::Vector3d::Zero()};  ///< box sides [m]
  double radius{0}, length{0};                    ///< cylinder, sphere [m]
  std::string filename;                           ///< mesh reference as written
  Eigen::Vector3d scale{Eigen::Vector3d::Ones()}; ///< mesh scale
};

/// Where mesh references are resolved.
struct MeshLookup {
  std::string urdf_dir;
  std::vector<PackageDir> search;
};

/// Adds the convex hull of `shape`, placed at X_BG (the geometry's frame in
/// the body), to body->collision with its PieceSource. `what` names the
/// element in messages ("robot.urdf: link 'arm' collision[1]"). Problems go
/// to log->errors, and what a user must know to log->notes.
void AddCollisionPiece(const ShapeSpec& shape, const Eigen::Isometry3d& X_BG,
                       const std::string& what, const MeshLookup& lookup, BodyDescription* body,
                       ImportLog* log);

}  // namespace apverify::model::internal
