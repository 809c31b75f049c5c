#pragma once
// Mesh files of collision geometry: STL (binary and ASCII), OBJ, PLY (ASCII
// and binary), OFF, and COLLADA (.dae, through assimp). Every reader is
// bounded: only regular files up to kMaxInputFileBytes, and a header that
// declares more vertices or faces than the file's size can hold is refused
// before anything is allocated for them.
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace apverify::model {

/// A triangle soup [m]: COLLADA's unit is applied; the other formats carry
/// no unit and are taken as metres.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;  ///< indices into vertices; polygons fanned
};

/// A mesh file that cannot be used. The message names the file and the rule.
class MeshError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The file name extensions ReadMesh understands, for messages.
const char* SupportedMeshFormats();

/// Reads a mesh file; the format is chosen by its extension (case-insensitive:
/// .stl .obj .ply .off .dae). COLLADA: the <unit meter> scale and the node
/// transforms are applied, the <up_axis> is ignored (as RViz and MoveIt do).
/// @throws MeshError if the file is missing, not a regular file, over the
///         size cap, malformed, has a non-finite coordinate or no triangle.
TriangleMesh ReadMesh(const std::string& path);

/// |sum over the triangles of det[a b c] / 6| [m^3]: the volume enclosed by a
/// closed, consistently oriented mesh (meaningless for an open one).
double CalcMeshVolume(const TriangleMesh& mesh);

}  // namespace apverify::model
