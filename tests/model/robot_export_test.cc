// Export round trips of the built-in M545: written as a URDF (+ SRDF, OBJ
// meshes) or in the project's YAML format and read back, it is the same
// model: dofs, masses, M(q), g(q), body poses, the fast tier's d* and the
// collision pairs P_c, at 1000 seeded random configurations.
#include <fstream>
#include <iterator>
#include <random>
#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "model/description_export.h"
#include "model/robot_model.h"
#include "model/robot_source.h"
#include "tests/model/temp_dir.h"

namespace apverify::model {
namespace {

std::set<std::pair<std::string, std::string>> PairNames(const RobotModel& m) {
  std::set<std::pair<std::string, std::string>> out;
  for (const auto& [a, b] : m.collision_pairs()) {
    const std::string& na = m.description().bodies[a].name;
    const std::string& nb = m.description().bodies[b].name;
    out.insert({std::min(na, nb), std::max(na, nb)});
  }
  return out;
}

// Holds `copy` against `original` (same body and dof names, in any body order).
void ExpectSameModel(const RobotModel& original, const RobotModel& copy, std::uint64_t seed) {
  ASSERT_EQ(copy.num_dofs(), original.num_dofs());
  for (int k = 0; k < original.num_dofs(); ++k) {
    EXPECT_EQ(copy.dofs()[k].name, original.dofs()[k].name);
    EXPECT_EQ(copy.dofs()[k].type, original.dofs()[k].type);
    EXPECT_EQ(copy.dofs()[k].lower, original.dofs()[k].lower);
    EXPECT_EQ(copy.dofs()[k].upper, original.dofs()[k].upper);
    EXPECT_EQ(copy.dofs()[k].effort, original.dofs()[k].effort);
    EXPECT_EQ(copy.dofs()[k].damping, original.dofs()[k].damping);
  }
  const RobotDescription& d0 = original.description();
  const RobotDescription& d1 = copy.description();
  ASSERT_EQ(d1.bodies.size(), d0.bodies.size());
  std::vector<int> same(d0.bodies.size());  // body of d1 for each body of d0
  for (size_t b = 0; b < d0.bodies.size(); ++b) {
    same[b] = d1.FindBody(d0.bodies[b].name);
    ASSERT_GE(same[b], 0) << d0.bodies[b].name;
    EXPECT_EQ(d1.bodies[same[b]].mass, d0.bodies[b].mass) << d0.bodies[b].name;
    EXPECT_EQ(d1.bodies[same[b]].collision.size(), d0.bodies[b].collision.size());
  }
  EXPECT_EQ(copy.total_mass(), original.total_mass());
  EXPECT_EQ(PairNames(copy), PairNames(original));

  std::mt19937_64 rng(seed);
  auto data0 = original.MakeData(), data1 = copy.MakeData();
  Proximity prox0 = original.MakeProximity(), prox1 = copy.MakeProximity();
  Eigen::MatrixXd M0, M1;
  Eigen::VectorXd g0, g1;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(original.num_dofs());
  double worst_M = 0, worst_g = 0, worst_X = 0, worst_d = 0;
  for (int k = 0; k < 1000; ++k) {
    Eigen::VectorXd q(original.num_dofs());
    for (int i = 0; i < q.size(); ++i)
      q[i] = std::uniform_real_distribution<double>(original.dofs()[i].lower,
                                                    original.dofs()[i].upper)(rng);
    original.SetState(q, zero, data0.get());
    copy.SetState(q, zero, data1.get());
    original.CalcMassMatrix(*data0, &M0);
    copy.CalcMassMatrix(*data1, &M1);
    original.CalcGravityCompensation(*data0, &g0);
    copy.CalcGravityCompensation(*data1, &g1);
    worst_M = std::max(worst_M, (M0 - M1).cwiseAbs().maxCoeff());
    worst_g = std::max(worst_g, (g0 - g1).cwiseAbs().maxCoeff());
    for (size_t b = 0; b < d0.bodies.size(); ++b)
      worst_X = std::max(worst_X, (original.body_pose(*data0, static_cast<int>(b)).matrix() -
                                   copy.body_pose(*data1, same[b]).matrix())
                                      .cwiseAbs()
                                      .maxCoeff());
    original.CalcProximity(data0.get(), 0.0, geometry::Backend::kFast, &prox0);
    copy.CalcProximity(data1.get(), 0.0, geometry::Backend::kFast, &prox1);
    worst_d = std::max(worst_d, std::abs(prox0.closest.distance - prox1.closest.distance));
    ASSERT_LE(worst_d, 1e-9) << "seed " << seed << " configuration " << k;
  }
  EXPECT_LE(worst_M, 1e-9) << "seed " << seed;
  EXPECT_LE(worst_g, 1e-9) << "seed " << seed;
  EXPECT_LE(worst_X, 1e-9) << "seed " << seed;
}

class M545Export : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    original_ = new RobotModel(LoadRobotDescription(BuiltinRobotPath()));
  }
  static void TearDownTestSuite() { delete original_; }
  static RobotModel* original_;
};
RobotModel* M545Export::original_ = nullptr;

