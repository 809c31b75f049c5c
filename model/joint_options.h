#pragma once
// Internal to apverify_model: the user's joint choices (freezing, overrides)
// applied to the joints of a loaded file, shared by the URDF and YAML paths.
#include <map>
#include <string>
#include <vector>

#include "model/description.h"
#include "model/robot_source.h"
#include "model/srdf.h"

namespace apverify::model::internal {

/// What the file said about a joint beyond JointDescription.
struct JointExtra {
  bool continuous{false};  ///< a URDF continuous joint (type kRevolute here)
  std::string mimics;      ///< the joint a mimic joint follows, else empty
  bool passive{false};     ///< an SRDF passive joint (no actuator)
};

/// Values that freeze joints, with where each came from (for the notes).
struct FreezeValue {
  double value{0};
  std::string origin;  ///< "frozen_joints" or "group_state 'home' (file.srdf)"
};

/// Applies `source`'s position limit, effort and velocity overrides and
/// `freeze` to `joints` (a frozen joint becomes a fixed joint at its value),
/// gives unfrozen continuous joints their range, and checks what only holds
/// now: every moving joint has an effort > 0, no mimic or passive joint
/// moves. `file` names the robot file in messages. Appends to `errors` and
/// `notes`.
void ApplyJointOptions(const RobotSource& source, const std::map<std::string, FreezeValue>& freeze,
                       const std::string& file, const std::vector<JointExtra>& extra,
                       std::vector<JointDescription>* joints, std::vector<std::string>* errors,
                       std::vector<std::string>* notes);

/// The values that freeze joints: source.frozen_joints, and the joints of
/// the SRDF group state source.group_state that frozen_joints does not name.
/// An unknown group state (or one asked for without an SRDF) is an error.
std::map<std::string, FreezeValue> CollectFreezeValues(const RobotSource& source,
                                                       const Srdf* srdf,
                                                       std::vector<std::string>* errors,
                                                       std::vector<std::string>* notes);

}  // namespace apverify::model::internal
