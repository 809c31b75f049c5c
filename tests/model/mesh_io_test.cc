// Mesh files: every format reads a known cube to its volume, and hostile
// files (wrong headers, FIFOs, devices, oversized files) are refused with a
// message naming the file, before anything large is allocated.
#include <sys/stat.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "geometry/convex_piece.h"
#include "model/bounded_file.h"
#include "model/mesh_io.h"
#include "tests/model/temp_dir.h"

namespace apverify::model {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

// A cube of side 0.2 centred at (1, 2, 3): volume 0.008 m^3.
constexpr double kSide = 0.2, kVolume = 0.2 * 0.2 * 0.2;
const double kCenter[3] = {1, 2, 3};

struct Cube {
  std::vector<std::array<double, 3>> v;
  std::vector<std::array<int, 3>> t;  // outward, counter-clockwise
  std::vector<std::array<int, 4>> quads;
  Cube() {
    for (int i = 0; i < 8; ++i)
      v.push_back({kCenter[0] + (i & 1 ? 0.5 : -0.5) * kSide,
                   kCenter[1] + (i & 2 ? 0.5 : -0.5) * kSide,
                   kCenter[2] + (i & 4 ? 0.5 : -0.5) * kSide});
    quads = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& q : quads) {
      t.push_back({q[0], q[1], q[2]});
      t.push_back({q[0], q[2], q[3]});
    }
  }
};

std::string MeshError(const std::string& path) {
  try {
    ReadMesh(path);
  } catch (const model::MeshError& e) {
    return e.what();
  }
  return "";
}

// `tol`: relative; binary STL stores float32 coordinates (and std::to_string
// writes 6 decimals).
void ExpectCube(const std::string& path, double tol = 1e-9) {
  SCOPED_TRACE(path);
  const TriangleMesh mesh = ReadMesh(path);
  EXPECT_NEAR(CalcMeshVolume(mesh), kVolume, tol * kVolume);
  const auto piece = geometry::ConvexPiece::FromPoints(mesh.vertices, path);
  EXPECT_NEAR(piece.volume(), kVolume, tol * kVolume);
  EXPECT_EQ(piece.vertices().size(), 8u);
}

template <typename T>
void Put(std::string* out, T x, bool big_endian = false) {
  char b[sizeof(T)];
  std::memcpy(b, &x, sizeof(T));
  if (big_endian) std::reverse(b, b + sizeof(T));
  out->append(b, sizeof(T));
}

// Binary and ASCII STL of the cube read to its volume.
TEST(MeshIo, StlBinaryAndAscii) {
  testing::TempDir dir;
  const Cube c;
  std::string bin(80, ' ');
  bin.replace(0, 5, "solid");  // a binary file may start with "solid" too
  Put<uint32_t>(&bin, static_cast<uint32_t>(c.t.size()));
  std::string ascii = "solid cube\n";
  for (const auto& t : c.t) {
    for (int k = 0; k < 3; ++k) Put<float>(&bin, 0.0f);
    ascii += " facet normal 0 0 0\n  outer loop\n";
    for (int i : t) {
      for (int k = 0; k < 3; ++k) Put<float>(&bin, static_cast<float>(c.v[i][k]));
      ascii += "   vertex " + std::to_string(c.v[i][0]) + " " + std::to_string(c.v[i][1]) + " " +
               std::to_string(c.v[i][2]) + "\n";
    }
    Put<uint16_t>(&bin, 0);
    ascii += "  endloop\n endfacet\n";
  }
  ascii += "endsolid cube\n";
  ExpectCube(dir.Write("cube_binary.stl", bin), 1e-5);
  ExpectCube(dir.Write("cube_ascii.STL", ascii));
}

