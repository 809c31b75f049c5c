#include "model/urdf_collision.h"
#include "model/number_format.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "model/mesh_io.h"
#include "model/pose_util.h"
#include "model/primitive_shapes.h"

namespace apverify::model::internal {
namespace {

std::string Num(double x) { return FormatNumber(x); }

// Volumes in notes: four significant digits are enough to read.
std::string Short(double x) {
  std::ostringstream os;
  os << std::setprecision(4) << x;
  return os.str();
}

bool Positive(double x) { return std::isfinite(x) && x > 0; }

}  // namespace

void AddCollisionPiece(const ShapeSpec& shape, const Eigen::Isometry3d& X_BG,
                       const std::string& what, const MeshLookup& lookup, BodyDescription* body,
                       ImportLog* log) {
  std::vector<Eigen::Vector3d> pts;
  PieceSource src;
  std::string hull_what = what;
  switch (shape.kind) {
    case ShapeSpec::Kind::kBox:
      if (!Positive(shape.size.x()) || !Positive(shape.size.y()) || !Positive(shape.size.z())) {
        log->errors.push_back(what + ": box size = " + FormatVector(shape.size) +
                              "; every side must be > 0");
        return;
      }
      pts = BoxPoints(shape.size);
      src.source = "box " + FormatVector(shape.size, " x ");
      src.source_volume = shape.size.prod();
      break;
    case ShapeSpec::Kind::kCylinder:
      if (!Positive(shape.radius) || !Positive(shape.length)) {
        log->errors.push_back(what + ": cylinder radius = " + Num(shape.radius) + ", length = " +
                              Num(shape.length) + "; both must be > 0");
        return;
      }
      pts = CylinderPoints(shape.radius, shape.length, kCylinderSides);
      src.source = "cylinder r " + Num(shape.radius) + " l " + Num(shape.length) + " (" +
                   std::to_string(kCylinderSides) + "-sided prism around it)";
      src.source_volume = M_PI * shape.radius * shape.radius * shape.length;
      break;
    case ShapeSpec::Kind::kSphere:
      if (!Positive(shape.radius)) {
        log->errors.push_back(what + ": sphere radius = " + Num(shape.radius) + "; must be > 0");
        return;
      }
      pts = SpherePoints(shape.radius);
      src.source = "sphere r " + Num(shape.radius) + " (42-vertex polyhedron around it)";
      src.source_volume = 4.0 / 3.0 * M_PI * std::pow(shape.radius, 3);
      break;
    case ShapeSpec::Kind::kMesh: {
      if (!shape.scale.allFinite() || (shape.scale.array() == 0).any()) {
        log->errors.push_back(what + ": mesh '" + shape.filename + "' scale = " +
                              FormatVector(shape.scale) + "; must be finite and non-zero");
        return;
      }
      std::string path;
      try {
        path = ResolveFileReference(shape.filename, lookup.urdf_dir, lookup.search);
      } catch (const PackageError& e) {
        log->errors.push_back(what + ": mesh " + e.what());
        return;
      }
      TriangleMesh mesh;
      try {
        mesh = ReadMesh(path);
      } catch (const MeshError& e) {
        log->errors.push_back(what + ": " + e.what());
        return;
      }
      if (std::find(log->input_files.begin(), log->input_files.end(), path) ==
          log->input_files.end())
        log->input_files.push_back(path);
      for (auto& v : mesh.vertices) v = v.cwiseProduct(shape.scale);
      pts = mesh.vertices;
      src.source = "mesh " + path;
      if (shape.scale != Eigen::Vector3d::Ones()) src.source += " scale " + FormatVector(shape.scale);
      src.file = path;
      src.source_volume = CalcMeshVolume(mesh);
      hull_what = what + " (mesh file '" + path + "')";
      break;
    }
  }
  for (auto& p : pts) p = X_BG * p;
  try {
    body->collision.push_back(geometry::ConvexPiece::FromPoints(pts, hull_what));
  } catch (const geometry::GeometryError& e) {
    log->errors.push_back(std::string(e.what()) +
                          (shape.kind == ShapeSpec::Kind::kMesh ? " (a degenerate mesh)" : ""));
    return;
  }
  body->collision_sources.push_back(src);
  if (shape.kind == ShapeSpec::Kind::kMesh) {
    const double hull = body->collision.back().volume();
    log->notes.push_back(what + ": mesh '" + src.file + "' (volume " + Short(src.source_volume) +
                         " m^3) counts as its convex hull (volume " + Short(hull) + " m^3)");
  }
}

}  // namespace apverify::model::internal
