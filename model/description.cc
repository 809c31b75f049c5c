#include "model/description.h"
#include "model/number_format.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "model/mesh_io.h"
#include "model/pose_util.h"
#include "model/primitive_shapes.h"
#include "model/yaml_reader.h"

#ifndef APVERIFY_DATA_DIR
#error "APVERIFY_DATA_DIR must name the folder of the shipped descriptions"
#endif

namespace apverify::model {
namespace {

using internal::RotationFromRpy;

bool AllFinite(const Eigen::Vector3d& v) { return v.allFinite(); }

using internal::BoxPoints;
using internal::CylinderPoints;


// "1e+07" as the messages spell a bound.
std::string Limit(double v) { return FormatNumber(v); }

class DescriptionParser {
 public:
  explicit DescriptionParser(YamlReader* r) : r_(*r) {}

  RobotDescription Parse() {
    RobotDescription d;
    d.source = r_.path();
    d.input_files.push_back(r_.path());
    const YAML::Node& root = r_.root();
    if (!r_.CheckMap(root, "", {"name", "gravity", "bodies", "joints", "disable_collisions"}))
      return d;
    d.name = r_.String(root, "", "name");
    d.gravity = r_.Vec3(root, "", "gravity", Eigen::Vector3d(0, 0, -9.81));
    BoundVec3(root["gravity"], "gravity", d.gravity, kMaxGravity, "m/s^2");

    YAML::Node bodies = r_.Child(root, "", "bodies", true);
    if (bodies.IsDefined()) {
      if (!bodies.IsSequence() || bodies.size() == 0)
        r_.Error(bodies, "bodies", "must be a non-empty list of bodies");
      else
        for (size_t i = 0; i < bodies.size(); ++i) d.bodies.push_back(Body(bodies[i], i));
    }
    YAML::Node joints = r_.Child(root, "", "joints", false);
    if (joints.IsDefined()) {
      if (!joints.IsSequence())
        r_.Error(joints, "joints", "must be a list of joints");
      else
        for (size_t i = 0; i < joints.size(); ++i) d.joints.push_back(Joint(joints[i], i));
    }
    YAML::Node off = r_.Child(root, "", "disable_collisions", false);
    if (off.IsDefined()) {
      if (!off.IsSequence())
        r_.Error(off, "disable_collisions", "must be a list of {a, b, reason}");
      else
        for (size_t i = 0; i < off.size(); ++i) {
          const std::string k = Index("disable_collisions", i);
          if (!r_.CheckMap(off[i], k, {"a", "b", "reason"})) continue;
          d.disabled_collisions.push_back(
              {r_.String(off[i], k, "a"), r_.String(off[i], k, "b"),
               r_.String(off[i], k, "reason", std::string())});
          disabled_entry_.push_back(i);  // a bad entry before it is skipped
        }
    }
    d.input_files.insert(d.input_files.end(), mesh_files_.begin(), mesh_files_.end());
    CheckNames(d, bodies, joints);
    CheckTree(d, joints);
    CheckDisabled(d, off);
    return d;
  }

