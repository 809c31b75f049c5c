#include "model/joint_options.h"
#include "model/number_format.h"

#include <cmath>

#include "model/pose_util.h"

namespace apverify::model::internal {
namespace {

std::string Num(double x) { return FormatNumber(x); }

int FindJoint(const std::vector<JointDescription>& joints, const std::string& name) {
  for (size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == name) return static_cast<int>(i);
  return -1;
}

// The joint an option names, or -1 after reporting that it names none (or a
// fixed joint, which has nothing to freeze or override).
int OptionJoint(const std::vector<JointDescription>& joints, const std::string& file,
                const std::string& option, const std::string& name,
                std::vector<std::string>* errors) {
  const int j = FindJoint(joints, name);
  if (j < 0) {
    errors->push_back(file + ": " + option + " names joint '" + name +
                      "'; the robot has no joint of that name");
  } else if (joints[j].type == JointType::kFixed) {
    errors->push_back(file + ": " + option + " names joint '" + name +
                      "', which is fixed; only revolute, continuous and prismatic joints can "
                      "be frozen or given limits");
    return -1;
  }
  return j;
}

void Freeze(double q, JointDescription* j) {
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
  if (j->type == JointType::kRevolute)
    motion.linear() = Eigen::AngleAxisd(q, j->axis).toRotationMatrix();
  else
    motion.translation() = q * j->axis;
  const Eigen::Isometry3d X = PoseFromXyzRpy(j->xyz, j->rpy) * motion;
  JointDescription fixed;
  fixed.name = j->name;
  fixed.type = JointType::kFixed;
  fixed.parent = j->parent;
  fixed.child = j->child;
  fixed.xyz = X.translation();
  fixed.rpy = RpyFromRotation(X.linear());
  *j = fixed;
}

}  // namespace

std::map<std::string, FreezeValue> CollectFreezeValues(const RobotSource& source,
                                                       const Srdf* srdf,
                                                       std::vector<std::string>* errors,
                                                       std::vector<std::string>* notes) {
  std::map<std::string, FreezeValue> out;
  for (const auto& [name, value] : source.frozen_joints) out[name] = {value, "frozen_joints"};
  if (source.group_state.empty()) return out;
  if (!srdf) {
    errors->push_back(source.path + ": group_state '" + source.group_state +
                      "' is asked for, but no SRDF is given to take it from");
    return out;
  }
  std::string names;
  for (const SrdfGroupState& g : srdf->group_states) {
    names += (names.empty() ? "'" : ", '") + g.name + "'";
    if (g.name != source.group_state) continue;
    const std::string origin = "group_state '" + g.name + "' (" + srdf->path + ":" +
                               std::to_string(g.line) + ")";
    for (const auto& [joint, value] : g.values) {
      auto it = out.find(joint);
      if (it == out.end())
        out[joint] = {value, origin};
      else
        notes->push_back("joint '" + joint + "': frozen_joints' value " + Num(it->second.value) +
                         " used instead of " + origin + "'s " + Num(value));
    }
    return out;
  }
  errors->push_back(srdf->path + ": group_state '" + source.group_state +
                    "' is not in the SRDF (it has " + (names.empty() ? "none" : names) + ")");
  return out;
}

void ApplyJointOptions(const RobotSource& source, const std::map<std::string, FreezeValue>& freeze,
                       const std::string& file, const std::vector<JointExtra>& extra,
                       std::vector<JointDescription>* joints, std::vector<std::string>* errors,
                       std::vector<std::string>* notes) {
  std::vector<JointDescription>& js = *joints;
  for (const auto& [name, range] : source.position_limit_overrides) {
    const int j = OptionJoint(js, file, "position_limit_overrides", name, errors);
    if (j < 0) continue;
    const auto [lower, upper] = range;
    if (!std::isfinite(lower) || !std::isfinite(upper) || lower > upper) {
      errors->push_back(file + ": position_limit_overrides joint '" + name + "' = [" +
                        Num(lower) + ", " + Num(upper) +
                        "]; must be finite with lower <= upper");
      continue;
    }
    notes->push_back("joint '" + name + "': position limits [" + Num(lower) + ", " +
                     Num(upper) + "] from position_limit_overrides" +
                     (extra[j].continuous ? " (a continuous joint)"
                                          : " (the file's [" + Num(js[j].lower) + ", " +
                                                Num(js[j].upper) + "])"));
    js[j].lower = lower;
    js[j].upper = upper;
  }
  std::string continuous;
  for (size_t j = 0; j < js.size(); ++j) {
    if (!extra[j].continuous || source.position_limit_overrides.count(js[j].name)) continue;
    js[j].lower = -kContinuousJointRange;
    js[j].upper = kContinuousJointRange;
    if (!freeze.count(js[j].name)) continuous += (continuous.empty() ? "'" : ", '") + js[j].name + "'";
  }
  if (!continuous.empty())
    notes->push_back("continuous joint(s) " + continuous +
                     " given the range [-2 pi, 2 pi] rad: the model needs finite limits "
                     "(position_limit_overrides sets another)");

  std::vector<bool> frozen(js.size(), false);
  for (const auto& [name, f] : freeze) {
    const int j = OptionJoint(js, file, f.origin, name, errors);
    if (j < 0) continue;
    const bool in_range = extra[j].continuous || (f.value >= js[j].lower && f.value <= js[j].upper);
    if (!std::isfinite(f.value) || !in_range) {
      errors->push_back(file + ": " + f.origin + ": joint '" + name + "' frozen at " +
                        Num(f.value) + "; must be within its limits [" + Num(js[j].lower) +
                        ", " + Num(js[j].upper) + "]");
      continue;
    }
    notes->push_back("joint '" + name + "' frozen at " + Num(f.value) +
                     (js[j].type == JointType::kRevolute ? " rad" : " m") + " (from " +
                     f.origin + "): a fixed joint there");
    Freeze(f.value, &js[j]);
    frozen[j] = true;
  }

  auto overrides = [&](const std::map<std::string, double>& map, const char* option,
                       double JointDescription::*field) {
    for (const auto& [name, value] : map) {
      const int j = FindJoint(js, name);
      if (j >= 0 && frozen[j]) {
        notes->push_back(std::string(option) + " of joint '" + name + "' unused: it is frozen");
        continue;
      }
      if (OptionJoint(js, file, option, name, errors) < 0) continue;
      if (!std::isfinite(value) || value <= 0) {
        errors->push_back(file + ": " + option + " joint '" + name + "' = " + Num(value) +
                          "; must be > 0");
        continue;
      }
      js[j].*field = value;
    }
  };
  overrides(source.effort_overrides, "effort_overrides", &JointDescription::effort);
  overrides(source.velocity_overrides, "velocity_overrides", &JointDescription::velocity);

  for (size_t j = 0; j < js.size(); ++j) {
    if (js[j].type == JointType::kFixed) continue;
    const std::string at = file + ": joint '" + js[j].name + "': ";
    if (!extra[j].mimics.empty())
      errors->push_back(at + "mimics joint '" + extra[j].mimics +
                        "'; the model has no coupled joints: freeze it (frozen_joints or an "
                        "SRDF group state)");
    if (extra[j].passive)
      errors->push_back(at + "is a passive joint in the SRDF (no actuator); the safety "
                        "analysis needs actuated joints: freeze it");
    if (!(js[j].effort > 0))
      errors->push_back(at + "effort = " + Num(js[j].effort) +
                        "; a moving joint needs an actuator limit > 0 (the safety analysis "
                        "bounds its torque): set <limit effort> or an effort override");
  }
}

}  // namespace apverify::model::internal