// OBJ with quads, "i/t/n" references and negative (relative) indices.
TEST(MeshIo, ObjPolygonsAndRelativeIndices) {
  testing::TempDir dir;
  const Cube c;
  std::string obj = "# cube\nmtllib none.mtl\no cube\n";
  for (const auto& v : c.v)
    obj += "v " + std::to_string(v[0]) + " " + std::to_string(v[1]) + " " + std::to_string(v[2]) + "\n";
  obj += "vt 0 0\nvn 0 0 1\n";
  for (size_t f = 0; f < c.quads.size(); ++f) {
    const auto& q = c.quads[f];
    if (f % 2)
      obj += "f " + std::to_string(q[0] - 8) + " " + std::to_string(q[1] - 8) + " " +
             std::to_string(q[2] - 8) + " " + std::to_string(q[3] - 8) + "\n";
    else
      obj += "f " + std::to_string(q[0] + 1) + "/1/1 " + std::to_string(q[1] + 1) + "//1 " +
             std::to_string(q[2] + 1) + "/1 " + std::to_string(q[3] + 1) + "\n";
  }
  ExpectCube(dir.Write("cube.obj", obj));
}

// OFF with comments and per-face colours.
TEST(MeshIo, OffWithCommentsAndColours) {
  testing::TempDir dir;
  const Cube c;
  std::string off = "OFF\n# a cube\n8 6 12\n";
  for (const auto& v : c.v)
    off += std::to_string(v[0]) + " " + std::to_string(v[1]) + " " + std::to_string(v[2]) + "\n";
  for (const auto& q : c.quads)
    off += "4 " + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " + std::to_string(q[2]) +
           " " + std::to_string(q[3]) + " 255 0 0\n";
  ExpectCube(dir.Write("cube.off", off));
}

// PLY in ASCII and both binary byte orders, with an extra element and
// property that are read past.
TEST(MeshIo, PlyAsciiAndBinary) {
  testing::TempDir dir;
  const Cube c;
  const std::string props =
      "element vertex 8\nproperty double x\nproperty double y\nproperty float z\n"
      "property uchar red\nelement face 6\nproperty list uchar int vertex_indices\n"
      "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n";
  std::string ascii = "ply\nformat ascii 1.0\ncomment test\n" + props;
  for (const auto& v : c.v)
    ascii += std::to_string(v[0]) + " " + std::to_string(v[1]) + " " + std::to_string(v[2]) + " 7\n";
  for (const auto& q : c.quads)
    ascii += "4 " + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " +
             std::to_string(q[2]) + " " + std::to_string(q[3]) + "\n";
  ascii += "0 1\n";
  ExpectCube(dir.Write("cube_ascii.ply", ascii));
  for (const bool big : {false, true}) {
    std::string bin = std::string("ply\nformat ") +
                      (big ? "binary_big_endian" : "binary_little_endian") + " 1.0\n" + props;
    for (const auto& v : c.v) {
      Put<double>(&bin, v[0], big);
      Put<double>(&bin, v[1], big);
      Put<float>(&bin, static_cast<float>(v[2]), big);
      Put<uint8_t>(&bin, 7);
    }
    for (const auto& q : c.quads) {
      Put<uint8_t>(&bin, 4);
      for (int i : q) Put<int32_t>(&bin, i, big);
    }
    Put<int32_t>(&bin, 0, big);
    Put<int32_t>(&bin, 1, big);
    ExpectCube(dir.Write(big ? "cube_big.ply" : "cube_little.ply", bin), 1e-5);
  }
}

// COLLADA: <unit meter="0.01"/> scales a 2-unit cube to 0.02 m (volume
// 8e-6 m^3); the node's translate of 10 units puts it at z = 0.1 m; the
// file's Z_UP is ignored (no rotation). Assimp works in float32.
TEST(MeshIo, ColladaUnitApplied) {
  const TriangleMesh mesh = ReadMesh(APVERIFY_TEST_DATA_DIR "/urdf/cube_cm.dae");
  const auto piece = geometry::ConvexPiece::FromPoints(mesh.vertices, "cube_cm.dae");
  EXPECT_NEAR(piece.volume(), 8e-6, 1e-5 * 8e-6);
  EXPECT_NEAR(CalcMeshVolume(mesh), 8e-6, 1e-5 * 8e-6);
  for (const auto& v : piece.vertices()) {
    EXPECT_NEAR(std::abs(v.x()), 0.01, 1e-8);
    EXPECT_NEAR(std::abs(v.y()), 0.01, 1e-8);
    EXPECT_NEAR(std::abs(v.z() - 0.1), 0.01, 1e-8);
  }
}