 private:
  BodyDescription Body(const YAML::Node& n, size_t i) {
    BodyDescription b;
    const std::string k = Index("bodies", i);
    if (!r_.CheckMap(n, k, {"name", "mass", "com", "inertia", "collision"})) return b;
    b.name = r_.String(n, k, "name");
    b.mass = r_.Number(n, k, "mass");
    if (std::isfinite(b.mass) && !(b.mass > 0 && b.mass <= kMaxMass))
      r_.Error(n["mass"], Dot(k, "mass"), "must be > 0 and at most " + Limit(kMaxMass) + " kg");
    b.com = r_.Vec3(n, k, "com");
    BoundVec3(n["com"], Dot(k, "com"), b.com, kMaxCoordinate, "m");
    YAML::Node in = r_.Child(n, k, "inertia", true);
    const std::string ki = Dot(k, "inertia");
    if (in.IsDefined() && r_.CheckMap(in, ki, {"ixx", "iyy", "izz", "ixy", "ixz", "iyz"})) {
      const double ixx = r_.Number(in, ki, "ixx"), iyy = r_.Number(in, ki, "iyy"),
                   izz = r_.Number(in, ki, "izz"), ixy = r_.Number(in, ki, "ixy", 0.0),
                   ixz = r_.Number(in, ki, "ixz", 0.0), iyz = r_.Number(in, ki, "iyz", 0.0);
      b.inertia_com << ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz;
      bool bounded = true;
      for (const char* e : {"ixx", "iyy", "izz", "ixy", "ixz", "iyz"})
        bounded = Bound(in[e], Dot(ki, e), kMaxInertia, "kg m^2") && bounded;
      if (b.inertia_com.allFinite() && bounded) CheckInertia(b.inertia_com, in, ki);
    }
    YAML::Node col = r_.Child(n, k, "collision", false);
    if (col.IsDefined()) {
      if (!col.IsSequence())
        r_.Error(col, Dot(k, "collision"), "must be a list of convex pieces");
      else
        for (size_t p = 0; p < col.size(); ++p) Piece(col[p], Index(Dot(k, "collision"), p), b);
    }
    return b;
  }

  // False (and reported) if the scalar `node` holds a finite number whose
  // magnitude is over `limit` (a physical bound); true otherwise.
  bool Bound(const YAML::Node& node, const std::string& key, double limit, const char* unit) {
    double v = 0;
    if (!node.IsDefined() || !node.IsScalar() || !ParseNumber(node.Scalar(), &v) ||
        !std::isfinite(v) || std::abs(v) <= limit)
      return true;
    r_.Error(node, key, "must be at most " + Limit(limit) + " " + unit +
                            " in magnitude (a physical bound)");
    return false;
  }
  // The same for each entry of a list of 3 read into `v`.
  bool BoundVec3(const YAML::Node& node, const std::string& key, const Eigen::Vector3d& v,
                 double limit, const char* unit) {
    if (!node.IsDefined() || !node.IsSequence() || node.size() != 3 || !v.allFinite())
      return true;
    bool ok = true;
    for (int i = 0; i < 3; ++i) ok = Bound(node[i], Index(key, i), limit, unit) && ok;
    return ok;
  }

  void CheckInertia(const Eigen::Matrix3d& I, const YAML::Node& at, const std::string& key) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(I);
    const Eigen::Vector3d m = es.eigenvalues();  // ascending
    if (m[0] <= 0) {
      r_.Error(at, key, "must be positive definite (smallest principal moment " +
                            std::to_string(m[0]) + ")");
      return;
    }
    const double tol = 1e-9 * m[2];
    if (m[0] + m[1] < m[2] - tol)
      r_.Error(at, key, "principal moments " + std::to_string(m[0]) + ", " +
                            std::to_string(m[1]) + ", " + std::to_string(m[2]) +
                            " break the triangle inequality (I1 + I2 >= I3)");
  }

