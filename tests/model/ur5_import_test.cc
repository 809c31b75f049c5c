// The UR5 of the public example-robot-data collection (../shared/robots):
// imported from its URDF, SRDF and binary STL meshes through package://,
// and held against numbers computed here from the files themselves. Skipped
// when the collection is not there.
#include <filesystem>
#include <map>
#include <random>
#include <set>

#include <gtest/gtest.h>
#include <tinyxml2.h>

#include "model/robot_model.h"
#include "model/robot_source.h"

#ifndef APVERIFY_SHARED_ROBOTS_DIR
#error "APVERIFY_SHARED_ROBOTS_DIR must name the folder of the public robot descriptions"
#endif

namespace apverify::model {
namespace {

const std::string kRobots = APVERIFY_SHARED_ROBOTS_DIR;
const std::string kUr = kRobots + "/example-robot-data/robots/ur_description";

class Ur5Import : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!std::filesystem::is_directory(kUr)) return;
    RobotSource s;
    s.path = kUr + "/urdf/ur5_robot.urdf";
    s.srdf = kUr + "/srdf/ur5.srdf";
    s.package_paths = {kRobots};  // package://example-robot-data/... is kRobots/example-robot-data
    s.use_ros_package_path = false;
    model_ = new RobotModel(LoadRobot(s));
  }
  static void TearDownTestSuite() {
    delete model_;
    model_ = nullptr;
  }
  void SetUp() override {
    if (!model_) GTEST_SKIP() << kUr << " is not there";
  }
  static Eigen::VectorXd RandomQ(std::mt19937_64& rng) {
    Eigen::VectorXd q(model_->num_dofs());
    for (int i = 0; i < q.size(); ++i)
      q[i] = std::uniform_real_distribution<double>(model_->dofs()[i].lower,
                                                    model_->dofs()[i].upper)(rng);
    return q;
  }
  static RobotModel* model_;
};
RobotModel* Ur5Import::model_ = nullptr;

// Six revolute dofs, and the total mass is the sum of the URDF's <mass> values
// (read here with tinyxml2).
TEST_F(Ur5Import, SixDofsAndTheUrdfsMass) {
  EXPECT_EQ(model_->num_dofs(), 6);
  for (const Dof& d : model_->dofs()) EXPECT_EQ(d.type, JointType::kRevolute);
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.LoadFile((kUr + "/urdf/ur5_robot.urdf").c_str()), tinyxml2::XML_SUCCESS);
  double sum = 0;
  int links = 0;
  for (auto* l = doc.RootElement()->FirstChildElement("link"); l;
       l = l->NextSiblingElement("link"), ++links)
    if (auto* in = l->FirstChildElement("inertial"))
      sum += in->FirstChildElement("mass")->DoubleAttribute("value");
  EXPECT_EQ(links, 11);
  EXPECT_NEAR(model_->total_mass(), sum, 1e-12);
}

// The project's M(q) against Simbody's M^-1: M M^-1 = I at 1000 random
// configurations within the limits.
TEST_F(Ur5Import, MassMatrixAgainstSimbody) {
  const std::uint64_t seed = 31;
  std::mt19937_64 rng(seed);
  auto data = model_->MakeData();
  Eigen::MatrixXd M, M_inv;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(6);
  for (int k = 0; k < 1000; ++k) {
    const Eigen::VectorXd q = RandomQ(rng);
    model_->SetState(q, zero, data.get());
    model_->CalcMassMatrix(*data, &M);
    model_->CalcMassMatrixInverse(*data, &M_inv);
    const double err = (M * M_inv - Eigen::MatrixXd::Identity(6, 6)).cwiseAbs().maxCoeff();
    ASSERT_LE(err, 1e-9) << "seed " << seed << " configuration " << k << " q = " << q.transpose();
  }
}

