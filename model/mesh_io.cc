// ReadMesh: the file checks and the format dispatch, with the STL, OBJ and OFF
// parsers (PLY in mesh_ply.cc, COLLADA in mesh_collada.cc).
#include "model/mesh_io.h"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>

#include <Eigen/Geometry>

#include "model/bounded_file.h"
#include "model/mesh_formats.h"

namespace apverify::model {
namespace internal {
namespace {

// Vertex indices are ints: 2^31 - 1 vertices at most (far above what a file
// under the size cap can hold).
constexpr std::uint64_t kMaxVertices = 0x7fffffff;

std::string Line(const TextCursor& c) { return "line " + std::to_string(c.line()) + ": "; }

Eigen::Vector3d ReadVertex(TextCursor* c, std::string_view (TextCursor::*next)(),
                           const char* what) {
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    const int line = c->line();
    const std::string_view t = (c->*next)();
    if (!ParseNumber(t, &v[i]))
      throw MeshError("line " + std::to_string(line) + ": " + what + " coordinate '" +
                      std::string(t) + "' is not a finite number");
  }
  return v;
}

bool StartsWithWord(const std::string& bytes, const char* word) {
  size_t i = 0;
  while (i < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[i]))) ++i;
  return bytes.compare(i, std::strlen(word), word) == 0;
}

float LittleEndianFloat(const char* p) {
  std::uint32_t u = 0;
  for (int i = 3; i >= 0; --i) u = (u << 8) | static_cast<unsigned char>(p[i]);
  float f;
  std::memcpy(&f, &u, sizeof f);
  return f;
}

TriangleMesh ParseBinaryStl(const std::string& bytes, std::uint64_t n) {
  TriangleMesh mesh;
  mesh.vertices.reserve(3 * n);
  mesh.triangles.reserve(n);
  for (std::uint64_t t = 0; t < n; ++t) {
    const char* facet = bytes.data() + 84 + 50 * t;
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d v;
      for (int i = 0; i < 3; ++i) v[i] = LittleEndianFloat(facet + 12 + 12 * k + 4 * i);
      if (!v.allFinite())
        throw MeshError("triangle " + std::to_string(t) + " has a non-finite coordinate");
      mesh.vertices.push_back(v);
    }
    const int i0 = static_cast<int>(3 * t);
    mesh.triangles.emplace_back(i0, i0 + 1, i0 + 2);
  }
  return mesh;
}

TriangleMesh ParseAsciiStl(const std::string& bytes) {
  TriangleMesh mesh;
  TextCursor c(bytes);
  std::vector<int> loop;
  bool in_loop = false;
  for (std::string_view t = c.Token(); !t.empty(); t = c.Token()) {
    if (t == "solid" || t == "facet" || t == "endsolid") {
      c.NextLine();  // the solid's name, the facet's normal
    } else if (t == "outer") {
      if (c.TokenOnLine() != "loop") throw MeshError(Line(c) + "expected 'outer loop'");
      loop.clear();
      in_loop = true;
    } else if (t == "vertex") {
      if (!in_loop) throw MeshError(Line(c) + "'vertex' outside 'outer loop'");
      if (mesh.vertices.size() >= kMaxVertices) throw MeshError("too many vertices");
      loop.push_back(static_cast<int>(mesh.vertices.size()));
      mesh.vertices.push_back(ReadVertex(&c, &TextCursor::TokenOnLine, "vertex"));
    } else if (t == "endloop") {
      if (loop.size() < 3)
        throw MeshError(Line(c) + "a facet needs at least 3 vertices, this one has " +
                        std::to_string(loop.size()));
      AddPolygon(loop, &mesh);
      in_loop = false;
    } else if (t == "endfacet") {
      // nothing to do
    } else {
      throw MeshError(Line(c) + "unexpected '" + std::string(t.substr(0, 40)) +
                      "' in an ASCII STL");
    }
  }
  return mesh;
}

// The next token that is not inside a '#' comment.
std::string_view OffToken(TextCursor* c) {
  for (;;) {
    const std::string_view t = c->Token();
    if (t.empty() || t.front() != '#') return t;
    c->NextLine();
  }
}

}  // namespace