  void Piece(const YAML::Node& n, const std::string& k, BodyDescription& b) {
    if (!r_.CheckMap(n, k, {"box", "cylinder", "vertices", "mesh", "xyz", "rpy"})) return;
    const Eigen::Vector3d xyz = r_.Vec3(n, k, "xyz", Eigen::Vector3d::Zero());
    const Eigen::Vector3d rpy = r_.Vec3(n, k, "rpy", Eigen::Vector3d::Zero());
    if (!BoundVec3(n["xyz"], Dot(k, "xyz"), xyz, kMaxCoordinate, "m")) return;
    int kinds = 0;
    for (const char* kind : {"box", "cylinder", "vertices", "mesh"}) kinds += n[kind].IsDefined();
    if (kinds != 1) {
      r_.Error(n, k, "must have exactly one of box, cylinder, vertices, mesh");
      return;
    }
    const std::string what = k + " (body " + (b.name.empty() ? "?" : b.name) + ")";
    std::vector<Eigen::Vector3d> pts;
    PieceSource src;
    bool own_volume = false;  // the source's volume is the hull's
    try {
      if (n["box"].IsDefined()) {
        const std::string kb = Dot(k, "box");
        if (!r_.CheckMap(n["box"], kb, {"size"})) return;
        const Eigen::Vector3d size = r_.Vec3(n["box"], kb, "size");
        if (!AllFinite(size)) return;
        if ((size.array() <= 0).any()) {
          r_.Error(n["box"]["size"], Dot(kb, "size"), "every side must be > 0");
          return;
        }
        if (!BoundVec3(n["box"]["size"], Dot(kb, "size"), size, 2 * kMaxCoordinate, "m")) return;
        pts = BoxPoints(size);
        src.source = "box " + FormatNumber(size.x()) + " x " + FormatNumber(size.y()) + " x " + FormatNumber(size.z());
        src.source_volume = size.prod();
      } else if (n["cylinder"].IsDefined()) {
        const std::string kc = Dot(k, "cylinder");
        const YAML::Node c = n["cylinder"];
        if (!r_.CheckMap(c, kc, {"radius", "length", "sides"})) return;
        const double radius = r_.Number(c, kc, "radius"), length = r_.Number(c, kc, "length");
        const int sides = r_.Integer(c, kc, "sides", 16);
        bool ok = std::isfinite(radius) && std::isfinite(length);
        if (ok && radius <= 0) r_.Error(c["radius"], Dot(kc, "radius"), "must be > 0"), ok = false;
        if (ok && length <= 0) r_.Error(c["length"], Dot(kc, "length"), "must be > 0"), ok = false;
        if (ok) ok = Bound(c["radius"], Dot(kc, "radius"), kMaxCoordinate, "m");
        if (ok) ok = Bound(c["length"], Dot(kc, "length"), 2 * kMaxCoordinate, "m");
        if (sides < 3 || sides > 256) {
          r_.Error(c["sides"], Dot(kc, "sides"), "must be between 3 and 256");
          ok = false;
        }
        if (!ok) return;
        pts = CylinderPoints(radius, length, sides);
        src.source = "cylinder r " + FormatNumber(radius) + " l " + FormatNumber(length) + " (" +
                     std::to_string(sides) + "-sided prism)";
        src.source_volume = M_PI * radius * radius * length;
      } else if (n["vertices"].IsDefined()) {
        const YAML::Node v = n["vertices"];
        const std::string kv = Dot(k, "vertices");
        if (!v.IsSequence()) {
          r_.Error(v, kv, "must be a list of [x, y, z] points");
          return;
        }
        const size_t before = r_.errors().size();
        for (size_t i = 0; i < v.size(); ++i) pts.push_back(r_.AsVec3(v[i], Index(kv, i)));
        if (r_.errors().size() != before) return;
        src.source = "vertices";
        own_volume = true;
      } else {
        const std::string file = r_.String(n, k, "mesh");
        if (file.empty()) return;
        std::filesystem::path p(file);
        if (p.is_relative()) p = std::filesystem::path(r_.path()).parent_path() / p;
        const TriangleMesh mesh = ReadMesh(p.string());
        if (std::find(mesh_files_.begin(), mesh_files_.end(), p.string()) == mesh_files_.end())
          mesh_files_.push_back(p.string());
        pts = mesh.vertices;
        src.source = "mesh " + p.string();
        src.file = p.string();
        src.source_volume = CalcMeshVolume(mesh);
      }
      if (!AllFinite(xyz) || !AllFinite(rpy)) return;
      const Eigen::Matrix3d R = RotationFromRpy(rpy);
      for (auto& p : pts) p = R * p + xyz;
      b.collision.push_back(geometry::ConvexPiece::FromPoints(pts, what));
      if (own_volume) src.source_volume = b.collision.back().volume();
      b.collision_sources.push_back(src);
    } catch (const geometry::GeometryError& e) {
      r_.Error(n, k, e.what());
    } catch (const MeshError& e) {
      r_.Error(n, k, what + ": " + e.what());
    }
  }