// URDF + SRDF + OBJ meshes written to a folder and loaded back.
TEST_F(M545Export, UrdfRoundTripIsTheSameModel) {
  const UrdfExport out = DescriptionToUrdf(original_->description(), "meshes");
  EXPECT_TRUE(out.warnings.empty());
  size_t pieces = 0;
  for (const auto& b : original_->description().bodies) pieces += b.collision.size();
  ASSERT_EQ(out.meshes.size(), pieces);
  testing::TempDir dir;
  RobotSource s;
  s.path = dir.Write("m545.urdf", out.urdf);
  s.srdf = dir.Write("m545.srdf", out.srdf);
  s.use_ros_package_path = false;
  for (const auto& f : out.meshes) dir.Write(f.path, f.content);
  const RobotModel copy(LoadRobot(s));
  EXPECT_EQ(copy.description().name, "m545");
  EXPECT_EQ(copy.description().joints.size(), original_->description().joints.size());
  EXPECT_EQ(copy.description().disabled_collisions.size(),
            original_->description().disabled_collisions.size());
  ExpectSameModel(*original_, copy, 21);
}

// The M545 exported once to tests/data/urdf/m545 (`apverify model export
// --urdf`): the committed files load to the built-in model, and today's export
// writes them again byte for byte (a change of either side shows here) but
// for the comment naming where it was written from.
TEST_F(M545Export, CommittedUrdfIsTheBuiltinModel) {
  const std::string dir = APVERIFY_TEST_DATA_DIR "/urdf/m545";
  RobotSource s;
  s.path = dir + "/m545.urdf";
  s.srdf = dir + "/m545.srdf";
  s.use_ros_package_path = false;
  const RobotModel copy(LoadRobot(s));
  ExpectSameModel(*original_, copy, 24);
  const UrdfExport now = DescriptionToUrdf(original_->description(), "m545_meshes");
  const auto read = [](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const auto without_origin = [](std::string text) {
    const size_t at = text.find("<!-- written by apverify from ");
    if (at != std::string::npos) text.erase(at, text.find("-->", at) + 3 - at);
    return text;
  };
  EXPECT_EQ(without_origin(read(s.path)), without_origin(now.urdf));
  EXPECT_EQ(read(s.srdf), now.srdf);
  for (const auto& m : now.meshes) EXPECT_EQ(read(dir + "/" + m.path), m.content) << m.path;
}

// The project's YAML format written and loaded back.
TEST_F(M545Export, YamlRoundTripIsTheSameModel) {
  testing::TempDir dir;
  const std::string path = dir.Write("m545.yaml", DescriptionToYaml(original_->description()));
  const RobotModel copy(LoadRobotDescription(path));
  ExpectSameModel(*original_, copy, 22);
}

// A URDF import written as YAML and read back (notes, folded links and
// velocity limits come along as comments and keys).
TEST(ArmExport, UrdfToYamlRoundTrip) {
  RobotSource s;
  s.path = APVERIFY_TEST_DATA_DIR "/urdf/arm.urdf";
  s.srdf = APVERIFY_TEST_DATA_DIR "/urdf/arm.srdf";
  s.package_paths = {APVERIFY_TEST_DATA_DIR "/urdf/arm_pkg"};
  s.use_ros_package_path = false;
  const RobotModel original(LoadRobot(s));
  testing::TempDir dir;
  const std::string path = dir.Write("arm.yaml", DescriptionToYaml(original.description()));
  const RobotModel copy(LoadRobotDescription(path));
  EXPECT_EQ(copy.description().joints[0].velocity, 2);
  ExpectSameModel(original, copy, 23);
}

}  // namespace
}  // namespace apverify::model