TriangleMesh ParseStl(const std::string& bytes) {
  // Binary STL: an 80-byte header, a uint32 triangle count n, then n records
  // of 50 bytes. A binary file may begin with "solid" too, so the size
  // decides first.
  std::uint64_t n = 0;
  if (bytes.size() >= 84) {
    for (int i = 83; i >= 80; --i) n = (n << 8) | static_cast<unsigned char>(bytes[i]);
    if (84 + 50 * n == bytes.size()) return ParseBinaryStl(bytes, n);
  }
  if (StartsWithWord(bytes, "solid")) return ParseAsciiStl(bytes);
  if (bytes.size() < 84)
    throw MeshError("is " + std::to_string(bytes.size()) +
                    " bytes long, too short for a binary STL (84 bytes at least) and does not "
                    "start with 'solid' (ASCII STL)");
  throw MeshError("is neither a binary STL (its header declares " + std::to_string(n) +
                  " triangles, which need 84 + 50 * " + std::to_string(n) +
                  " bytes, but the file has " + std::to_string(bytes.size()) +
                  ") nor an ASCII STL (which starts with 'solid')");
}

TriangleMesh ParseObj(const std::string& bytes) {
  TriangleMesh mesh;
  TextCursor c(bytes);
  std::vector<std::int64_t> face;
  std::vector<std::vector<std::int64_t>> faces;
  std::vector<int> face_lines;
  while (!c.AtEnd()) {
    const std::string_view t = c.TokenOnLine();
    if (t == "v") {
      if (mesh.vertices.size() >= kMaxVertices) throw MeshError("too many vertices");
      mesh.vertices.push_back(ReadVertex(&c, &TextCursor::TokenOnLine, "vertex"));
    } else if (t == "f") {
      face.clear();
      for (std::string_view r = c.TokenOnLine(); !r.empty(); r = c.TokenOnLine()) {
        // "i", "i/t", "i//n" or "i/t/n"; a negative i counts back from the
        // last vertex defined so far.
        const std::string_view idx = r.substr(0, r.find('/'));
        std::int64_t i = 0;
        const auto res = std::from_chars(idx.data(), idx.data() + idx.size(), i);
        if (res.ec != std::errc() || res.ptr != idx.data() + idx.size() || i == 0)
          throw MeshError(Line(c) + "face vertex '" + std::string(r) +
                          "' is not a vertex index (1-based, or negative)");
        face.push_back(i > 0 ? i - 1 : static_cast<std::int64_t>(mesh.vertices.size()) + i);
      }
      if (face.size() < 3)
        throw MeshError(Line(c) + "a face needs at least 3 vertices, this one has " +
                        std::to_string(face.size()));
      faces.push_back(face);
      face_lines.push_back(c.line());
    }
    c.NextLine();  // texture coordinates, normals, groups, materials, comments
  }
  for (size_t f = 0; f < faces.size(); ++f) {
    for (const std::int64_t i : faces[f])
      if (i < 0 || i >= static_cast<std::int64_t>(mesh.vertices.size()))
        throw MeshError("line " + std::to_string(face_lines[f]) + ": face vertex " +
                        std::to_string(i + 1) + " is out of range (" +
                        std::to_string(mesh.vertices.size()) + " vertices)");
    AddPolygon(faces[f], &mesh);
  }
  return mesh;
}