  JointDescription Joint(const YAML::Node& n, size_t i) {
    JointDescription j;
    const std::string k = Index("joints", i);
    if (!n.IsMap()) {
      r_.Error(n, k, "must be a mapping of keys to values");
      return j;
    }
    const std::string type = r_.String(n, k, "type");
    if (type == "fixed") {
      j.type = JointType::kFixed;
      r_.CheckMap(n, k, {"name", "type", "parent", "child", "xyz", "rpy"});
    } else if (type == "revolute" || type == "prismatic") {
      j.type = type == "revolute" ? JointType::kRevolute : JointType::kPrismatic;
      r_.CheckMap(n, k, {"name", "type", "parent", "child", "xyz", "rpy", "axis", "lower",
                         "upper", "effort", "damping", "velocity", "stop_stiffness",
                         "stop_dissipation"});
    } else {
      if (!type.empty()) r_.Error(n["type"], Dot(k, "type"), "must be revolute, prismatic or fixed");
      return j;
    }
    j.name = r_.String(n, k, "name");
    j.parent = r_.String(n, k, "parent");
    j.child = r_.String(n, k, "child");
    j.xyz = r_.Vec3(n, k, "xyz", Eigen::Vector3d::Zero());
    BoundVec3(n["xyz"], Dot(k, "xyz"), j.xyz, kMaxCoordinate, "m");
    j.rpy = r_.Vec3(n, k, "rpy", Eigen::Vector3d::Zero());
    if (j.type == JointType::kFixed) return j;
    j.axis = r_.Vec3(n, k, "axis");
    if (j.axis.allFinite()) {
      if (j.axis.norm() < 1e-9)
        r_.Error(n["axis"], Dot(k, "axis"), "must not be the zero vector");
      else
        j.axis.normalize();
    }
    j.lower = r_.Number(n, k, "lower");
    j.upper = r_.Number(n, k, "upper");
    // Both checked (each reports its own key), then combined.
    const bool lower_bounded = Bound(n["lower"], Dot(k, "lower"), kMaxJointLimit, "m or rad");
    const bool upper_bounded = Bound(n["upper"], Dot(k, "upper"), kMaxJointLimit, "m or rad");
    const bool limits_bounded = lower_bounded && upper_bounded;
    if (limits_bounded && std::isfinite(j.lower) && std::isfinite(j.upper) && j.lower > j.upper)
      r_.Error(n["lower"], Dot(k, "lower"),
               "must not be above upper (" + YamlReader::Render(n["upper"]) + ")");
    j.effort = r_.Number(n, k, "effort");
    if (std::isfinite(j.effort) && j.effort <= 0)
      r_.Error(n["effort"], Dot(k, "effort"), "must be > 0");
    Bound(n["effort"], Dot(k, "effort"), kMaxEffort, "N or N m");
    j.damping = r_.Number(n, k, "damping", 0.0);
    if (std::isfinite(j.damping) && j.damping < 0)
      r_.Error(n["damping"], Dot(k, "damping"), "must be >= 0");
    Bound(n["damping"], Dot(k, "damping"), kMaxDamping, "N s/m or N m s/rad");
    j.velocity = r_.Number(n, k, "velocity", 0.0);
    if (std::isfinite(j.velocity) && j.velocity < 0)
      r_.Error(n["velocity"], Dot(k, "velocity"), "must be >= 0 (0: no limit given)");
    Bound(n["velocity"], Dot(k, "velocity"), kMaxVelocity, "m/s or rad/s");
    if (n["stop_stiffness"].IsDefined()) {
      j.stop_stiffness = r_.Number(n, k, "stop_stiffness");
      if (std::isfinite(*j.stop_stiffness) && !(*j.stop_stiffness > 0))
        r_.Error(n["stop_stiffness"], Dot(k, "stop_stiffness"), "must be > 0");
      Bound(n["stop_stiffness"], Dot(k, "stop_stiffness"), kMaxStopStiffness, "N/m or N m/rad");
    }
    if (n["stop_dissipation"].IsDefined()) {
      j.stop_dissipation = r_.Number(n, k, "stop_dissipation");
      if (std::isfinite(*j.stop_dissipation) && *j.stop_dissipation < 0)
        r_.Error(n["stop_dissipation"], Dot(k, "stop_dissipation"), "must be >= 0");
      Bound(n["stop_dissipation"], Dot(k, "stop_dissipation"), kMaxStopDissipation, "s/m or s/rad");
    }
    return j;
  }

