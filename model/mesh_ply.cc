// PLY (ASCII, binary little- and big-endian): the "vertex" element's x, y, z
// and the "face" element's vertex_indices (or vertex_index) list; any other
// element or property is read past. Element counts are checked against the
// bytes that follow the header before anything is allocated for them.
#include <cstring>
#include <sstream>

#include "model/mesh_formats.h"

namespace apverify::model::internal {
namespace {

enum class Format { kAscii, kLittle, kBig };

struct Property {
  std::string name;
  int size{0};             // bytes of the scalar (binary), or of a list's values
  bool is_float{false};    // for scalars and list values
  bool is_list{false};
  int count_size{0};       // bytes of a list's count
};

struct Element {
  std::string name;
  std::uint64_t count{0};
  std::vector<Property> properties;
};

// Size in bytes of a PLY scalar type, 0 if the name is not one.
int TypeSize(const std::string& type, bool* is_float) {
  *is_float = type == "float" || type == "float32" || type == "double" || type == "float64";
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
  if (type == "int" || type == "uint" || type == "int32" || type == "uint32" ||
      type == "float" || type == "float32")
    return 4;
  if (type == "double" || type == "float64") return 8;
  return 0;
}
bool IsSigned(const std::string& type) {
  return type == "char" || type == "int8" || type == "short" || type == "int16" ||
         type == "int" || type == "int32";
}

struct Header {
  Format format{Format::kAscii};
  std::vector<Element> elements;
  std::vector<std::vector<bool>> is_signed;  // per element, per property (value type)
  size_t data_begin{0};
};

Header ParseHeader(const std::string& bytes) {
  Header h;
  const size_t end = bytes.find("end_header");
  if (bytes.compare(0, 3, "ply") != 0 || end == std::string::npos)
    throw MeshError("is not a PLY file ('ply' ... 'end_header' missing)");
  const size_t nl = bytes.find('\n', end);
  h.data_begin = nl == std::string::npos ? bytes.size() : nl + 1;
  std::istringstream in(bytes.substr(0, end));
  std::string line;
  std::getline(in, line);  // "ply"
  bool have_format = false;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    std::istringstream words(line);
    std::string key;
    words >> key;
    const std::string at = "header line " + std::to_string(line_no) + ": ";
    if (key.empty() || key == "comment" || key == "obj_info") continue;
    if (key == "format") {
      std::string f;
      words >> f;
      if (f == "ascii") h.format = Format::kAscii;
      else if (f == "binary_little_endian") h.format = Format::kLittle;
      else if (f == "binary_big_endian") h.format = Format::kBig;
      else throw MeshError(at + "unknown format '" + f + "'");
      have_format = true;
    } else if (key == "element") {
      Element e;
      std::string count;
      words >> e.name >> count;
      if (!ParseCount(count, &e.count))
        throw MeshError(at + "element '" + e.name + "' count '" + count +
                        "' is not a non-negative integer");
      h.elements.push_back(e);
      h.is_signed.emplace_back();
    } else if (key == "property") {
      if (h.elements.empty()) throw MeshError(at + "property before any element");
      Property p;
      std::string type;
      words >> type;
      bool value_signed = false;
      if (type == "list") {
        std::string count_type, value_type;
        words >> count_type >> value_type >> p.name;
        bool count_float = false;
        p.is_list = true;
        p.count_size = TypeSize(count_type, &count_float);
        p.size = TypeSize(value_type, &p.is_float);
        if (p.count_size == 0 || count_float || p.size == 0)
          throw MeshError(at + "list property '" + p.name + "' has bad types '" + count_type +
                          "', '" + value_type + "'");
        value_signed = IsSigned(value_type);
      } else {
        words >> p.name;
        p.size = TypeSize(type, &p.is_float);
        if (p.size == 0) throw MeshError(at + "unknown property type '" + type + "'");
        value_signed = IsSigned(type);
      }
      h.elements.back().properties.push_back(p);
      h.is_signed.back().push_back(value_signed);
    } else {
      throw MeshError(at + "unknown header keyword '" + key + "'");
    }
  }
  if (!have_format) throw MeshError("the PLY header has no 'format' line");
  return h;
}

// Reads the body's values one at a time, binary or ASCII, within bounds.
class ValueReader {
 public:
  ValueReader(const std::string& bytes, const Header& h)
      : format_(h.format), p_(bytes.data() + h.data_begin), end_(bytes.data() + bytes.size()),
        text_(std::string_view(p_, static_cast<size_t>(end_ - p_))) {}

  size_t remaining() const {
    return format_ == Format::kAscii ? text_.remaining() : static_cast<size_t>(end_ - p_);
  }

  double Read(int size, bool is_float, bool is_signed) {
    if (format_ == Format::kAscii) {
      const std::string_view t = text_.Token();
      double v = 0;
      if (!ParseNumber(t, &v))
        throw MeshError("line " + std::to_string(text_.line()) + " of the data: '" +
                        std::string(t.substr(0, 40)) + "' is not a finite number");
      return v;
    }
    if (end_ - p_ < size) throw MeshError("the data ends early (truncated binary PLY)");
    unsigned char b[8];
    std::memcpy(b, p_, size);
    p_ += size;
    if (format_ == Format::kBig)
      for (int i = 0; i < size / 2; ++i) std::swap(b[i], b[size - 1 - i]);
    std::uint64_t u = 0;
    for (int i = size - 1; i >= 0; --i) u = (u << 8) | b[i];
    if (is_float && size == 4) {
      float f;
      const auto u32 = static_cast<std::uint32_t>(u);
      std::memcpy(&f, &u32, 4);
      return f;
    }
    if (is_float) {
      double d;
      std::memcpy(&d, &u, 8);
      return d;
    }
    if (is_signed && size < 8 && (u >> (8 * size - 1))) return static_cast<double>(u) - std::ldexp(1.0, 8 * size);
    return static_cast<double>(u);
  }

