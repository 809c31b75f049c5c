#include "model/description_export.h"
#include "model/number_format.h"

#include <set>
#include <sstream>

#include "model/pose_util.h"

namespace apverify::model {
namespace {

using internal::FormatVector;

std::string YamlQuote(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      const char hex[] = "0123456789abcdef";
      out += "\\x";
      out += hex[(c >> 4) & 0xf];
      out += hex[c & 0xf];
      continue;
    }
    out += c;
  }
  return out + "\"";
}

std::string YamlVector(const Eigen::Vector3d& v) { return "[" + FormatVector(v, ", ") + "]"; }

std::string XmlEscape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

// An XML comment may not contain "--".
std::string XmlComment(std::string s) {
  for (size_t at = s.find("--"); at != std::string::npos; at = s.find("--", at)) s.replace(at, 2, "- -");
  return "<!-- " + s + " -->";
}

std::string ObjOfPiece(const geometry::ConvexPiece& piece, const std::string& what) {
  std::string out = "# " + what + ": convex hull written by apverify\n";
  for (const Eigen::Vector3d& v : piece.vertices()) out += "v " + FormatVector(v) + "\n";
  for (const Eigen::Vector3i& t : piece.triangles())
    out += "f " + std::to_string(t[0] + 1) + " " + std::to_string(t[1] + 1) + " " +
           std::to_string(t[2] + 1) + "\n";
  return out;
}

std::string FileStem(const std::string& name) {
  std::string out;
  for (const char c : name)
    out += (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-') ? c : '_';
  return out.empty() ? "body" : out;
}

}  // namespace

std::string DescriptionToYaml(const RobotDescription& d) {
  std::ostringstream o;
  o << "# Robot description written by apverify";
  if (!d.source.empty()) o << " from " << d.source;
  o << "\n";
  for (const auto& n : d.notes) o << "# note: " << n << "\n";
  o << "name: " << YamlQuote(d.name) << "\n";
  o << "gravity: " << YamlVector(d.gravity) << "\n";
  o << "bodies:\n";
  for (const BodyDescription& b : d.bodies) {
    const Eigen::Matrix3d& I = b.inertia_com;
    o << "  - name: " << YamlQuote(b.name) << "\n";
    o << "    mass: " << FormatNumber(b.mass) << "\n";
    o << "    com: " << YamlVector(b.com) << "\n";
    o << "    inertia: {ixx: " << FormatNumber(I(0, 0)) << ", iyy: " << FormatNumber(I(1, 1))
      << ", izz: " << FormatNumber(I(2, 2)) << ", ixy: " << FormatNumber(I(0, 1))
      << ", ixz: " << FormatNumber(I(0, 2)) << ", iyz: " << FormatNumber(I(1, 2)) << "}\n";
    if (b.collision.empty()) continue;
    o << "    collision:\n";
    for (size_t k = 0; k < b.collision.size(); ++k) {
      if (k < b.collision_sources.size()) o << "      # " << b.collision_sources[k].source << "\n";
      o << "      - vertices:\n";
      for (const Eigen::Vector3d& v : b.collision[k].vertices())
        o << "          - " << YamlVector(v) << "\n";
    }
  }
  if (!d.joints.empty()) o << "joints:\n";
  for (const JointDescription& j : d.joints) {
    o << "  - name: " << YamlQuote(j.name) << "\n";
    o << "    type: " << ToString(j.type) << "\n";
    o << "    parent: " << YamlQuote(j.parent) << "\n";
    o << "    child: " << YamlQuote(j.child) << "\n";
    o << "    xyz: " << YamlVector(j.xyz) << "\n";
    o << "    rpy: " << YamlVector(j.rpy) << "\n";
    if (j.type == JointType::kFixed) continue;
    o << "    axis: " << YamlVector(j.axis) << "\n";
    o << "    lower: " << FormatNumber(j.lower) << "\n";
    o << "    upper: " << FormatNumber(j.upper) << "\n";
    o << "    effort: " << FormatNumber(j.effort) << "\n";
    o << "    damping: " << FormatNumber(j.damping) << "\n";
    if (j.stop_stiffness) o << "    stop_stiffness: " << FormatNumber(*j.stop_stiffness) << "\n";
    if (j.stop_dissipation)
      o << "    stop_dissipation: " << FormatNumber(*j.stop_dissipation) << "\n";
    if (j.velocity > 0) o << "    velocity: " << FormatNumber(j.velocity) << "\n";
  }
  if (!d.disabled_collisions.empty()) o << "disable_collisions:\n";
  for (const DisabledCollision& p : d.disabled_collisions)
    o << "  - {a: " << YamlQuote(p.a) << ", b: " << YamlQuote(p.b)
      << ", reason: " << YamlQuote(p.reason) << "}\n";
  return o.str();
}