  void CheckNames(const RobotDescription& d, const YAML::Node& bodies, const YAML::Node& joints) {
    std::set<std::string> seen;
    for (size_t i = 0; i < d.bodies.size(); ++i)
      if (!d.bodies[i].name.empty() && !seen.insert(d.bodies[i].name).second)
        r_.Error(bodies[i]["name"], Index("bodies", i) + ".name", "duplicate body name");
    seen.clear();
    for (size_t i = 0; i < d.joints.size(); ++i)
      if (!d.joints[i].name.empty() && !seen.insert(d.joints[i].name).second)
        r_.Error(joints[i]["name"], Index("joints", i) + ".name", "duplicate joint name");
  }

  void CheckTree(const RobotDescription& d, const YAML::Node& joints) {
    std::map<std::string, int> parent_joint;  // child body -> joint index
    for (size_t i = 0; i < d.joints.size(); ++i) {
      const auto& j = d.joints[i];
      const std::string k = Index("joints", i);
      if (!j.parent.empty() && d.FindBody(j.parent) < 0)
        r_.Error(joints[i]["parent"], Dot(k, "parent"), "names no body");
      if (!j.child.empty() && d.FindBody(j.child) < 0)
        r_.Error(joints[i]["child"], Dot(k, "child"), "names no body");
      if (!j.child.empty() && !parent_joint.emplace(j.child, static_cast<int>(i)).second)
        r_.Error(joints[i]["child"], Dot(k, "child"),
                 "body already has a parent joint (a body has at most one)");
      if (!j.child.empty() && j.child == j.parent)
        r_.Error(joints[i]["child"], Dot(k, "child"), "a joint cannot join a body to itself");
    }
    std::vector<std::string> roots;
    for (const auto& b : d.bodies)
      if (!b.name.empty() && !parent_joint.count(b.name)) roots.push_back(b.name);
    if (!d.bodies.empty() && roots.size() != 1) {
      std::string names;
      for (const std::string& n : roots) names += (names.empty() ? "" : ", ") + n;
      r_.ErrorAt(r_.root().Mark(), "joints",
                 std::to_string(roots.size()) + " root bodies" +
                     (names.empty() ? "" : " (" + names + ")"),
                 "the bodies must form one tree: exactly one body without a parent joint");
    }
    // A cycle: following parents from a body comes back to it.
    for (size_t i = 0; i < d.joints.size(); ++i) {
      std::string at = d.joints[i].parent;
      for (size_t steps = 0; steps <= d.joints.size() && !at.empty(); ++steps) {
        if (at == d.joints[i].child) {
          r_.Error(joints[i]["parent"], Index("joints", i) + ".parent",
                   "closes a cycle of joints (the bodies must form a tree)");
          break;
        }
        auto it = parent_joint.find(at);
        at = it == parent_joint.end() ? "" : d.joints[it->second].parent;
      }
    }
  }

  void CheckDisabled(const RobotDescription& d, const YAML::Node& off) {
    for (size_t i = 0; i < d.disabled_collisions.size(); ++i) {
      const size_t entry = disabled_entry_[i];  // its index in the file's list
      for (const char* side : {"a", "b"}) {
        const std::string name = side[0] == 'a' ? d.disabled_collisions[i].a
                                                : d.disabled_collisions[i].b;
        if (!name.empty() && d.FindBody(name) < 0)
          r_.Error(off[entry][side], Index("disable_collisions", entry) + "." + side,
                   "names no body");
      }
    }
  }

