#include "model/robot_block.h"

#include <cmath>
#include <filesystem>
#include <map>
#include <system_error>
#include <vector>

#include "model/package_path.h"

namespace apverify::model {
namespace {

namespace fs = std::filesystem;

std::string Canonical(const std::string& path) {
  if (path.empty()) return path;
  std::error_code ec;
  const fs::path c = fs::weakly_canonical(path, ec);
  return ec ? path : c.string();
}

class BlockReader {
 public:
  BlockReader(YamlReader& r, const std::string& base_dir) : r_(r), base_(base_dir) {}

  bool Read(const YAML::Node& parent, RobotSource* s) {
    const YAML::Node n = parent["robot"];
    if (!n.IsDefined() || (n.IsScalar() && n.Scalar() == "builtin")) {
      s->path = BuiltinRobotPath();
      return true;
    }
    if (n.IsScalar()) {
      s->path = File(n, "robot");
      return !s->path.empty();
    }
    if (!n.IsMap()) {
      r_.Error(n, "robot",
               "must be builtin, a robot file (.yaml or .urdf) or a map with urdf or file");
      return false;
    }
    if (!r_.CheckMap(n, "robot", {"urdf", "file", "srdf", "package_path", "freeze",
                                  "group_state", "effort", "velocity", "position_limits"}))
      return false;
    const size_t errors = r_.errors().size();
    PackagePath(n, s);  // first: urdf and srdf may be package:// references
    const YAML::Node urdf = n["urdf"], file = n["file"];
    if (urdf.IsDefined() == file.IsDefined()) {
      r_.ErrorAt(n.Mark(), "robot", YamlReader::Render(n),
                 "needs exactly one of urdf: (a URDF) and file: (a robot file, .yaml or .urdf)");
    } else if (urdf.IsDefined()) {
      s->path = File(urdf, "robot.urdf");
      if (!s->path.empty() && fs::path(s->path).extension() != ".urdf")
        r_.Error(urdf, "robot.urdf", "must name a .urdf file (use file: for the YAML format)");
    } else {
      s->path = File(file, "robot.file");
    }
    if (n["srdf"].IsDefined()) s->srdf = File(n["srdf"], "robot.srdf");
    if (n["group_state"].IsDefined()) s->group_state = r_.String(n, "robot", "group_state");
    Values(n, "freeze", false, &s->frozen_joints);
    Values(n, "effort", true, &s->effort_overrides);
    Values(n, "velocity", true, &s->velocity_overrides);
    Limits(n, s);
    return r_.errors().size() == errors;
  }

 private:
  // A file reference resolved; "" when reported. Whether it can be read is
  // the loader's to say (it names a missing file, a FIFO, a device).
  std::string File(const YAML::Node& n, const std::string& key) {
    if (!n.IsScalar() || n.Scalar().empty()) {
      r_.Error(n, key, "must be a file name");
      return "";
    }
    try {
      return ResolveFileReference(n.Scalar(), base_, PackageSearchPath(package_paths_, true));
    } catch (const PackageError& e) {
      r_.Error(n, key, e.what());
      return "";
    }
  }

  void PackagePath(const YAML::Node& n, RobotSource* s) {
    const YAML::Node p = n["package_path"];
    if (!p.IsDefined()) return;
    std::vector<YAML::Node> dirs;
    if (p.IsScalar()) {
      dirs.push_back(p);
    } else if (p.IsSequence()) {
      for (const auto& d : p) dirs.push_back(d);
    } else {
      r_.Error(p, "robot.package_path", "must be a folder or a list of folders");
      return;
    }
    for (size_t i = 0; i < dirs.size(); ++i) {
      const std::string key = p.IsScalar() ? "robot.package_path" : Index("robot.package_path", i);
      if (!dirs[i].IsScalar() || dirs[i].Scalar().empty()) {
        r_.Error(dirs[i], key, "must be a folder");
        continue;
      }
      fs::path d(dirs[i].Scalar());
      if (d.is_relative()) d = fs::path(base_) / d;
      std::error_code ec;
      if (!fs::is_directory(d, ec)) {
        r_.Error(dirs[i], key, "no such folder: " + d.string());
        continue;
      }
      s->package_paths.push_back(d.string());
    }
    package_paths_ = s->package_paths;
  }