// Headers that declare more than the file holds are refused up front (an
// OFF declaring 999,999,999 faces in 32 bytes would otherwise ask for
// gigabytes), and so are truncated or empty meshes.
TEST(MeshIo, HeadersThatDoNotFitTheFileAreRefused) {
  testing::TempDir dir;
  std::string path = dir.Write("bomb.off", "OFF\n999999999 999999999 0\n0 0 0\n");
  EXPECT_THAT(MeshError(path), AllOf(HasSubstr(path), HasSubstr("999999999")));

  path = dir.Write("bomb.ply",
                   "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\n"
                   "property float x\nproperty float y\nproperty float z\nend_header\n");
  EXPECT_THAT(MeshError(path), AllOf(HasSubstr(path), HasSubstr("4000000000")));

  std::string stl(80, ' ');
  Put<uint32_t>(&stl, 99999999);
  stl += std::string(50, '\0');
  path = dir.Write("short.stl", stl);
  EXPECT_THAT(MeshError(path), AllOf(HasSubstr(path), HasSubstr("99999999")));

  path = dir.Write("bomb.dae", "<COLLADA><float_array count=\"999999999\">0 0 0</float_array></COLLADA>");
  EXPECT_THAT(MeshError(path), AllOf(HasSubstr(path), HasSubstr("999999999")));

  path = dir.Write("points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n");
  EXPECT_THAT(MeshError(path), AllOf(HasSubstr(path), HasSubstr("no triangles")));

  path = dir.Write("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
  EXPECT_THAT(MeshError(path), AllOf(HasSubstr(path), HasSubstr("line 4"), HasSubstr("out of range")));

  path = dir.Write("cube.3ds", "x");
  EXPECT_THAT(MeshError(path), AllOf(HasSubstr(path), HasSubstr(".3ds")));
}

// A FIFO, /dev/zero, a symlink to it and a folder are refused without being
// read (a FIFO would block, /dev/zero never ends); so is a file over the
// size cap (a sparse file: no disk used).
TEST(MeshIo, OnlyRegularFilesUnderTheCap) {
  testing::TempDir dir;
  const std::string fifo = dir.path() + "/pipe.stl";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THAT(MeshError(fifo), AllOf(HasSubstr(fifo), HasSubstr("FIFO")));
  EXPECT_THAT(MeshError("/dev/zero"), AllOf(HasSubstr("/dev/zero"), HasSubstr("character device")));
  const std::string link = dir.path() + "/zero.stl";
  std::filesystem::create_symlink("/dev/zero", link);
  EXPECT_THAT(MeshError(link), AllOf(HasSubstr(link), HasSubstr("character device")));
  const std::string folder = dir.path() + "/folder.obj";
  std::filesystem::create_directory(folder);
  EXPECT_THAT(MeshError(folder), AllOf(HasSubstr(folder), HasSubstr("directory")));
  const std::string big = dir.Write("big.stl", "");
  std::filesystem::resize_file(big, kMaxInputFileBytes + 1);
  EXPECT_THAT(MeshError(big), AllOf(HasSubstr(big), HasSubstr(std::to_string(kMaxInputFileBytes))));
  EXPECT_THAT(MeshError(dir.path() + "/missing.stl"), HasSubstr("does not exist"));
  try {
    ReadBoundedFile("/dev/zero");
    ADD_FAILURE() << "/dev/zero was read";
  } catch (const FileError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("/dev/zero"), HasSubstr("character device")));
  }
}

// The mesh volume is |sum of signed volumes|: the same for either orientation.
TEST(MeshIo, VolumeIgnoresOrientation) {
  const Cube c;
  TriangleMesh m;
  for (const auto& v : c.v) m.vertices.emplace_back(v[0], v[1], v[2]);
  for (const auto& t : c.t) m.triangles.emplace_back(t[0], t[2], t[1]);
  EXPECT_NEAR(CalcMeshVolume(m), kVolume, 1e-15);
}

}  // namespace
}  // namespace apverify::model
