#include "model/robot_source.h"

#include <algorithm>
#include <filesystem>
#include <set>

#include "model/joint_options.h"
#include "model/srdf.h"
#include "model/urdf_import.h"
#include "model/yaml_reader.h"

namespace apverify::model {
namespace {

// The options of a RobotSource on a description read from the YAML format:
// SRDF link names are its body names.
void ApplyOptions(const RobotSource& source, RobotDescription* d) {
  std::vector<std::string> errors, notes;
  internal::Srdf srdf;
  const bool has_srdf = !source.srdf.empty();
  if (has_srdf) srdf = internal::ReadSrdf(source.srdf, &errors);
  std::vector<internal::JointExtra> extra(d->joints.size());
  for (const auto& p : srdf.passive_joints) {
    const int j = d->FindJoint(p.name);
    if (j < 0)
      errors.push_back(srdf.path + ":" + std::to_string(p.line) + ": passive_joint '" + p.name +
                       "' names no joint of " + source.path);
    else
      extra[j].passive = true;
  }
  const auto freeze =
      internal::CollectFreezeValues(source, has_srdf ? &srdf : nullptr, &errors, &notes);
  internal::ApplyJointOptions(source, freeze, source.path, extra, &d->joints, &errors, &notes);
  std::set<std::pair<std::string, std::string>> seen;
  for (const auto& off : d->disabled_collisions)
    seen.insert({std::min(off.a, off.b), std::max(off.a, off.b)});
  for (const auto& p : srdf.disabled) {
    bool ok = true;
    for (const std::string& link : {p.link1, p.link2})
      if (d->FindBody(link) < 0) {
        errors.push_back(srdf.path + ":" + std::to_string(p.line) + ": disable_collisions link '" +
                         link + "' names no body of " + source.path);
        ok = false;
      }
    if (!ok || p.link1 == p.link2) continue;
    if (seen.insert({std::min(p.link1, p.link2), std::max(p.link1, p.link2)}).second)
      d->disabled_collisions.push_back({p.link1, p.link2, p.reason});
  }
  if (!errors.empty()) throw InputError(errors);
  d->notes.insert(d->notes.end(), notes.begin(), notes.end());
  if (has_srdf) d->input_files.insert(d->input_files.begin() + 1, source.srdf);
}

}  // namespace

RobotDescription LoadRobot(const RobotSource& source) {
  std::string ext = std::filesystem::path(source.path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".urdf") return internal::ImportUrdf(source);
  if (ext == ".yaml" || ext == ".yml" || ext.empty()) {  // no extension: the project's format
    RobotDescription d = LoadRobotDescription(source.path);
    ApplyOptions(source, &d);
    return d;
  }
  if (ext == ".xacro")
    throw InputError({source.path + ": a xacro file; expand it to a URDF first (xacro " +
                      source.path + " > robot.urdf)"});
  throw InputError({source.path + ": extension '" + ext +
                    "' is not a robot format read here; expected .yaml or .yml (the project's "
                    "format) or .urdf"});
}

}  // namespace apverify::model
