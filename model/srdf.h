#pragma once
// Internal to apverify_model: what the tool takes from a MoveIt SRDF, read
// with tinyxml2.
#include <string>
#include <utility>
#include <vector>

namespace apverify::model::internal {

struct SrdfPair {
  std::string link1, link2, reason;
  int line{0};
};

struct SrdfGroupState {
  std::string name, group;
  std::vector<std::pair<std::string, double>> values;  ///< joint name, value [rad] or [m]
  int line{0};
};

struct SrdfPassiveJoint {
  std::string name;
  int line{0};
};

struct Srdf {
  std::string path;
  std::vector<SrdfPair> disabled;
  std::vector<SrdfGroupState> group_states;
  std::vector<SrdfPassiveJoint> passive_joints;
};

/// Reads the disable_collisions pairs, group_state elements and
/// passive_joint elements of an SRDF; other elements are not needed here.
/// Problems are appended to `errors` as "file:line: element: rule".
Srdf ReadSrdf(const std::string& path, std::vector<std::string>* errors);

}  // namespace apverify::model::internal
