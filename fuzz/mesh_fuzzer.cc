// libFuzzer target: the bounded mesh readers (the first byte picks the
// format: STL, OBJ, OFF, PLY or COLLADA), then the convex hull of a small
// mesh's vertices.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz/fuzz_util.h"
#include "geometry/convex_piece.h"
#include "model/mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace apverify;
  if (size < 1) return 0;
  static const char* kExt[] = {".stl", ".obj", ".off", ".ply", ".dae"};
  const std::string path =
      fuzz::WriteInput(std::string("mesh") + kExt[data[0] % 5], data + 1, size - 1);
  try {
    const model::TriangleMesh m = model::ReadMesh(path);
    (void)model::CalcMeshVolume(m);
    if (m.vertices.size() <= 512) geometry::ConvexPiece::FromPoints(m.vertices, "fuzz");
  } catch (const model::MeshError&) {
  } catch (const geometry::GeometryError&) {
  }
  return 0;
}
