// LoadRobot on the project's YAML format (options apply there too) and the
// mass properties of links folded together.
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "model/mass_properties.h"
#include "model/robot_model.h"
#include "model/file_hash.h"
#include "model/robot_source.h"
#include "model/yaml_reader.h"
#include "tests/model/temp_dir.h"

namespace apverify::model {
namespace {

using ::testing::AllOf;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

// The M545 through LoadRobot is LoadRobotDescription's, with its file listed.
TEST(RobotSource, YamlAsIs) {
  RobotSource s;
  s.path = BuiltinRobotPath();
  const RobotDescription d = LoadRobot(s);
  EXPECT_EQ(d.bodies.size(), LoadRobotDescription(BuiltinRobotPath()).bodies.size());
  EXPECT_THAT(d.input_files, ElementsAre(BuiltinRobotPath()));
  EXPECT_TRUE(d.notes.empty());
  for (const auto& b : d.bodies) EXPECT_EQ(b.collision_sources.size(), b.collision.size());
}

// Freezing, overrides and SRDF pairs on a YAML description: the cabin turn
// frozen at 0.5 rad leaves 4 dofs and puts the cabin at that angle; the
// boom's effort is replaced; an SRDF pair names bodies.
TEST(RobotSource, YamlWithOptions) {
  testing::TempDir dir;
  RobotSource s;
  s.path = BuiltinRobotPath();
  s.frozen_joints = {{"cabin_turn", 0.5}};
  s.effort_overrides = {{"boom", 1000}};
  s.srdf = dir.Write("m545.srdf",
                     "<robot name=\"m545\"><disable_collisions link1=\"shovel\" link2=\"chassis\" "
                     "reason=\"test\"/></robot>");
  const RobotDescription d = LoadRobot(s);
  const RobotModel model(d);
  ASSERT_EQ(model.num_dofs(), 4);
  EXPECT_EQ(model.dofs()[0].name, "boom");
  EXPECT_EQ(model.dofs()[0].effort, 1000);
  EXPECT_EQ(d.disabled_collisions.back().a, "shovel");
  EXPECT_EQ(d.input_files[1], s.srdf);
  auto data = model.MakeData();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(4);
  model.SetState(zero, zero, data.get());
  const Eigen::Matrix3d R = model.body_pose(*data, d.FindBody("cabin")).linear();
  EXPECT_NEAR(std::atan2(R(1, 0), R(0, 0)), 0.5, 1e-15);

  s.srdf = dir.Write("bad.srdf",
                     "<robot name=\"m545\"><disable_collisions link1=\"shovel\" link2=\"nobody\"/></robot>");
  try {
    LoadRobot(s);
    ADD_FAILURE() << "loaded";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr(s.srdf + ":1"), HasSubstr("'nobody'")));
  }
}

// A YAML mesh is read by the bounded reader: its file is listed and its
// volume recorded (a tetrahedron of legs 1: 1/6 m^3).
TEST(RobotSource, YamlMeshIsRecorded) {
  testing::TempDir dir;
  const std::string mesh = dir.Write("tet.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  const std::string yaml = dir.Write("r.yaml", R"(name: r
bodies:
  - name: base
    mass: 1
    com: [0, 0, 0]
    inertia: {ixx: 1, iyy: 1, izz: 1}
    collision:
      - mesh: tet.obj
)");
  RobotSource s;
  s.path = yaml;
  const RobotDescription d = LoadRobot(s);
  EXPECT_THAT(d.input_files, ElementsAre(yaml, mesh));
  ASSERT_EQ(d.bodies[0].collision_sources.size(), 1u);
  EXPECT_EQ(d.bodies[0].collision_sources[0].file, mesh);
  EXPECT_NEAR(d.bodies[0].collision_sources[0].source_volume, 1.0 / 6, 1e-15);
  EXPECT_NEAR(d.bodies[0].collision[0].volume(), 1.0 / 6, 1e-15);
  // The robot's identity (a counterexample's inputs.robot_hash) covers its
  // meshes: an edited mesh changes it, the same bytes give it back.
  const std::string before = HashFiles(d.input_files);
  const std::string text = "v 0 0 0\nv 2 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  dir.Write("tet.obj", text);
  EXPECT_NE(HashFiles(LoadRobot(s).input_files), before);
  dir.Write("tet.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  EXPECT_EQ(HashFiles(LoadRobot(s).input_files), before);
}

// Two halves of a 2 x 1 x 1 box of 2 kg, the second given in a frame turned
// half a turn about z, make the whole box: com 0, inertia
// diag(m (1 + 1), m (4 + 1), m (4 + 1)) / 12 = diag(1/3, 5/6, 5/6).
TEST(MassProperties, HalvesMakeTheBox) {
  internal::PlacedMass half;
  half.mass = 1;
  half.com = Eigen::Vector3d(0.5, 0, 0);
  half.inertia_com = Eigen::Vector3d(2.0 / 12, 2.0 / 12, 2.0 / 12).asDiagonal();
  internal::PlacedMass turned = half;
  turned.X_BL.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const internal::PlacedMass box = internal::CombineMasses({half, turned});
  EXPECT_EQ(box.mass, 2);
  EXPECT_LT(box.com.norm(), 1e-15);
  const Eigen::Matrix3d expected = Eigen::Vector3d(1.0 / 3, 5.0 / 6, 5.0 / 6).asDiagonal();
  EXPECT_LT((box.inertia_com - expected).cwiseAbs().maxCoeff(), 1e-15) << box.inertia_com;
}

}  // namespace
}  // namespace apverify::model
