// URDF and SRDF import of the small test arm (tests/data/urdf/arm.urdf):
// every expectation is computed by hand from the file's numbers.
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "model/robot_model.h"
#include "model/robot_source.h"
#include "model/yaml_reader.h"
#include "tests/model/temp_dir.h"

namespace apverify::model {
namespace {

using ::testing::Contains;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

const std::string kDir = APVERIFY_TEST_DATA_DIR "/urdf";

RobotSource ArmSource() {
  RobotSource s;
  s.path = kDir + "/arm.urdf";
  s.srdf = kDir + "/arm.srdf";
  s.package_paths = {kDir + "/arm_pkg"};  // its package.xml names arm_description
  s.use_ros_package_path = false;
  return s;
}

bool AnyNoteHas(const RobotDescription& d, const std::string& text) {
  for (const auto& n : d.notes)
    if (n.find(text) != std::string::npos) return true;
  return false;
}

// Bodies, joints, limits and masses as written; the continuous joint gets
// [-2 pi, 2 pi] and a note; the axis "0 0 2" is normalised; the massless
// tool folds into link3.
TEST(UrdfImport, ArmBodiesAndJoints) {
  const RobotDescription d = LoadRobot(ArmSource());
  EXPECT_EQ(d.name, "test_arm");
  ASSERT_EQ(d.bodies.size(), 4u);
  EXPECT_EQ(d.bodies[0].name, "base");
  EXPECT_EQ(d.bodies[3].name, "link3");
  EXPECT_THAT(d.bodies[3].folded_links, ElementsAre("tool"));
  EXPECT_DOUBLE_EQ(d.total_mass(), 5 + 2 + 1 + 0.5);

  ASSERT_EQ(d.joints.size(), 3u);  // tool_mount folded away
  const JointDescription& j1 = d.joints[0];
  EXPECT_EQ(j1.type, JointType::kRevolute);
  EXPECT_DOUBLE_EQ(j1.lower, -2 * M_PI);
  EXPECT_DOUBLE_EQ(j1.upper, 2 * M_PI);
  EXPECT_EQ(j1.axis, Eigen::Vector3d(0, 0, 1));
  EXPECT_DOUBLE_EQ(j1.effort, 80);
  EXPECT_DOUBLE_EQ(j1.velocity, 2);
  EXPECT_DOUBLE_EQ(j1.damping, 0.5);
  EXPECT_TRUE(AnyNoteHas(d, "'j1'")) << "no note on the continuous joint";
  EXPECT_TRUE(AnyNoteHas(d, "friction")) << "no note on the ignored friction";
  EXPECT_EQ(d.joints[2].type, JointType::kPrismatic);
  EXPECT_DOUBLE_EQ(d.joints[2].lower, 0);
  EXPECT_DOUBLE_EQ(d.joints[2].upper, 0.2);
  EXPECT_DOUBLE_EQ(d.joints[2].effort, 100);

  const RobotModel model(d);
  EXPECT_EQ(model.num_dofs(), 3);
  EXPECT_EQ(model.dofs()[0].name, "j1");
  EXPECT_EQ(model.dofs()[2].name, "j3");
}

// link1's inertial frame is turned 45 degrees about z with principal
// moments (0.1, 0.3, 0.2): in link axes R diag R^T = [[0.2, -0.1, 0],
// [-0.1, 0.2, 0], [0, 0, 0.2]] (cos^2 = sin^2 = cos sin = 1/2).
TEST(UrdfImport, InertiaFromRotatedInertialFrame) {
  const RobotDescription d = LoadRobot(ArmSource());
  const BodyDescription& b = d.bodies[d.FindBody("link1")];
  Eigen::Matrix3d expected;
  expected << 0.2, -0.1, 0, -0.1, 0.2, 0, 0, 0, 0.2;
  EXPECT_LT((b.inertia_com - expected).cwiseAbs().maxCoeff(), 1e-15) << b.inertia_com;
  EXPECT_EQ(b.com, Eigen::Vector3d(0, 0, 0.25));
  EXPECT_DOUBLE_EQ(b.mass, 2);
}

// Each collision element is one piece with its source: the box, the prism
// around the cylinder, the STL box (0.1 x 0.1 x 0.4 = 0.004 m^3, convex: hull
// the same), the polyhedron around the sphere and the tool's L-shaped OBJ
// prism (3 cm^3; its hull fills the notch: 3.5 cm^3), placed by the fixed
// joint (0.05 m along x, turned 90 degrees about z): x in [0.03, 0.05],
// y in [0, 0.02], z in [0, 0.01] in link3's frame.
TEST(UrdfImport, CollisionPiecesAndTheirSources) {
  const RobotDescription d = LoadRobot(ArmSource());
  const BodyDescription& base = d.bodies[d.FindBody("base")];
  ASSERT_EQ(base.collision.size(), 1u);
  ASSERT_EQ(base.collision_sources.size(), 1u);
  EXPECT_NEAR(base.collision[0].volume(), 0.4 * 0.4 * 0.1, 1e-15);
  EXPECT_THAT(base.collision_sources[0].source, HasSubstr("box"));

  const BodyDescription& link1 = d.bodies[d.FindBody("link1")];
  EXPECT_NEAR(link1.collision_sources[0].source_volume, M_PI * 0.05 * 0.05 * 0.5, 1e-15);
  // A 16-sided prism around a circle of radius r: area 16 r^2 tan(pi/16).
  EXPECT_NEAR(link1.collision[0].volume(), 16 * 0.05 * 0.05 * std::tan(M_PI / 16) * 0.5, 1e-15);

  const BodyDescription& link2 = d.bodies[d.FindBody("link2")];
  EXPECT_EQ(link2.collision_sources[0].file, kDir + "/arm_pkg/meshes/link2.stl");
  EXPECT_NEAR(link2.collision_sources[0].source_volume, 0.004, 1e-15);
  EXPECT_NEAR(link2.collision[0].volume(), 0.004, 1e-15);

  const BodyDescription& link3 = d.bodies[d.FindBody("link3")];
  ASSERT_EQ(link3.collision.size(), 2u);
  const double r = 0.05;
  EXPECT_NEAR(link3.collision_sources[0].source_volume, 4.0 / 3.0 * M_PI * r * r * r, 1e-15);
  EXPECT_GT(link3.collision[0].volume(), link3.collision_sources[0].source_volume);
  for (const auto& v : link3.collision[0].vertices()) EXPECT_GE(v.norm(), r * (1 - 1e-12));
  EXPECT_NEAR(link3.collision_sources[1].source_volume, 3e-6, 1e-18);
  EXPECT_NEAR(link3.collision[1].volume(), 3.5e-6, 1e-18);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1), hi = -lo;
  for (const auto& v : link3.collision[1].vertices()) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  EXPECT_LT((lo - Eigen::Vector3d(0.03, 0, 0)).norm(), 1e-15) << lo.transpose();
  EXPECT_LT((hi - Eigen::Vector3d(0.05, 0.02, 0.01)).norm(), 1e-15) << hi.transpose();
  EXPECT_TRUE(AnyNoteHas(d, "convex hull"));
}

// SRDF pairs map to the bodies that carry their links: tool - link1 is
// link3 - link1; link3 - tool lie in one body and are dropped. With four
// bodies with geometry (6 pairs), three joints and two disabled pairs, P_c
// is the single pair base - link3.
TEST(UrdfImport, SrdfPairsMapToBodies) {
  const RobotDescription d = LoadRobot(ArmSource());
  ASSERT_EQ(d.disabled_collisions.size(), 2u);
  EXPECT_EQ(d.disabled_collisions[0].a, "base");
  EXPECT_EQ(d.disabled_collisions[0].b, "link2");
  EXPECT_EQ(d.disabled_collisions[0].reason, "Never");
  EXPECT_EQ(d.disabled_collisions[1].a, "link3");
  EXPECT_EQ(d.disabled_collisions[1].b, "link1");
  const RobotModel model(d);
  ASSERT_EQ(model.collision_pairs().size(), 1u);
  const auto [a, b] = model.collision_pairs()[0];
  EXPECT_EQ(d.bodies[a].name, "base");
  EXPECT_EQ(d.bodies[b].name, "link3");
}

// The group state "stowed" freezes j3 at 0.1: two dofs, and link3 sits
// 0.4 m above link2's origin and 0.1 m along x, whatever j1 and j2 are.
TEST(UrdfImport, GroupStateFreezesJoint) {
  RobotSource s = ArmSource();
  s.group_state = "stowed";
  const RobotDescription d = LoadRobot(s);
  const RobotModel model(d);
  ASSERT_EQ(model.num_dofs(), 2);
  EXPECT_EQ(d.joints[2].type, JointType::kFixed);
  EXPECT_TRUE(AnyNoteHas(d, "'j3' frozen at 0.1"));
  auto data = model.MakeData();
  const Eigen::Vector2d q(0.3, -0.7);
  model.SetState(q, Eigen::Vector2d::Zero(), data.get());
  const Eigen::Isometry3d X_23 = model.body_pose(*data, d.FindBody("link2")).inverse() *
                                 model.body_pose(*data, d.FindBody("link3"));
  EXPECT_LT((X_23.translation() - Eigen::Vector3d(0.1, 0, 0.4)).norm(), 1e-15);
  EXPECT_LT((X_23.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-15);
}

// frozen_joints wins over the group state; an effort override replaces the
// URDF's; the files read are listed (URDF, SRDF, meshes).
TEST(UrdfImport, UserOptionsAndInputFiles) {
  RobotSource s = ArmSource();
  s.group_state = "folded";  // j2 = 1.0, j3 = 0.2
  s.frozen_joints = {{"j3", 0.05}};
  s.effort_overrides = {{"j1", 40}};
  const RobotDescription d = LoadRobot(s);
  EXPECT_EQ(RobotModel(d).num_dofs(), 1);
  EXPECT_DOUBLE_EQ(d.joints[0].effort, 40);
  EXPECT_NEAR(d.joints[2].xyz.x(), 0.05, 1e-15);  // frozen_joints' value, not 0.2
  EXPECT_TRUE(AnyNoteHas(d, "instead of"));
  EXPECT_THAT(d.input_files, ElementsAre(kDir + "/arm.urdf", kDir + "/arm.srdf",
                                         kDir + "/arm_pkg/meshes/link2.stl",
                                         kDir + "/meshes/tool.obj"));
}

// package:// is also found through ROS_PACKAGE_PATH (colon separated), as
// DIR/NAME: here a folder holding arm_description as a symlink to arm_pkg.
TEST(UrdfImport, RosPackagePath) {
  RobotSource s = ArmSource();
  s.package_paths.clear();
  s.use_ros_package_path = true;
  testing::TempDir dir;
  std::filesystem::create_directory_symlink(kDir + "/arm_pkg", dir.path() + "/arm_description");
  ::setenv("ROS_PACKAGE_PATH", ("/nonexistent::" + dir.path()).c_str(), 1);
  const RobotDescription d = LoadRobot(s);
  EXPECT_EQ(d.bodies[d.FindBody("link2")].collision_sources[0].file,
            dir.path() + "/arm_description/meshes/link2.stl");
  ::unsetenv("ROS_PACKAGE_PATH");
  try {
    LoadRobot(s);
    ADD_FAILURE() << "loaded without a package path";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("package 'arm_description'"));
  }
}

}  // namespace
}  // namespace apverify::model