  // {JOINT: number} (> 0 when `positive`).
  void Values(const YAML::Node& n, const char* name, bool positive,
              std::map<std::string, double>* out) {
    const YAML::Node m = n[name];
    if (!m.IsDefined()) return;
    const std::string key = Dot("robot", name);
    if (!m.IsMap()) {
      r_.Error(m, key, "must be a map of joint names to numbers");
      return;
    }
    for (const auto& kv : m) {
      const std::string joint = kv.first.as<std::string>();
      const double v = r_.AsNumber(kv.second, Dot(key, joint));
      if (std::isnan(v)) continue;  // reported
      if (positive && !(v > 0)) {
        r_.Error(kv.second, Dot(key, joint), "must be > 0");
        continue;
      }
      (*out)[joint] = v;
    }
  }

  void Limits(const YAML::Node& n, RobotSource* s) {
    const YAML::Node m = n["position_limits"];
    if (!m.IsDefined()) return;
    if (!m.IsMap()) {
      r_.Error(m, "robot.position_limits", "must be a map of joint names to [lower, upper]");
      return;
    }
    for (const auto& kv : m) {
      const std::string joint = kv.first.as<std::string>();
      const std::string key = Dot("robot.position_limits", joint);
      if (!kv.second.IsSequence() || kv.second.size() != 2) {
        r_.Error(kv.second, key, "must be [lower, upper]");
        continue;
      }
      const double lo = r_.AsNumber(kv.second[0], Index(key, 0));
      const double hi = r_.AsNumber(kv.second[1], Index(key, 1));
      if (std::isnan(lo) || std::isnan(hi)) continue;
      if (!(lo < hi)) {
        r_.Error(kv.second, key, "lower must be < upper");
        continue;
      }
      s->position_limit_overrides[joint] = {lo, hi};
    }
  }

  YamlReader& r_;
  std::string base_;
  std::vector<std::string> package_paths_;
};

}  // namespace

bool ReadRobotBlock(YamlReader& r, const YAML::Node& parent, RobotSource* out) {
  *out = RobotSource{};
  return BlockReader(r, fs::path(r.path()).parent_path().string()).Read(parent, out);
}

std::string DescribeRobotSource(const RobotSource& s) {
  std::string t = s.path;
  if (!s.srdf.empty()) t += " + " + s.srdf;
  const size_t choices = s.frozen_joints.size() + s.effort_overrides.size() +
                         s.velocity_overrides.size() + s.position_limit_overrides.size() +
                         (s.group_state.empty() ? 0 : 1);
  if (choices > 0) t += " (with " + std::to_string(choices) + " override(s))";
  return t;
}

bool SameRobotSource(const RobotSource& a, const RobotSource& b) {
  return Canonical(a.path) == Canonical(b.path) && Canonical(a.srdf) == Canonical(b.srdf) &&
         a.frozen_joints == b.frozen_joints && a.group_state == b.group_state &&
         a.effort_overrides == b.effort_overrides &&
         a.velocity_overrides == b.velocity_overrides &&
         a.position_limit_overrides == b.position_limit_overrides;
}

YAML::Node AbsoluteRobotBlock(const YAML::Node& node, const std::string& base_dir) {
  auto absolute = [&](const std::string& t) {
    if (t.empty() || t == "builtin" || t.find("://") != std::string::npos) return t;
    fs::path p(t);
    if (p.is_relative()) p = fs::absolute(fs::path(base_dir) / p).lexically_normal();
    return p.string();
  };
  YAML::Node out = YAML::Clone(node);
  if (out.IsScalar()) return YAML::Node(absolute(out.Scalar()));
  if (!out.IsMap()) return out;
  for (const char* k : {"urdf", "file", "srdf"})
    if (out[k].IsDefined() && out[k].IsScalar()) out[k] = absolute(out[k].Scalar());
  YAML::Node p = out["package_path"];
  if (p.IsDefined() && p.IsScalar()) out["package_path"] = absolute(p.Scalar());
  if (p.IsDefined() && p.IsSequence())
    for (size_t i = 0; i < p.size(); ++i)
      if (p[i].IsScalar()) p[i] = absolute(p[i].Scalar());
  return out;
}

}  // namespace apverify::model
