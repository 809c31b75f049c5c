#pragma once
// The `robot:` key of a scenario or a config: which robot, from which files,
// with which choices on top (model::RobotSource).
#include <string>

#include <yaml-cpp/yaml.h>

#include "model/robot_source.h"
#include "model/yaml_reader.h"

namespace apverify::model {

/// Reads `robot:` of `parent` (the document root): absent or `builtin` is
/// the built-in M545; a file name is a description in the project's YAML
/// format or a URDF (by its extension); a map is
///
///     robot:
///       urdf: FILE              # or file: FILE (YAML or URDF); one of them
///       srdf: FILE              # optional MoveIt SRDF
///       package_path: [DIR]     # or one DIR: folders for package://NAME/...
///       freeze: {JOINT: VALUE}  # joints held at a value [rad] or [m]
///       group_state: NAME       # an SRDF group_state whose values freeze joints
///       effort: {JOINT: VALUE}  # effort limits [N m] or [N] > 0 (overrides)
///       velocity: {JOINT: VALUE}         # velocity limits > 0 (overrides)
///       position_limits: {JOINT: [LOWER, UPPER]}  # replaces the file's
///
/// Relative file names and folders are against the folder of the YAML file;
/// FILE may be package://NAME/... (searched in package_path, then the
/// command line's --package-path, then ROS_PACKAGE_PATH) or file://.
/// Problems go to `r` with their line, key and value; returns false then.
bool ReadRobotBlock(YamlReader& r, const YAML::Node& parent, RobotSource* out);

/// The text naming a source in messages: its path, with " + SRDF" and the
/// choices when there are any.
std::string DescribeRobotSource(const RobotSource& s);

/// Whether two sources load the same robot: the same files (compared as
/// canonical paths) and the same choices.
bool SameRobotSource(const RobotSource& a, const RobotSource& b);

/// `node` (a scenario's robot: value) with every relative file name and
/// folder made absolute against `base_dir`, so that the scenario can be
/// written elsewhere and still name the same files. package:// stays.
YAML::Node AbsoluteRobotBlock(const YAML::Node& node, const std::string& base_dir);

}  // namespace apverify::model