// The fast tier's d* agrees with the exact tier's within 1e-9 m at 100
// random configurations (the exact tier is slow on mesh hulls: 100 only).
TEST_F(Ur5Import, FastAndExactDStarAgree) {
  const std::uint64_t seed = 32;
  std::mt19937_64 rng(seed);
  auto data = model_->MakeData();
  Proximity fast = model_->MakeProximity(), exact = model_->MakeProximity();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(6);
  int separated = 0;
  for (int k = 0; k < 100; ++k) {
    const Eigen::VectorXd q = RandomQ(rng);
    model_->SetState(q, zero, data.get());
    model_->CalcProximity(data.get(), 0.0, geometry::Backend::kFast, &fast);
    model_->CalcProximity(data.get(), 0.0, geometry::Backend::kExact, &exact);
    ASSERT_NEAR(fast.closest.distance, exact.closest.distance, 1e-9)
        << "seed " << seed << " configuration " << k << " q = " << q.transpose();
    separated += exact.closest.distance > 0;
  }
  EXPECT_GE(separated, 20) << "too few separated configurations to compare distances";
}

// P_c is every pair of links with collision geometry, less the pairs joined
// by a joint and the SRDF's pairs, counted here from the URDF and SRDF
// text: massless links (ee_link) count with the link they are welded to.
TEST_F(Ur5Import, CollisionPairsLessTheSrdfs) {
  tinyxml2::XMLDocument urdf, srdf;
  ASSERT_EQ(urdf.LoadFile((kUr + "/urdf/ur5_robot.urdf").c_str()), tinyxml2::XML_SUCCESS);
  ASSERT_EQ(srdf.LoadFile((kUr + "/srdf/ur5.srdf").c_str()), tinyxml2::XML_SUCCESS);
  std::map<std::string, std::string> parent, type;  // by child link
  std::set<std::string> massless, with_geometry;
  for (auto* j = urdf.RootElement()->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const std::string child = j->FirstChildElement("child")->Attribute("link");
    parent[child] = j->FirstChildElement("parent")->Attribute("link");
    type[child] = j->Attribute("type");
  }
  for (auto* l = urdf.RootElement()->FirstChildElement("link"); l; l = l->NextSiblingElement("link")) {
    const auto* in = l->FirstChildElement("inertial");
    if (!in || in->FirstChildElement("mass")->DoubleAttribute("value") == 0)
      massless.insert(l->Attribute("name"));
    if (l->FirstChildElement("collision")) with_geometry.insert(l->Attribute("name"));
  }
  auto carrier = [&](std::string link) {
    while (massless.count(link) && type.count(link) && type[link] == "fixed") link = parent[link];
    return link;
  };
  std::set<std::pair<std::string, std::string>> excluded;
  auto key = [](const std::string& a, const std::string& b) {
    return std::make_pair(std::min(a, b), std::max(a, b));
  };
  for (const auto& [child, p] : parent) excluded.insert(key(carrier(child), carrier(p)));
  int srdf_pairs = 0;
  for (auto* e = srdf.RootElement()->FirstChildElement("disable_collisions"); e;
       e = e->NextSiblingElement("disable_collisions"), ++srdf_pairs)
    excluded.insert(key(carrier(e->Attribute("link1")), carrier(e->Attribute("link2"))));
  std::set<std::string> bodies;
  for (const auto& l : with_geometry) bodies.insert(carrier(l));
  std::set<std::pair<std::string, std::string>> expected;
  for (const auto& a : bodies)
    for (const auto& b : bodies)
      if (a < b && !excluded.count(key(a, b))) expected.insert(key(a, b));
  EXPECT_EQ(srdf_pairs, 10);
  EXPECT_EQ(bodies.size(), 7u);

  std::set<std::pair<std::string, std::string>> actual;
  const auto& d = model_->description();
  for (const auto& [a, b] : model_->collision_pairs())
    actual.insert(key(d.bodies[a].name, d.bodies[b].name));
  EXPECT_EQ(actual, expected);
  EXPECT_EQ(actual.size(), 11u);  // 21 pairs - 6 joints - 4 SRDF pairs not at a joint
}

}  // namespace
}  // namespace apverify::model
