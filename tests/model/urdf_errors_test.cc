// Bad URDF, SRDF and mesh input: each gives an InputError whose message
// names the file, the element (link or joint) and what is wrong, and every
// problem is reported at once.
#include <sys/stat.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "model/robot_source.h"
#include "model/yaml_reader.h"
#include "tests/model/temp_dir.h"

namespace apverify::model {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

// A base and one arm on a revolute joint; the test replaces the marked parts.
const char* kUrdf = R"(<?xml version="1.0"?>
<robot name="r">
  <link name="base">
    <inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="arm"/>
    <origin xyz="0 0 1"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
  <link name="arm">
    <inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><box size="0.1 0.1 0.5"/></geometry></collision>
  </link>
</robot>
)";

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "test bug: '" << from << "' not in the text";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

const char* kArmBox = R"(<geometry><box size="0.1 0.1 0.5"/></geometry>)";
std::string ArmMesh(const std::string& filename) {
  return Replace(kUrdf, kArmBox, "<geometry><mesh filename=\"" + filename + "\"/></geometry>");
}

class UrdfErrors : public ::testing::Test {
 protected:
  // Writes `urdf` as robot.urdf and returns LoadRobot's message ("" if it loaded).
  std::string ErrorOf(const std::string& urdf, RobotSource source = {}) {
    source.path = dir_.Write("robot.urdf", urdf);
    source.use_ros_package_path = false;
    try {
      LoadRobot(source);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  std::string urdf_path() const { return dir_.path() + "/robot.urdf"; }
  testing::TempDir dir_;
};

// The template itself loads.
TEST_F(UrdfErrors, TemplateLoads) { EXPECT_EQ(ErrorOf(kUrdf), ""); }

// Floating and planar joints are refused, naming the joint.
TEST_F(UrdfErrors, FloatingAndPlanarJoints) {
  for (const char* type : {"floating", "planar"}) {
    const std::string m = ErrorOf(Replace(kUrdf, "type=\"revolute\"", std::string("type=\"") + type + "\""));
    EXPECT_THAT(m, AllOf(HasSubstr(urdf_path()), HasSubstr("joint 'j1'"), HasSubstr(type),
                         HasSubstr("fixed-base")));
  }
}

// A moving link without an inertial, or with zero mass, is refused.
TEST_F(UrdfErrors, MovingLinkWithoutMass) {
  const std::string inertial =
      R"(<inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><box size="0.1 0.1 0.5"/>)";
  std::string m = ErrorOf(Replace(kUrdf, inertial, R"(<collision><geometry><box size="0.1 0.1 0.5"/>)"));
  EXPECT_THAT(m, AllOf(HasSubstr(urdf_path()), HasSubstr("link 'arm'"), HasSubstr("no inertial"),
                       HasSubstr("joint 'j1'")));
  m = ErrorOf(Replace(kUrdf, inertial,
                      R"(<inertial><mass value="0"/><inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><box size="0.1 0.1 0.5"/>)"));
  EXPECT_THAT(m, AllOf(HasSubstr("link 'arm'"), HasSubstr("mass > 0")));
}

// A fixed base with no mass anywhere is refused (every body needs a mass).
TEST_F(UrdfErrors, MasslessFixedBase) {
  const std::string m = ErrorOf(Replace(
      kUrdf, R"(<inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><box size="0.1 0.1 0.1"/>)",
      R"(<collision><geometry><box size="0.1 0.1 0.1"/>)"));
  EXPECT_THAT(m, AllOf(HasSubstr("link 'base'"), HasSubstr("fixed base has no mass")));
}

// An unresolved package names the package and every folder searched.
TEST_F(UrdfErrors, UnresolvedPackage) {
  RobotSource s;
  s.package_paths = {dir_.path() + "/first", dir_.path() + "/second"};
  const std::string m = ErrorOf(ArmMesh("package://nopkg/meshes/arm.stl"), s);
  EXPECT_THAT(m, AllOf(HasSubstr(urdf_path()), HasSubstr("link 'arm'"), HasSubstr("package 'nopkg'"),
                       HasSubstr(dir_.path() + "/first"), HasSubstr(dir_.path() + "/second/nopkg")));
  EXPECT_THAT(ErrorOf(ArmMesh("package://nopkg/arm.stl")), HasSubstr("no package folders"));
  EXPECT_THAT(ErrorOf(ArmMesh("http://example.com/arm.stl")),
              AllOf(HasSubstr("link 'arm'"), HasSubstr("'http://' is not supported")));
}

// A missing mesh and a flat (degenerate) mesh name the link and the file.
TEST_F(UrdfErrors, MissingAndFlatMesh) {
  std::string m = ErrorOf(ArmMesh("meshes/none.stl"));
  EXPECT_THAT(m, AllOf(HasSubstr(urdf_path()), HasSubstr("link 'arm'"),
                       HasSubstr(dir_.path() + "/meshes/none.stl"), HasSubstr("does not exist")));
  const std::string flat = dir_.Write("flat.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
  m = ErrorOf(ArmMesh("file://flat.obj"));
  EXPECT_THAT(m, AllOf(HasSubstr("link 'arm'"), HasSubstr(flat), HasSubstr("coplanar")));
}

// A FIFO, /dev/zero and an OFF header declaring 999,999,999 faces in 32
// bytes are refused without reading them or allocating for them.
TEST_F(UrdfErrors, HostileMeshFiles) {
  const std::string fifo = dir_.path() + "/pipe.stl";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THAT(ErrorOf(ArmMesh(fifo)), AllOf(HasSubstr("link 'arm'"), HasSubstr(fifo), HasSubstr("FIFO")));
  EXPECT_THAT(ErrorOf(ArmMesh("/dev/zero")),
              AllOf(HasSubstr("link 'arm'"), HasSubstr("/dev/zero"), HasSubstr("character device")));
  const std::string off = dir_.Write("bomb.off", "OFF\n999999999 999999999 0\n0 0 0\n");
  EXPECT_THAT(ErrorOf(ArmMesh(off)),
              AllOf(HasSubstr("link 'arm'"), HasSubstr(off), HasSubstr("999999999")));
}

// Text that is not XML, and XML that is not a URDF.
TEST_F(UrdfErrors, NotXmlOrNotUrdf) {
  EXPECT_THAT(ErrorOf("this is { not xml"), AllOf(HasSubstr(urdf_path()), HasSubstr("not XML")));
  EXPECT_THAT(ErrorOf("<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/></robot>"),
              AllOf(HasSubstr(urdf_path()), HasSubstr("not a valid URDF"), HasSubstr("root")));
  EXPECT_THAT(ErrorOf("<html/>"), AllOf(HasSubstr(urdf_path()), HasSubstr("<robot>")));
}

// A mimic joint must be frozen: refused until it is.
TEST_F(UrdfErrors, MimicJointMustBeFrozen) {
  const std::string urdf = Replace(kUrdf, "</robot>", R"(
  <joint name="j2" type="revolute">
    <parent link="arm"/><child link="tip"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
    <mimic joint="j1" multiplier="2"/>
  </joint>
  <link name="tip">
    <inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
</robot>)");
  EXPECT_THAT(ErrorOf(urdf), AllOf(HasSubstr(urdf_path()), HasSubstr("joint 'j2'"),
                                   HasSubstr("mimics joint 'j1'"), HasSubstr("freeze")));
  RobotSource s;
  s.frozen_joints = {{"j2", 0.5}};
  EXPECT_EQ(ErrorOf(urdf, s), "");
}

// Effort 0 needs an override; overrides and frozen joints must name joints
// that exist, with values within the rules.
TEST_F(UrdfErrors, EffortAndOptions) {
  const std::string urdf = Replace(kUrdf, "effort=\"10\"", "effort=\"0\"");
  EXPECT_THAT(ErrorOf(urdf), AllOf(HasSubstr(urdf_path()), HasSubstr("joint 'j1'"),
                                   HasSubstr("effort = 0"), HasSubstr("override")));
  RobotSource s;
  s.effort_overrides = {{"j1", 25}};
  EXPECT_EQ(ErrorOf(urdf, s), "");
  s.effort_overrides = {{"nope", 25}};
  s.frozen_joints = {{"j1", 3.0}};
  const std::string m = ErrorOf(kUrdf, s);
  EXPECT_THAT(m, AllOf(HasSubstr("effort_overrides names joint 'nope'"),
                       HasSubstr("joint 'j1' frozen at 3"), HasSubstr("[-1, 1]")));
}

// SRDF problems: a pair naming an unknown link, an unknown group state.
TEST_F(UrdfErrors, SrdfUnknownLinkAndGroupState) {
  RobotSource s;
  s.srdf = dir_.Write("robot.srdf", R"(<robot name="r">
  <group_state name="home" group="arm"><joint name="j1" value="0"/></group_state>
  <disable_collisions link1="base" link2="ghost" reason="Never"/>
</robot>)");
  s.group_state = "away";
  const std::string m = ErrorOf(kUrdf, s);
  EXPECT_THAT(m, AllOf(HasSubstr(s.srdf + ":3"), HasSubstr("link 'ghost'"),
                       HasSubstr("group_state 'away'"), HasSubstr("'home'")));
}

// Every problem is reported at once.
TEST_F(UrdfErrors, AllProblemsAtOnce) {
  std::string urdf = Replace(ArmMesh("meshes/none.stl"), "type=\"revolute\"", "type=\"floating\"");
  try {
    RobotSource s;
    s.path = dir_.Write("robot.urdf", urdf);
    LoadRobot(s);
    ADD_FAILURE() << "loaded";
  } catch (const InputError& e) {
    EXPECT_GE(e.messages().size(), 2u) << e.what();
    EXPECT_THAT(e.what(), AllOf(HasSubstr("floating"), HasSubstr("none.stl")));
  }
}

// Files the dispatcher does not read.
TEST_F(UrdfErrors, UnknownExtension) {
  RobotSource s;
  s.path = dir_.Write("robot.xacro", kUrdf);
  try {
    LoadRobot(s);
    ADD_FAILURE() << "loaded";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("robot.xacro"), HasSubstr("xacro")));
  }
}

}  // namespace
}  // namespace apverify::model