 private:
  Format format_;
  const char* p_;
  const char* end_;
  TextCursor text_;
};

}  // namespace

TriangleMesh ParsePly(const std::string& bytes) {
  const Header h = ParseHeader(bytes);
  // The least number of bytes an item of each element takes: a binary scalar
  // its size, a list its count; in ASCII a value and a separator.
  std::uint64_t room = bytes.size() - h.data_begin, need = 0;
  for (const Element& e : h.elements) {
    std::uint64_t item = 0;
    for (const Property& p : e.properties)
      item += h.format == Format::kAscii ? 2 : (p.is_list ? p.count_size : p.size);
    // Items without properties would be read from nothing, e.count times
    // (a fuzz finding: 57763577637 of them, a hang).
    if (item == 0 && e.count > 0)
      throw MeshError("element '" + e.name + "' declares " + std::to_string(e.count) +
                      " items but no properties; an item must hold at least one value");
    if (item > 0 && e.count > (room + 1) / item)
      throw MeshError("element '" + e.name + "' declares " + std::to_string(e.count) +
                      " items, more than the " + std::to_string(room) +
                      " bytes of data can hold");
    need += e.count * item;
    if (need > room + 1)
      throw MeshError("the header's elements need at least " + std::to_string(need) +
                      " bytes, but the data has only " + std::to_string(room));
  }
  TriangleMesh mesh;
  ValueReader r(bytes, h);
  std::vector<std::uint64_t> face;
  for (size_t ei = 0; ei < h.elements.size(); ++ei) {
    const Element& e = h.elements[ei];
    const bool is_vertex = e.name == "vertex", is_face = e.name == "face";
    int axis[3] = {-1, -1, -1}, list = -1;
    for (size_t k = 0; k < e.properties.size(); ++k) {
      const std::string& n = e.properties[k].name;
      if (is_vertex && (n == "x" || n == "y" || n == "z") && !e.properties[k].is_list)
        axis[n[0] - 'x'] = static_cast<int>(k);
      if (is_face && (n == "vertex_indices" || n == "vertex_index") && e.properties[k].is_list)
        list = static_cast<int>(k);
    }
    if (is_vertex && (axis[0] < 0 || axis[1] < 0 || axis[2] < 0))
      throw MeshError("element 'vertex' lacks an x, y or z property");
    if (is_face && list < 0)
      throw MeshError("element 'face' lacks a 'vertex_indices' list property");
    if (is_vertex) mesh.vertices.reserve(e.count);
    for (std::uint64_t item = 0; item < e.count; ++item) {
      Eigen::Vector3d v = Eigen::Vector3d::Zero();
      for (size_t k = 0; k < e.properties.size(); ++k) {
        const Property& p = e.properties[k];
        const bool sign = h.is_signed[ei][k];
        if (!p.is_list) {
          const double x = r.Read(p.size, p.is_float, sign);
          for (int a = 0; a < 3; ++a)
            if (axis[a] == static_cast<int>(k)) v[a] = x;
          continue;
        }
        const double n = r.Read(p.count_size, false, false);
        const int value_bytes = h.format == Format::kAscii ? 2 : p.size;
        if (n < 0 || n != std::floor(n) ||
            n * value_bytes > static_cast<double>(r.remaining()) + 1)
          throw MeshError("element '" + e.name + "' item " + std::to_string(item) +
                          ": list length " + std::to_string(n) + " does not fit the file");
        face.clear();
        for (std::uint64_t j = 0; j < static_cast<std::uint64_t>(n); ++j) {
          const double i = r.Read(p.size, p.is_float, sign);
          // Another list (texture coordinates, ...) is read past, never cast:
          // its values may be any float (a cast of NaN or 1e300 to an
          // integer is undefined; found by the mesh fuzzer).
          if (static_cast<int>(k) != list) continue;
          if (!(i >= 0 && i == std::floor(i) && i < static_cast<double>(mesh.vertices.size())))
            throw MeshError("face " + std::to_string(item) + ": vertex index " +
                            std::to_string(i) + " is out of range (" +
                            std::to_string(mesh.vertices.size()) + " vertices)");
          face.push_back(static_cast<std::uint64_t>(i));
        }
        if (static_cast<int>(k) == list) {
          if (face.size() < 3)
            throw MeshError("face " + std::to_string(item) + " has fewer than 3 vertices");
          AddPolygon(face, &mesh);
        }
      }
      if (is_vertex) {
        if (!v.allFinite())
          throw MeshError("vertex " + std::to_string(item) + " has a non-finite coordinate");
        mesh.vertices.push_back(v);
      }
    }
  }
  return mesh;
}

}  // namespace apverify::model::internal
