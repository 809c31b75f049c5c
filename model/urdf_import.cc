// URDF import: urdfdom reads the file (tinyxml2 first, for XML errors with a
// line and for the document order of links and joints), then the links and
// joints become the project's bodies and joints (robot_source.h says how).
#include "model/urdf_import.h"
#include "model/number_format.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>

#include <Eigen/Eigenvalues>
#include <console_bridge/console.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include "model/bounded_file.h"
#include "model/joint_options.h"
#include "model/mass_properties.h"
#include "model/pose_util.h"
#include "model/srdf.h"
#include "model/urdf_collision.h"
#include "model/urdf_inertial.h"
#include "model/urdf_xml_check.h"
#include "model/yaml_reader.h"  // InputError

namespace apverify::model::internal {
namespace {

std::string Num(double x) { return FormatNumber(x); }

// urdfdom reports its errors through console_bridge's process-wide handler:
// collect them for the message (and keep them off stderr).
class ConsoleCapture : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) messages.push_back(text);
  }
  std::vector<std::string> messages;
};

urdf::ModelInterfaceSharedPtr ParseWithUrdfdom(const std::string& text,
                                               std::vector<std::string>* messages) {
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  ConsoleCapture capture;
  console_bridge::useOutputHandler(&capture);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(text);
  } catch (const std::exception& e) {
    capture.messages.push_back(e.what());
  }
  console_bridge::restorePreviousOutputHandler();
  *messages = capture.messages;
  return model;
}

Eigen::Isometry3d ToIsometry(const urdf::Pose& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  X.translation() << p.position.x, p.position.y, p.position.z;
  return X;
}

bool IsIdentity(const Eigen::Isometry3d& X) {
  return X.matrix() == Eigen::Matrix4d::Identity();
}

struct LinkInfo {
  std::string name;
  urdf::LinkConstSharedPtr link;
  bool massive{false};  // has an inertial with mass > 0
  double mass{0};
  Eigen::Vector3d com{Eigen::Vector3d::Zero()};          // link frame
  Eigen::Matrix3d inertia{Eigen::Matrix3d::Zero()};      // about com, link axes
  int parent_joint{-1};
  std::vector<int> child_joints;  // document order
  int body{-1};
  Eigen::Isometry3d X_BL{Eigen::Isometry3d::Identity()};  // link frame in its body
};

struct BodyBuild {
  std::vector<int> links;  // links[0] is the top link, whose frame is the body's
  int joint{-1};           // the joint that carries it (-1: the root)
};

class UrdfImporter {
 public:
  explicit UrdfImporter(const RobotSource& source) : source_(source), file_(source.path) {}

  RobotDescription Import() {
    Parse();
    Throw();
    if (!source_.srdf.empty()) {
      srdf_ = ReadSrdf(source_.srdf, &log_.errors);
      has_srdf_ = true;
    }
    ReadJoints();
    const auto freeze = CollectFreezeValues(source_, has_srdf_ ? &srdf_ : nullptr, &log_.errors,
                                            &log_.notes);
    ApplyJointOptions(source_, freeze, file_, extra_, &joints_, &log_.errors, &log_.notes);
    ReadLinks();
    Fold();
    bool orphan = false;  // a link without a body cannot be assembled
    for (const LinkInfo& l : links_)
      if (l.body < 0) {
        log_.errors.push_back(At("link", l.name) + "is not connected to the root link '" +
                              links_[root_].name + "' by the joints urdfdom read");
        orphan = true;
      }
    if (orphan) Throw();
    RobotDescription d = Assemble();
    if (has_srdf_) MapSrdf(&d);
    for (const std::string& m : PhysicalBoundViolations(d)) log_.errors.push_back(file_ + ": " + m);
    Throw();
    return d;
  }

 private:
  void Throw() const {
    if (!log_.errors.empty()) throw InputError(log_.errors);
  }
  std::string At(const char* kind, const std::string& name) const {
    auto it = xml_.line.find(std::string(kind) + ":" + name);
    return file_ + (it == xml_.line.end() ? "" : ":" + std::to_string(it->second)) + ": " + kind +
           " '" + name + "': ";
  }