TriangleMesh ParseOff(const std::string& bytes) {
  TextCursor c(bytes);
  std::string_view t = OffToken(&c);
  if (t != "OFF" && t != "COFF" && t != "NOFF" && t != "CNOFF")
    throw MeshError("does not start with 'OFF' (found '" + std::string(t.substr(0, 40)) + "')");
  std::uint64_t n[3];
  const char* names[] = {"vertex count", "face count", "edge count"};
  for (int i = 0; i < 3; ++i) {
    t = OffToken(&c);
    if (!ParseCount(t, &n[i]))
      throw MeshError(Line(c) + names[i] + " '" + std::string(t.substr(0, 40)) +
                      "' is not a non-negative integer");
  }
  const std::uint64_t nv = n[0], nf = n[1];
  // Each vertex has 3 numbers and each face at least 4, each at least one
  // character and a separator: refuse a header the rest of the file cannot
  // hold before allocating anything for it.
  const std::uint64_t room = c.remaining();
  if (nv > room / 6 || nf > room / 8 || 6 * nv + 8 * nf > room + 1)
    throw MeshError("the header declares " + std::to_string(nv) + " vertices and " +
                    std::to_string(nf) + " faces, more than the " + std::to_string(room) +
                    " bytes after it can hold (at least 6 bytes a vertex and 8 a face)");
  TriangleMesh mesh;
  mesh.vertices.reserve(nv);
  for (std::uint64_t v = 0; v < nv; ++v) {
    Eigen::Vector3d p;
    for (int i = 0; i < 3; ++i) {
      t = OffToken(&c);
      if (!ParseNumber(t, &p[i]))
        throw MeshError(Line(c) + "vertex " + std::to_string(v) + " coordinate '" +
                        std::string(t.substr(0, 40)) + "' is not a finite number");
    }
    mesh.vertices.push_back(p);
    c.NextLine();  // a colour, if any
  }
  std::vector<std::uint64_t> face;
  for (std::uint64_t f = 0; f < nf; ++f) {
    std::uint64_t k = 0;
    t = OffToken(&c);
    if (!ParseCount(t, &k) || k < 3 || k > c.remaining() / 2 + 1)
      throw MeshError(Line(c) + "face " + std::to_string(f) + " vertex count '" +
                      std::string(t.substr(0, 40)) + "' must be an integer >= 3 that fits the file");
    face.clear();
    for (std::uint64_t j = 0; j < k; ++j) {
      std::uint64_t i = 0;
      t = OffToken(&c);
      if (!ParseCount(t, &i) || i >= nv)
        throw MeshError(Line(c) + "face " + std::to_string(f) + " vertex index '" +
                        std::string(t.substr(0, 40)) + "' must be an integer below " +
                        std::to_string(nv));
      face.push_back(i);
    }
    AddPolygon(face, &mesh);
    c.NextLine();
  }
  return mesh;
}

}  // namespace internal

const char* SupportedMeshFormats() { return ".stl, .obj, .ply, .off or .dae"; }

TriangleMesh ReadMesh(const std::string& path) {
  const std::string at = "mesh file '" + path + "'";
  std::string bytes;
  try {
    bytes = ReadBoundedFile(path);
  } catch (const FileError& e) {
    throw MeshError("mesh file " + std::string(e.what()));
  }
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  TriangleMesh (*parse)(const std::string&) = nullptr;
  if (ext == ".stl") parse = internal::ParseStl;
  if (ext == ".obj") parse = internal::ParseObj;
  if (ext == ".off") parse = internal::ParseOff;
  if (ext == ".ply") parse = internal::ParsePly;
  if (ext == ".dae") parse = internal::ParseCollada;
  if (!parse)
    throw MeshError(at + ": extension '" + ext + "' is not a mesh format read here; expected " +
                    SupportedMeshFormats());
  TriangleMesh mesh;
  try {
    mesh = parse(bytes);
  } catch (const MeshError& e) {
    throw MeshError(at + ": " + e.what());
  }
  if (mesh.triangles.empty())
    throw MeshError(at + ": has no triangles (an empty mesh); a collision mesh needs a volume");
  for (size_t i = 0; i < mesh.vertices.size(); ++i)
    if (!mesh.vertices[i].allFinite())
      throw MeshError(at + ": vertex " + std::to_string(i) + " has a non-finite coordinate");
  return mesh;
}

double CalcMeshVolume(const TriangleMesh& mesh) {
  double six_v = 0;
  for (const Eigen::Vector3i& t : mesh.triangles)
    six_v += mesh.vertices[t[0]].dot(mesh.vertices[t[1]].cross(mesh.vertices[t[2]]));
  return std::abs(six_v) / 6;
}

}  // namespace apverify::model
