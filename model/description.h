#pragma once
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "geometry/convex_piece.h"

namespace apverify::model {

/// Where a convex piece of a body came from, for `model show` and provenance.
struct PieceSource {
  /// What the piece stands for: "box 0.1 x 0.2 x 0.3", "cylinder r 0.05 l 0.2
  /// (16-sided prism)", "sphere r 0.1 (42-vertex polyhedron)", "vertices", or
  /// "mesh <file>" (with its scale if not 1).
  std::string source;
  std::string file;  ///< the mesh file read (resolved path), empty if none
  /// [m^3] the volume of what the piece stands for: a mesh's own volume
  /// (|sum of the signed volumes of its triangles|), a primitive's exact
  /// volume, the hull's own for "vertices". Compare with the piece's
  /// volume() (its convex hull) to see what the hull adds.
  double source_volume{0};
};

/// A rigid body of a robot description.
struct BodyDescription {
  std::string name;
  double mass{0};                                        ///< [kg] > 0
  Eigen::Vector3d com{Eigen::Vector3d::Zero()};          ///< centre of mass in the body frame [m]
  Eigen::Matrix3d inertia_com{Eigen::Matrix3d::Zero()};  ///< about the centre of mass, body axes [kg m^2]
  std::vector<geometry::ConvexPiece> collision;          ///< convex pieces in the body frame
  /// Parallel to `collision` when read from a file (same size); may be empty
  /// for a description built in code.
  std::vector<PieceSource> collision_sources;
  /// URDF links folded into this body (massless frames welded to it, or the
  /// links of a massless root's fixed base); empty for the YAML format.
  std::vector<std::string> folded_links;
};

enum class JointType { kRevolute, kPrismatic, kFixed };
const char* ToString(JointType type);

/// A joint between a parent and a child body. The child's frame is the
/// joint's origin frame in the parent, moved by the joint coordinate about
/// (revolute) or along (prismatic) `axis`, as in URDF.
struct JointDescription {
  std::string name;
  JointType type{JointType::kFixed};
  std::string parent, child;
  Eigen::Vector3d xyz{Eigen::Vector3d::Zero()};   ///< origin in the parent frame [m]
  Eigen::Vector3d rpy{Eigen::Vector3d::Zero()};   ///< roll, pitch, yaw (fixed axes X, Y, Z) [rad]
  Eigen::Vector3d axis{Eigen::Vector3d::UnitZ()}; ///< unit axis in the joint frame
  double lower{0}, upper{0};  ///< position limits [rad] or [m]
  double effort{0};           ///< actuator force or torque limit [N] or [N m]
  double damping{0};          ///< viscous damping [N m s/rad] or [N s/m]
  double velocity{0};         ///< speed limit [rad/s] or [m/s]; 0 if none was given
  /// The end stops at `lower` and `upper` (a hydraulic cylinder's end of
  /// stroke, a joint's hard stop): the generalized force of Simbody's
  /// MobilityLinearStop, f = -k x (1 + d qdot) beyond a limit (x the
  /// overshoot, never pulling). Unset: k = effort / kDefaultStopDeflection,
  /// d = kDefaultStopDissipation.
  std::optional<double> stop_stiffness;    ///< k [N m/rad or N/m] > 0
  std::optional<double> stop_dissipation;  ///< d [s/rad or s/m] >= 0
};

/// The overshoot of a default end stop under the joint's full actuator
/// effort [rad or m]: a stop as stiff as the actuator is strong (k = effort /
/// 1 mm, or / 1 mrad), a steel end of stroke rather than a soft bumper. A stop
/// stores up to effort * deflection / 2 (120 J for the M545's boom), energy
/// outside E_A that it can give back: softer stops (10 mm) stored enough for
/// the falsifier to push E_A past V_c_hat (docs/formats.md, "End stops").
constexpr double kDefaultStopDeflection = 0.001;
/// The default Hunt-Crossley dissipation of an end stop [s/rad or s/m]: a
/// cushioned end of stroke; an impact at 0.1 rad/s (or m/s) rebounds with
/// about a third of its speed (restitution ~ 1 - 2/3 d v), faster ones not at
/// all.
constexpr double kDefaultStopDissipation = 10.0;
/// How far a run may leave a joint's range [rad or m] (a few stop deflections
/// under full effort) and still be a run the machine can make; beyond it the
/// run is invalid, never evidence of anything.
constexpr double kJointRangeTolerance = 0.05;

/// A collision pair that is never checked (MoveIt's disable_collisions).
struct DisabledCollision {
  std::string a, b, reason;
};

/// A fixed-base robot: a tree of bodies whose root is welded to the world.
struct RobotDescription {
  std::string name;
  std::string source;  ///< the file it was read from
  Eigen::Vector3d gravity{0, 0, -9.81};  ///< [m/s^2] in the world frame
  std::vector<BodyDescription> bodies;
  std::vector<JointDescription> joints;
  std::vector<DisabledCollision> disabled_collisions;
  /// What loading did that a user must know: joints frozen, continuous joints
  /// given a range, links folded, meshes replaced by their hulls, ...
  std::vector<std::string> notes;
  /// Every file read, for provenance hashes: the description, then an SRDF
  /// if any, then each mesh once.
  std::vector<std::string> input_files;

  int FindBody(const std::string& name) const;   ///< -1 if absent
  int FindJoint(const std::string& name) const;  ///< -1 if absent
  double total_mass() const;
};

/// Physical bounds on a description's numbers, checked by every loader (YAML
/// with the key located, URDF naming the link or joint): they keep the
/// dynamics and the exact distance tier's products finite (docs/formats.md).
constexpr double kMaxCoordinate = geometry::kMaxCoordinate;  ///< [m] |com|, |xyz|, pieces
constexpr double kMaxMass = 1e7;        ///< [kg]; a mass is in (0, kMaxMass]
constexpr double kMaxInertia = 1e12;    ///< [kg m^2] |entry| of an inertia
constexpr double kMaxGravity = 1e3;     ///< [m/s^2] |component| of gravity
constexpr double kMaxEffort = 1e9;      ///< [N] or [N m]
constexpr double kMaxDamping = 1e9;     ///< [N s/m] or [N m s/rad]
constexpr double kMaxVelocity = 1e6;    ///< [m/s] or [rad/s]
constexpr double kMaxJointLimit = 1e4;  ///< [m] or [rad] |lower|, |upper|
constexpr double kMaxStopStiffness = 1e15;   ///< [N/m] or [N m/rad] (the M545's: 1.2e8)
constexpr double kMaxStopDissipation = 1e6;  ///< [s/m] or [s/rad]

/// One line "body 'NAME': mass = V; must be in (0, 10000000] kg" (or joint,
/// gravity) for every number of `d` outside the bounds above.
std::vector<std::string> PhysicalBoundViolations(const RobotDescription& d);

/// Reads and validates a robot description (YAML). Every problem is reported
/// at once; each message names file:line:column, the key, the value and the
/// rule. Mesh paths are relative to the file; meshes are read by
/// model::ReadMesh (bounded). A moving joint may give `velocity` (>= 0).
/// model::LoadRobot (robot_source.h) also reads URDF.
/// @throws InputError (model/yaml_reader.h) listing every problem.
RobotDescription LoadRobotDescription(const std::string& path);
/// The same from text held in memory; `path` names it in messages and anchors
/// relative mesh paths.
RobotDescription ParseRobotDescription(const std::string& path, const std::string& text);

/// Path of the built-in M545 description shipped with the tool.
std::string BuiltinRobotPath();

}  // namespace apverify::model