  void Parse() {
    std::string text;
    try {
      text = ReadBoundedFile(file_);
    } catch (const FileError& e) {
      log_.errors.push_back("URDF " + std::string(e.what()));
      return;
    }
    tinyxml2::XMLDocument doc;
    if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) {
      log_.errors.push_back(file_ + ":" + std::to_string(doc.ErrorLineNum()) +
                            ": not XML: " + doc.ErrorStr());
      return;
    }
    const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
    if (!robot) {
      log_.errors.push_back(file_ + ": no <robot> element; not a URDF");
      return;
    }
    if (!CheckUrdfXml(*robot, file_, &xml_, &log_.errors)) return;
    std::vector<std::string> messages;
    model_ = ParseWithUrdfdom(text, &messages);
    if (!model_) {
      std::string why;
      for (const auto& m : messages) why += (why.empty() ? "" : "; ") + m;
      log_.errors.push_back(file_ + ": not a valid URDF (urdfdom: " +
                            (why.empty() ? "no reason given" : why) + ")");
    }
  }

  void ReadJoints() {
    std::set<std::string> passive;
    for (const SrdfPassiveJoint& p : srdf_.passive_joints) {
      if (!model_->getJoint(p.name))
        log_.errors.push_back(srdf_.path + ":" + std::to_string(p.line) + ": passive_joint '" +
                              p.name + "' names no joint of " + file_);
      passive.insert(p.name);
    }
    for (const std::string& name : xml_.joint_order) {
      const urdf::JointConstSharedPtr uj = model_->getJoint(name);
      const std::string at = At("joint", name);
      if (!uj) {
        // Read differently by tinyxml2 and urdfdom (an unescaped '&'): refused.
        log_.errors.push_back(at + "urdfdom reads this joint under another name; write the name "
                              "attribute with XML escapes (&amp; &lt; &gt; &quot; &apos;)");
        continue;
      }
      JointDescription j;
      JointExtra x;
      j.name = name;
      j.parent = uj->parent_link_name;
      j.child = uj->child_link_name;
      const Eigen::Isometry3d X = ToIsometry(uj->parent_to_joint_origin_transform);
      j.xyz = X.translation();
      j.rpy = RpyFromRotation(X.linear());
      switch (uj->type) {
        case urdf::Joint::REVOLUTE: j.type = JointType::kRevolute; break;
        case urdf::Joint::CONTINUOUS: j.type = JointType::kRevolute, x.continuous = true; break;
        case urdf::Joint::PRISMATIC: j.type = JointType::kPrismatic; break;
        case urdf::Joint::FIXED: j.type = JointType::kFixed; break;
        default:
          log_.errors.push_back(at + "type = " +
                                (uj->type == urdf::Joint::FLOATING ? std::string("floating")
                                 : uj->type == urdf::Joint::PLANAR ? std::string("planar")
                                                                   : std::string("unknown")) +
                                "; the model is a fixed-base robot with revolute, continuous, "
                                "prismatic and fixed joints only");
          j.type = JointType::kFixed;
      }
      if (j.type != JointType::kFixed) ReadMotion(*uj, at, &j);
      if (uj->mimic) x.mimics = uj->mimic->joint_name;
      x.passive = passive.count(name) > 0;
      joints_.push_back(j);
      extra_.push_back(x);
    }
  }

  void ReadMotion(const urdf::Joint& uj, const std::string& at, JointDescription* j) {
    const Eigen::Vector3d axis(uj.axis.x, uj.axis.y, uj.axis.z);
    if (!axis.allFinite() || axis.norm() < 1e-12)
      log_.errors.push_back(at + "axis = " + FormatVector(axis) + "; must be a non-zero vector");
    else
      j->axis = axis.normalized();
    if (uj.limits) {
      j->lower = uj.limits->lower;
      j->upper = uj.limits->upper;
      j->effort = uj.limits->effort;
      j->velocity = uj.limits->velocity;
      const bool continuous = uj.type == urdf::Joint::CONTINUOUS;
      if (!continuous && !(std::isfinite(j->lower) && std::isfinite(j->upper) && j->lower <= j->upper))
        log_.errors.push_back(at + "limit lower = " + Num(j->lower) + ", upper = " +
                              Num(j->upper) + "; must be finite with lower <= upper");
      if (!std::isfinite(j->effort) || j->effort < 0)
        log_.errors.push_back(at + "limit effort = " + Num(j->effort) + "; must be >= 0");
      if (!std::isfinite(j->velocity) || j->velocity < 0)
        log_.errors.push_back(at + "limit velocity = " + Num(j->velocity) + "; must be >= 0");
    }
    if (uj.dynamics) {
      j->damping = uj.dynamics->damping;
      if (!std::isfinite(j->damping) || j->damping < 0)
        log_.errors.push_back(at + "dynamics damping = " + Num(j->damping) + "; must be >= 0");
      if (uj.dynamics->friction != 0)
        log_.notes.push_back("joint '" + j->name + "': dynamics friction " +
                             Num(uj.dynamics->friction) + " ignored (the model has no friction)");
    }
  }

  void ReadLinks() {
    std::map<std::string, int> index;
    for (const std::string& name : xml_.link_order) {
      const urdf::LinkConstSharedPtr ul = model_->getLink(name);
      if (!ul || index.count(name)) continue;
      LinkInfo l;
      l.name = name;
      l.link = ul;
      if (ul->inertial) ReadInertial(*ul->inertial, &l);
      index[name] = static_cast<int>(links_.size());
      links_.push_back(l);
    }
    // urdfdom's links and the document's must agree (a name urdfdom reads
    // differently from tinyxml2 is refused, never looked up blindly).
    const auto link_index = [&](const std::string& name) {
      const auto it = index.find(name);
      if (it != index.end()) return it->second;
      log_.errors.push_back(file_ + ": link '" + name + "', as urdfdom read it, is no <link> "
                            "of the file as tinyxml2 reads it; check the link's name attribute");
      Throw();
      return -1;
    };
    for (size_t j = 0; j < joints_.size(); ++j) {
      const int parent = link_index(joints_[j].parent), child = link_index(joints_[j].child);
      links_[parent].child_joints.push_back(static_cast<int>(j));
      links_[child].parent_joint = static_cast<int>(j);
      parent_link_.push_back(parent);
      child_link_.push_back(child);
    }
    root_ = link_index(model_->getRoot()->name);
    if (model_->joints_.size() != joints_.size())
      log_.errors.push_back(file_ + ": urdfdom read " + std::to_string(model_->joints_.size()) +
                            " joints, the file as tinyxml2 reads it has " +
                            std::to_string(joints_.size()) + "; check the joints' names");
  }

  void ReadInertial(const urdf::Inertial& in, LinkInfo* l) {
    Eigen::Matrix3d I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    l->massive = LinkInertia(in.mass, I, ToIsometry(in.origin), At("link", l->name),
                             &log_.errors, &l->mass, &l->com, &l->inertia);
  }

  // Which body carries each link: see robot_source.h for the rule.
  void Fold() {
    const bool root_massless = !links_[root_].massive;
    links_[root_].body = 0;
    bodies_.push_back({{root_}, -1});
    std::deque<int> todo{root_};
    while (!todo.empty()) {
      const int p = todo.front();
      todo.pop_front();
      for (const int j : links_[p].child_joints) {
        const JointDescription& jd = joints_[j];
        LinkInfo& c = links_[child_link_[j]];
        const bool fixed = jd.type == JointType::kFixed;
        if (fixed && (!c.massive || (root_massless && links_[p].body == 0))) {
          c.body = links_[p].body;
          c.X_BL = links_[p].X_BL * PoseFromXyzRpy(jd.xyz, jd.rpy);
          bodies_[c.body].links.push_back(child_link_[j]);
        } else {
          if (!fixed && !c.massive)
            log_.errors.push_back(At("link", c.name) + "moves (joint '" + jd.name +
                                  "') but has no inertial with mass > 0; a moving link needs "
                                  "a mass and an inertia");
          c.body = static_cast<int>(bodies_.size());
          bodies_.push_back({{child_link_[j]}, j});
        }
        todo.push_back(child_link_[j]);
      }
    }
  }

  RobotDescription Assemble() {
    RobotDescription d;
    d.name = model_->getName();
    d.source = file_;
    log_.input_files.push_back(file_);
    if (has_srdf_) log_.input_files.push_back(srdf_.path);
    // Bodies in the document order of their top links, joints in theirs.
    std::vector<int> order(bodies_.size());
    for (size_t b = 0; b < order.size(); ++b) order[b] = static_cast<int>(b);
    std::sort(order.begin() + 1, order.end(),  // the root's body first
              [&](int a, int b) { return bodies_[a].links[0] < bodies_[b].links[0]; });
    std::vector<std::string> body_name(bodies_.size());
    for (size_t b = 0; b < bodies_.size(); ++b) body_name[b] = links_[bodies_[b].links[0]].name;
    NameRootBody(&body_name);
    const MeshLookup lookup{std::filesystem::path(file_).parent_path().string(),
                            PackageSearchPath(source_.package_paths,
                                              source_.use_ros_package_path)};
    for (const int b : order) {
      BodyDescription body = MassOf(bodies_[b]);
      body.name = body_name[b];
      for (const int l : bodies_[b].links) {
        if (links_[l].name != body.name) body.folded_links.push_back(links_[l].name);
        const auto& elements = links_[l].link->collision_array;
        for (size_t k = 0; k < elements.size(); ++k)
          AddElement(*elements[k], links_[l], k, lookup, &body);
      }
      d.bodies.push_back(std::move(body));
    }
    if (d.bodies[0].mass <= 0)
      log_.errors.push_back(At("link", links_[root_].name) +
                            "the fixed base has no mass: no link welded to the root has an "
                            "<inertial> with mass > 0; give one an inertial (the fixed base's "
                            "mass does not enter the dynamics, but every body needs one)");
    for (size_t j = 0; j < joints_.size(); ++j) {
      const LinkInfo& c = links_[child_link_[j]];
      if (bodies_[c.body].joint != static_cast<int>(j)) {
        // The link that named a massless root's body: the root is what folded.
        const LinkInfo& folded = c.name == body_name[c.body] ? links_[root_] : c;
        log_.notes.push_back("link '" + folded.name + "'" + (folded.massive ? "" : " (no mass)") +
                             " folded into body '" + body_name[c.body] + "' (fixed joint '" +
                             joints_[j].name + "')");
        continue;
      }
      JointDescription jd = joints_[j];
      const LinkInfo& p = links_[parent_link_[j]];
      jd.parent = body_name[p.body];
      jd.child = body_name[c.body];
      if (!IsIdentity(p.X_BL)) {
        const Eigen::Isometry3d X = p.X_BL * PoseFromXyzRpy(jd.xyz, jd.rpy);
        jd.xyz = X.translation();
        jd.rpy = RpyFromRotation(X.linear());
      }
      d.joints.push_back(jd);
    }
    bool cylinder = false, sphere = false;
    for (const LinkInfo& l : links_)
      for (const auto& e : l.link->collision_array) {
        cylinder |= e->geometry && e->geometry->type == urdf::Geometry::CYLINDER;
        sphere |= e->geometry && e->geometry->type == urdf::Geometry::SPHERE;
      }
    if (cylinder)
      log_.notes.push_back("cylinders count as the 16-sided prisms around them");
    if (sphere)
      log_.notes.push_back("spheres count as the 42-vertex polyhedra around them");
    return d;
  }

  // A massless root's body is named after the only link with mass welded to
  // it when that link's frame is the root's (e.g. world -> base_link).
  void NameRootBody(std::vector<std::string>* names) {
    if (links_[root_].massive) return;
    int massive = -1, count = 0;
    for (const int l : bodies_[0].links)
      if (links_[l].massive) massive = l, ++count;
    if (count == 1 && IsIdentity(links_[massive].X_BL)) {
      (*names)[0] = links_[massive].name;
      log_.notes.push_back("the root link '" + links_[root_].name + "' has no mass: the fixed "
                           "base is body '" + links_[massive].name + "' (same frame)");
    }
  }

  BodyDescription MassOf(const BodyBuild& b) const {
    std::vector<PlacedMass> parts;
    for (const int l : b.links)
      if (links_[l].massive)
        parts.push_back({links_[l].mass, links_[l].com, links_[l].inertia, links_[l].X_BL});
    const PlacedMass m = CombineMasses(parts);
    BodyDescription body;
    body.mass = m.mass;
    body.com = m.com;
    body.inertia_com = m.inertia_com;
    return body;
  }

  void AddElement(const urdf::Collision& e, const LinkInfo& l, size_t k, const MeshLookup& lookup,
                  BodyDescription* body) {
    const std::string what = At("link", l.name) + "collision[" + std::to_string(k) + "]";
    if (!e.geometry) {
      log_.errors.push_back(what + ": has no geometry");
      return;
    }
    ShapeSpec s;
    const urdf::Geometry& g = *e.geometry;
    switch (g.type) {
      case urdf::Geometry::BOX: {
        const auto& dim = static_cast<const urdf::Box&>(g).dim;
        s.kind = ShapeSpec::Kind::kBox;
        s.size << dim.x, dim.y, dim.z;
        break;
      }
      case urdf::Geometry::CYLINDER:
        s.kind = ShapeSpec::Kind::kCylinder;
        s.radius = static_cast<const urdf::Cylinder&>(g).radius;
        s.length = static_cast<const urdf::Cylinder&>(g).length;
        break;
      case urdf::Geometry::SPHERE:
        s.kind = ShapeSpec::Kind::kSphere;
        s.radius = static_cast<const urdf::Sphere&>(g).radius;
        break;
      case urdf::Geometry::MESH: {
        const auto& mesh = static_cast<const urdf::Mesh&>(g);
        s.kind = ShapeSpec::Kind::kMesh;
        s.filename = mesh.filename;
        s.scale << mesh.scale.x, mesh.scale.y, mesh.scale.z;
        break;
      }
    }
    AddCollisionPiece(s, l.X_BL * ToIsometry(e.origin), what, lookup, body,
                      &log_);
  }

  void MapSrdf(RobotDescription* d) {
    std::map<std::string, std::string> body_of;
    for (const BodyDescription& b : d->bodies) {
      body_of[b.name] = b.name;
      for (const auto& l : b.folded_links) body_of[l] = b.name;
    }
    std::set<std::pair<std::string, std::string>> seen;
    for (const SrdfPair& p : srdf_.disabled) {
      std::string a, b;
      for (const auto& [link, out] : {std::pair{p.link1, &a}, std::pair{p.link2, &b}}) {
        auto it = body_of.find(link);
        if (it == body_of.end())
          log_.errors.push_back(srdf_.path + ":" + std::to_string(p.line) +
                                ": disable_collisions link '" + link + "' names no link of " +
                                file_);
        else
          *out = it->second;
      }
      if (a.empty() || b.empty() || a == b) continue;  // one body: no pair at all
      if (!seen.insert({std::min(a, b), std::max(a, b)}).second) continue;
      d->disabled_collisions.push_back({a, b, p.reason});
    }
  }

  const RobotSource& source_;
  const std::string file_;
  ImportLog log_;
  urdf::ModelInterfaceSharedPtr model_;
  Srdf srdf_;
  bool has_srdf_{false};
  UrdfXmlIndex xml_;  // the document's links and joints, in order, with their lines
  std::vector<JointDescription> joints_;
  std::vector<JointExtra> extra_;
  std::vector<LinkInfo> links_;
  std::vector<int> parent_link_, child_link_;  // per joint: indices into links_
  std::vector<BodyBuild> bodies_;
  int root_{0};

 public:
  // The notes and files read, once Import() returned.
  const ImportLog& log() const { return log_; }
};

}  // namespace

RobotDescription ImportUrdf(const RobotSource& source) {
  UrdfImporter importer(source);
  RobotDescription d = importer.Import();
  d.notes = importer.log().notes;
  d.input_files = importer.log().input_files;
  return d;
}

}  // namespace apverify::model::internal