  YamlReader& r_;
  std::vector<std::string> mesh_files_;
  std::vector<size_t> disabled_entry_;  ///< per disabled pair: its entry in disable_collisions
};

}  // namespace

const char* ToString(JointType type) {
  switch (type) {
    case JointType::kRevolute: return "revolute";
    case JointType::kPrismatic: return "prismatic";
    case JointType::kFixed: return "fixed";
  }
  return "?";
}

int RobotDescription::FindBody(const std::string& n) const {
  for (size_t i = 0; i < bodies.size(); ++i)
    if (bodies[i].name == n) return static_cast<int>(i);
  return -1;
}

int RobotDescription::FindJoint(const std::string& n) const {
  for (size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == n) return static_cast<int>(i);
  return -1;
}

double RobotDescription::total_mass() const {
  double m = 0;
  for (const auto& b : bodies) m += b.mass;
  return m;
}

static RobotDescription ParseWith(YamlReader& reader) {
  reader.ThrowIfErrors();
  RobotDescription d = DescriptionParser(&reader).Parse();
  reader.ThrowIfErrors();
  return d;
}

std::vector<std::string> PhysicalBoundViolations(const RobotDescription& d) {
  std::vector<std::string> out;
  const auto check = [&](const std::string& what, const std::string& key, double v,
                         double limit, const char* unit) {
    if (!(std::abs(v) <= limit))
      out.push_back(what + ": " + key + " = " + FormatNumber(v) + "; must be at most " +
                    Limit(limit) + " " + unit + " in magnitude (a physical bound)");
  };
  const auto check3 = [&](const std::string& what, const std::string& key,
                          const Eigen::Vector3d& v, double limit, const char* unit) {
    for (int i = 0; i < 3; ++i) check(what, Index(key, i), v[i], limit, unit);
  };
  check3("robot", "gravity", d.gravity, kMaxGravity, "m/s^2");
  for (const BodyDescription& b : d.bodies) {
    const std::string what = "body '" + b.name + "'";
    if (!(b.mass <= kMaxMass))  // a mass <= 0 is each loader's own rule
      out.push_back(what + ": mass = " + FormatNumber(b.mass) + "; must be > 0 and at most " +
                    Limit(kMaxMass) + " kg");
    check3(what, "com", b.com, kMaxCoordinate, "m");
    for (int r = 0; r < 3; ++r)
      for (int c = r; c < 3; ++c)
        check(what, "inertia[" + std::to_string(r) + "][" + std::to_string(c) + "]",
              b.inertia_com(r, c), kMaxInertia, "kg m^2");
  }
  for (const JointDescription& j : d.joints) {
    const std::string what = "joint '" + j.name + "'";
    check3(what, "xyz", j.xyz, kMaxCoordinate, "m");
    if (j.type == JointType::kFixed) continue;
    check(what, "lower", j.lower, kMaxJointLimit, "m or rad");
    check(what, "upper", j.upper, kMaxJointLimit, "m or rad");
    check(what, "effort", j.effort, kMaxEffort, "N or N m");
    check(what, "damping", j.damping, kMaxDamping, "N s/m or N m s/rad");
    check(what, "velocity", j.velocity, kMaxVelocity, "m/s or rad/s");
  }
  return out;
}

RobotDescription LoadRobotDescription(const std::string& path) {
  YamlReader reader(path);
  return ParseWith(reader);
}

RobotDescription ParseRobotDescription(const std::string& path, const std::string& text) {
  YamlReader reader(path, text);
  return ParseWith(reader);
}

std::string BuiltinRobotPath() { return std::string(APVERIFY_DATA_DIR) + "/m545.yaml"; }

}  // namespace apverify::model
