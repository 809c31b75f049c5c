#pragma once
// The one entry point for loading a robot: the project's YAML format or a
// URDF (with an optional SRDF), with the user's choices on top.
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "model/description.h"

namespace apverify::model {

/// The range a URDF continuous joint gets unless position_limit_overrides
/// names it: [-kContinuousJointRange, +kContinuousJointRange] = +-2 pi [rad].
/// The model needs finite limits (configurations are sampled within them);
/// two turns either way cover every angle twice. Recorded in the notes.
constexpr double kContinuousJointRange = 2 * 3.14159265358979323846;

/// What to load and how.
struct RobotSource {
  std::string path;  ///< .yaml/.yml (project format) or .urdf
  std::string srdf;  ///< optional MoveIt SRDF: disable_collisions, group_state
  /// Folders where package://NAME/... is looked up, in order, before
  /// ROS_PACKAGE_PATH (see model/package_path.h).
  std::vector<std::string> package_paths;
  /// Joints held at a value [rad] or [m]: each becomes a fixed joint there.
  std::map<std::string, double> frozen_joints;
  /// An SRDF group_state whose joint values freeze those joints (a value in
  /// frozen_joints wins over the group state's).
  std::string group_state;
  std::map<std::string, double> effort_overrides;    ///< [N m] or [N] > 0
  std::map<std::string, double> velocity_overrides;  ///< [rad/s] or [m/s] > 0
  /// Position limits {lower, upper} [rad] or [m] replacing the file's (and
  /// the range a continuous joint gets).
  std::map<std::string, std::pair<double, double>> position_limit_overrides;
  bool use_ros_package_path{true};  ///< also search ROS_PACKAGE_PATH
};

/// Loads a robot description, dispatching on the extension of source.path:
/// .yaml/.yml (or none) through LoadRobotDescription, .urdf through urdfdom;
/// any other extension is an error naming the formats read. The
/// options (SRDF, frozen joints, overrides) apply to both (for a YAML file,
/// SRDF link names are its body names).
///
/// URDF import, in short (the notes of the result list what was done):
///  - revolute, continuous (range +-kContinuousJointRange), prismatic and
///    fixed joints; floating and planar joints are errors; a mimic joint
///    or an SRDF passive joint must be frozen; a moving joint needs an effort
///    limit > 0 (from the URDF or effort_overrides); axes are normalised;
///  - a link with no inertial or zero mass is a frame: welded by a fixed
///    joint, it folds into its parent's body (its collision pieces with it);
///    on a moving joint it is an error. If the root link is massless, every
///    link welded to it folds into the root's body (named after the only
///    massive one of them when its frame is the root's). Links with mass on
///    fixed joints stay bodies of their own, welded (as in the YAML format);
///  - inertia about a rotated inertial frame is turned into com + inertia
///    about the com in link axes;
///  - each collision element (box, cylinder, sphere, mesh with scale) counts
///    as its convex hull; cylinders and spheres are circumscribed polytopes;
///  - SRDF pairs are mapped to the bodies that carry their links; a pair
///    folded into one body is dropped.
/// @throws InputError (model/yaml_reader.h) listing every problem at once,
///         each naming the file, the element (link, joint or key), the value
///         and the rule.
RobotDescription LoadRobot(const RobotSource& source);

}  // namespace apverify::model