UrdfExport DescriptionToUrdf(const RobotDescription& d, const std::string& mesh_dir_relative) {
  UrdfExport out;
  if (d.gravity != Eigen::Vector3d(0, 0, -9.81))
    out.warnings.push_back("gravity " + FormatVector(d.gravity) +
                           " is not written: a URDF has no gravity (loaders assume 0 0 -9.81)");
  std::string dir = mesh_dir_relative;
  while (!dir.empty() && dir.back() == '/') dir.pop_back();
  std::ostringstream o;
  o << "<?xml version=\"1.0\"?>\n";
  o << XmlComment("written by apverify" + (d.source.empty() ? "" : " from " + d.source)) << "\n";
  for (const auto& n : d.notes) o << XmlComment("note: " + n) << "\n";
  for (const auto& w : out.warnings) o << XmlComment("warning: " + w) << "\n";
  o << "<robot name=\"" << XmlEscape(d.name) << "\">\n";
  std::set<std::string> used;
  for (const BodyDescription& b : d.bodies) {
    const Eigen::Matrix3d& I = b.inertia_com;
    o << "  <link name=\"" << XmlEscape(b.name) << "\">\n";
    o << "    <inertial>\n";
    o << "      <origin xyz=\"" << FormatVector(b.com) << "\" rpy=\"0 0 0\"/>\n";
    o << "      <mass value=\"" << FormatNumber(b.mass) << "\"/>\n";
    o << "      <inertia ixx=\"" << FormatNumber(I(0, 0)) << "\" ixy=\"" << FormatNumber(I(0, 1))
      << "\" ixz=\"" << FormatNumber(I(0, 2)) << "\" iyy=\"" << FormatNumber(I(1, 1))
      << "\" iyz=\"" << FormatNumber(I(1, 2)) << "\" izz=\"" << FormatNumber(I(2, 2))
      << "\"/>\n";
    o << "    </inertial>\n";
    for (size_t k = 0; k < b.collision.size(); ++k) {
      std::string name = FileStem(b.name) + "_" + std::to_string(k);
      for (int n = 2; used.count(name); ++n) name = FileStem(b.name) + "_" + std::to_string(k) + "_" + std::to_string(n);
      used.insert(name);
      const std::string path = (dir.empty() ? "" : dir + "/") + name + ".obj";
      out.meshes.push_back(
          {path, ObjOfPiece(b.collision[k], "body '" + b.name + "' piece " + std::to_string(k))});
      o << "    <collision>\n";
      if (k < b.collision_sources.size())
        o << "      " << XmlComment(b.collision_sources[k].source) << "\n";
      o << "      <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n";
      o << "      <geometry><mesh filename=\"" << XmlEscape(path) << "\"/></geometry>\n";
      o << "    </collision>\n";
    }
    o << "  </link>\n";
  }
  for (const JointDescription& j : d.joints) {
    o << "  <joint name=\"" << XmlEscape(j.name) << "\" type=\"" << ToString(j.type) << "\">\n";
    o << "    <parent link=\"" << XmlEscape(j.parent) << "\"/>\n";
    o << "    <child link=\"" << XmlEscape(j.child) << "\"/>\n";
    o << "    <origin xyz=\"" << FormatVector(j.xyz) << "\" rpy=\"" << FormatVector(j.rpy)
      << "\"/>\n";
    if (j.type != JointType::kFixed) {
      o << "    <axis xyz=\"" << FormatVector(j.axis) << "\"/>\n";
      o << "    <limit lower=\"" << FormatNumber(j.lower) << "\" upper=\"" << FormatNumber(j.upper)
        << "\" effort=\"" << FormatNumber(j.effort) << "\" velocity=\""
        << FormatNumber(j.velocity) << "\"/>\n";
      o << "    <dynamics damping=\"" << FormatNumber(j.damping) << "\"/>\n";
    }
    o << "  </joint>\n";
  }
  o << "</robot>\n";
  out.urdf = o.str();

  std::ostringstream s;
  s << "<?xml version=\"1.0\"?>\n";
  s << XmlComment("collision pairs never checked, written by apverify") << "\n";
  s << "<robot name=\"" << XmlEscape(d.name) << "\">\n";
  for (const DisabledCollision& p : d.disabled_collisions)
    s << "  <disable_collisions link1=\"" << XmlEscape(p.a) << "\" link2=\"" << XmlEscape(p.b)
      << "\" reason=\"" << XmlEscape(p.reason) << "\"/>\n";
  s << "</robot>\n";
  out.srdf = s.str();
  return out;
}

}  // namespace apverify::model
