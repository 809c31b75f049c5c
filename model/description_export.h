#pragma once
// Writing a robot description out: the project's YAML format, or a URDF with
// an SRDF and mesh files.
#include <string>
#include <vector>

#include "model/description.h"

namespace apverify::model {

/// The project's YAML format of `d`: LoadRobotDescription reads it back to the
/// same model. Numbers are written as the shortest text that reads back to
/// the same double (std::to_chars); convex pieces as `vertices:` lists of
/// their hull vertices in the body frame; the notes and the source as
/// comments. The pieces' sources (mesh files, primitives) are not kept: the
/// hulls are.
std::string DescriptionToYaml(const RobotDescription& d);

/// A URDF of a description, with what it refers to.
struct UrdfExport {
  std::string urdf;
  /// An SRDF with the disabled collision pairs (a URDF has no place for
  /// them); load it with the URDF to get the same collision pairs.
  std::string srdf;
  struct File {
    std::string path;     ///< relative to the URDF's folder
    std::string content;
  };
  std::vector<File> meshes;  ///< one OBJ file per convex piece
  /// What the URDF cannot hold (a gravity other than (0, 0, -9.81)).
  std::vector<std::string> warnings;
};

/// A URDF of any description (the M545 included): one link per body (the
/// body frame is the link frame, the inertial origin is the centre of mass
/// with zero rpy), one joint per joint (the fixed base and welded bodies as
/// fixed joints, damping in <dynamics damping>, a velocity of 0 where none
/// is known), and every convex piece as an OBJ mesh of its hull in
/// `mesh_dir_relative` (a folder relative to where the caller writes the
/// URDF; "" for next to it). Numbers read back to the same doubles, so
/// LoadRobot of the written files gives the same model. The caller writes
/// the files.
UrdfExport DescriptionToUrdf(const RobotDescription& d, const std::string& mesh_dir_relative);

}  // namespace apverify::model
