// COLLADA (.dae) through assimp, from the bytes already read and size-checked:
// the node transforms and <unit meter> are applied (assimp scales the root
// node by the unit), the <up_axis> is ignored as RViz and MoveIt do (URDF
// meshes are in the link frame whatever the file's up axis says).
#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <tinyxml2.h>

#include <map>
#include <set>
#include <vector>

#include "model/mesh_formats.h"

namespace apverify::model::internal {
namespace {

// A COLLADA array or accessor with count="N" needs at least N bytes of the
// file; refuse a larger count before assimp reserves memory for it.
void CheckCounts(const std::string& bytes) {
  const std::string key = "count=\"";
  for (size_t at = bytes.find(key); at != std::string::npos; at = bytes.find(key, at + 1)) {
    const size_t begin = at + key.size();
    const size_t end = bytes.find('"', begin);
    if (end == std::string::npos) return;  // malformed: assimp reports it
    std::uint64_t n = 0;
    if (!ParseCount(std::string_view(bytes).substr(begin, end - begin), &n)) continue;
    if (n > bytes.size())
      throw MeshError("declares count=\"" + std::to_string(n) + "\", more than its " +
                      std::to_string(bytes.size()) + " bytes can hold");
  }
}

// The text of every <TAG ...>...</TAG> element must hold only characters of
// `allowed`: assimp's COLLADA reader loops without end (memory growing) on
// an index list such as <p>0 2 n 1</p>, so such lists are refused here,
// before assimp sees them.
void CheckElementText(const std::string& bytes, const std::string& tag, const char* allowed,
                      const char* what) {
  const std::string open = "<" + tag, close = "</" + tag + ">";
  for (size_t at = bytes.find(open); at != std::string::npos; at = bytes.find(open, at + 1)) {
    const size_t after = at + open.size();
    if (after >= bytes.size()) return;
    const char next = bytes[after];
    if (next != '>' && next != ' ' && next != '\t' && next != '\n' && next != '\r') continue;
    const size_t begin = bytes.find('>', after);
    if (begin == std::string::npos) return;  // malformed: assimp reports it
    if (bytes[begin - 1] == '/') continue;   // <p/>: empty
    const size_t end = bytes.find(close, begin);
    if (end == std::string::npos) return;
    const size_t bad = bytes.find_first_not_of(allowed, begin + 1);
    if (bad < end)
      throw MeshError("the <" + tag + "> element at byte " + std::to_string(at) + " holds '" +
                      std::string(1, bytes[bad]) + "'; it must hold " + what);
    at = end;
  }
}

std::uint64_t CountTokens(const char* text) {
  std::uint64_t n = 0;
  for (bool in = false; text != nullptr && *text != '\0'; ++text) {
    const bool space = *text == ' ' || *text == '\t' || *text == '\n' || *text == '\r';
    if (!space && !in) ++n;
    in = !space;
  }
  return n;
}

// A whole-number attribute of `e` (`fallback` if absent).
std::uint64_t CountAttribute(const tinyxml2::XMLElement& e, const char* name,
                             const std::string& at, bool required, std::uint64_t fallback) {
  const char* value = e.Attribute(name);
  if (value == nullptr) {
    if (required) throw MeshError(at + " has no " + name + " attribute; COLLADA requires one");
    return fallback;
  }
  std::uint64_t n = 0;
  if (!ParseCount(value, &n))
    throw MeshError(at + " has " + name + "=\"" + value + "\"; it must be a whole number >= 0");
  return n;
}

// Every <..._array> must declare count="N" and hold N values, and every
// <accessor> must read inside the array it names: assimp reads through an
// accessor without checking it against its array (an array without count,
// so empty, read through an accessor made it dereference a null pointer,
// found by the mesh fuzzer), and assimp is not instrumented by the
// sanitizers, so an over-read short of a fault would pass unseen.
void CheckArraysAndAccessors(const tinyxml2::XMLElement& root) {
  std::map<std::string, std::uint64_t> sizes;  // array id -> values
  std::vector<const tinyxml2::XMLElement*> accessors, stack{&root};
  while (!stack.empty()) {
    const tinyxml2::XMLElement* e = stack.back();
    stack.pop_back();
    for (auto* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) stack.push_back(c);
    const std::string tag = e->Name();
    if (tag == "accessor") accessors.push_back(e);
    if (tag.size() <= 6 || tag.compare(tag.size() - 6, 6, "_array") != 0) continue;
    const std::string at = "the <" + tag + "> at line " + std::to_string(e->GetLineNum());
    const std::uint64_t count = CountAttribute(*e, "count", at, true, 0);
    const std::uint64_t held = CountTokens(e->GetText());
    if (held != count)
      throw MeshError(at + " declares count=\"" + std::to_string(count) + "\" but holds " +
                      std::to_string(held) + " values");
    if (const char* id = e->Attribute("id")) sizes[id] = count;
  }
  for (const tinyxml2::XMLElement* a : accessors) {
    const char* source = a->Attribute("source");
    const auto it = sizes.find(source != nullptr && source[0] == '#' ? source + 1 : "");
    if (it == sizes.end()) continue;  // assimp refuses an unresolved source
    const std::string at = "the <accessor> at line " + std::to_string(a->GetLineNum());
    const std::uint64_t count = CountAttribute(*a, "count", at, true, 0);
    const std::uint64_t stride = CountAttribute(*a, "stride", at, false, 1);
    const std::uint64_t offset = CountAttribute(*a, "offset", at, false, 0);
    std::uint64_t params = 0;
    for (auto* p = a->FirstChildElement("param"); p; p = p->NextSiblingElement("param")) ++params;
    if (stride == 0 || params > stride)
      throw MeshError(at + " has stride=\"" + std::to_string(stride) + "\" for " +
                      std::to_string(params) + " <param>; it must be >= 1 and >= the params");
    const std::uint64_t size = it->second;
    if (count > 0 && (offset > size || count > (size - offset) / stride))
      throw MeshError(at + " reads " + std::to_string(count) + " x stride " +
                      std::to_string(stride) + " values from offset " + std::to_string(offset) +
                      " of array '" + it->first + "', which holds " + std::to_string(size));
  }
}

// Every <input> of a mesh's <vertices> and primitives must name a semantic
// assimp reads there: with any other (a mutated "&POSITION", or "VERTEX" or
// "UV" inside <vertices>) assimp's COLLADA loader wrote past a buffer
// (heap-buffer-overflow in a memmove, found by the mesh fuzzer).
void CheckInputSemantics(const tinyxml2::XMLElement& root) {
  static const std::set<std::string> kVertexData = {"POSITION", "NORMAL",      "TEXCOORD",
                                                    "COLOR",    "TEXTANGENT",  "TEXBINORMAL",
                                                    "BINORMAL", "TANGENT"};
  static const std::set<std::string> kPrimitives = {"triangles", "polylist", "polygons",
                                                    "trifans",   "tristrips", "lines",
                                                    "linestrips"};
  std::vector<const tinyxml2::XMLElement*> stack{&root};
  while (!stack.empty()) {
    const tinyxml2::XMLElement* e = stack.back();
    stack.pop_back();
    for (auto* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) stack.push_back(c);
    const std::string tag = e->Name();
    const bool vertices = tag == "vertices";
    if (!vertices && !kPrimitives.count(tag)) continue;
    for (auto* in = e->FirstChildElement("input"); in; in = in->NextSiblingElement("input")) {
      const char* semantic = in->Attribute("semantic");
      const std::string sem = semantic == nullptr ? "" : semantic;
      if (kVertexData.count(sem) || (!vertices && sem == "VERTEX")) continue;
      throw MeshError("the <input> at line " + std::to_string(in->GetLineNum()) + " of a <" +
                      tag + "> has semantic=\"" + sem + "\"; it must be one of POSITION, " +
                      "NORMAL, TEXCOORD, COLOR, TEXTANGENT, TEXBINORMAL, BINORMAL, TANGENT" +
                      (vertices ? "" : ", VERTEX"));
    }
  }
}

// A primitive's count must be what assimp will read: it counts a <triangles>
// or <polylist> once per <p> (count primitives each) and a <polygons> once
// per <p> (one polygon each), and Debian's assimp asserts (abort) where the
// total differs from count: a <triangles count="12"> without a <p>, found by
// the mesh fuzzer.
void CheckPrimitiveCounts(const tinyxml2::XMLElement& root) {
  std::vector<const tinyxml2::XMLElement*> stack{&root};
  while (!stack.empty()) {
    const tinyxml2::XMLElement* e = stack.back();
    stack.pop_back();
    for (auto* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) stack.push_back(c);
    const std::string tag = e->Name();
    const bool per_p = tag == "triangles" || tag == "polylist";
    if (!per_p && tag != "polygons") continue;
    const std::string at = "the <" + tag + "> at line " + std::to_string(e->GetLineNum());
    const std::uint64_t count = CountAttribute(*e, "count", at, true, 0);
    std::uint64_t lists = 0;
    for (auto* p = e->FirstChildElement("p"); p; p = p->NextSiblingElement("p")) ++lists;
    if (per_p && count > 0 && lists != 1)
      throw MeshError(at + " has count=\"" + std::to_string(count) + "\" and " +
                      std::to_string(lists) + " <p> index lists; it must hold exactly one");
    if (!per_p && lists != count)
      throw MeshError(at + " has count=\"" + std::to_string(count) + "\" but " +
                      std::to_string(lists) + " <p> polygons; they must be equal");
  }
}

void AddNode(const aiScene& scene, const aiNode& node, const aiMatrix4x4& X_parent,
             TriangleMesh* out) {
  const aiMatrix4x4 X = X_parent * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    const int first = static_cast<int>(out->vertices.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = X * mesh.mVertices[v];
      out->vertices.emplace_back(p.x, p.y, p.z);
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no volume
      out->triangles.emplace_back(first + static_cast<int>(face.mIndices[0]),
                                  first + static_cast<int>(face.mIndices[1]),
                                  first + static_cast<int>(face.mIndices[2]));
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) AddNode(scene, *node.mChildren[c], X, out);
}

}  // namespace

TriangleMesh ParseCollada(const std::string& bytes) {
  // Well-formed XML first, checked by tinyxml2, which names the line
  // (assimp's messages do not).
  {
    tinyxml2::XMLDocument doc;
    if (doc.Parse(bytes.data(), bytes.size()) != tinyxml2::XML_SUCCESS)
      throw MeshError("line " + std::to_string(doc.ErrorLineNum()) + ": not XML: " +
                      doc.ErrorStr());
    const tinyxml2::XMLElement* collada = doc.FirstChildElement("COLLADA");
    if (collada == nullptr) throw MeshError("has no <COLLADA> element; not a COLLADA file");
    CheckArraysAndAccessors(*collada);
    CheckInputSemantics(*collada);
    CheckPrimitiveCounts(*collada);
  }
  CheckCounts(bytes);
  static const char kSpace[] = " \t\r\n";
  const std::string digits = std::string("0123456789") + kSpace;
  for (const char* tag : {"p", "vcount", "h", "v"})
    CheckElementText(bytes, tag, digits.c_str(), "whole numbers >= 0 (indices or counts)");
  CheckElementText(bytes, "int_array", (digits + "-+").c_str(), "whole numbers");
  CheckElementText(bytes, "float_array", (digits + "-+.eE").c_str(), "finite numbers");
  Assimp::Importer importer;
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene = nullptr;
  try {
    scene = importer.ReadFileFromMemory(bytes.data(), bytes.size(), aiProcess_Triangulate, "dae");
  } catch (const std::exception& e) {
    throw MeshError(std::string("is not a readable COLLADA file: ") + e.what());
  }
  if (!scene || !scene->mRootNode)
    throw MeshError(std::string("is not a readable COLLADA file: ") + importer.GetErrorString());
  TriangleMesh mesh;
  AddNode(*scene, *scene->mRootNode, aiMatrix4x4(), &mesh);
  return mesh;
}

}  // namespace apverify::model::internal
