// The model's kinematics and dynamics are bit for bit the reference's
// (tests/model/dynamics_reference.h): the faster code must leave every
// simulation, and so every falsification result, unchanged to the last bit.
#include <cstring>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "model/robot_model.h"
#include "model/robot_source.h"
#include "tests/model/dynamics_reference.h"

namespace apverify::model {
namespace {

// Bitwise equality (a NaN equals itself, +0 differs from -0).
template <typename A, typename B>
::testing::AssertionResult SameBits(const A& a, const B& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols())
    return ::testing::AssertionFailure() << "sizes differ";
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (Eigen::Index j = 0; j < a.cols(); ++j) {
      const double x = a(i, j), y = b(i, j);
      if (std::memcmp(&x, &y, sizeof x) != 0)
        return ::testing::AssertionFailure()
               << "(" << i << ", " << j << "): " << x << " vs " << y << " (diff " << x - y << ")";
    }
  return ::testing::AssertionSuccess();
}

// At `samples` random states (q within and a little beyond the ranges, qdot
// up to 2 units per second), poses, velocities, axes, M, g and c, singly and
// together, are the reference's to the bit.
void ExpectIdentical(const RobotModel& model, int samples, uint64_t seed) {
  const int n = model.num_dofs();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0, 1), speed(-2, 2);
  auto fast = model.MakeData();
  auto ref = model.MakeData();
  Eigen::MatrixXd M(n, n), M_ref(n, n), M1(n, n);
  Eigen::VectorXd g(n), g_ref(n), g1(n), c(n), c_ref(n), c1(n);
  Eigen::VectorXd q(n), qdot(n);
  for (int s = 0; s < samples; ++s) {
    for (int i = 0; i < n; ++i) {
      const Dof& d = model.dofs()[i];
      const double span = d.upper - d.lower;
      // Every fourth sample far out (3 ranges wide, 10x the speed); exact
      // zeros in q and qdot now and then (a run starts at rest).
      const double wide = s % 4 == 3 ? 3.0 : 1.1, fast_factor = s % 4 == 3 ? 10.0 : 1.0;
      q[i] = d.lower - 0.5 * (wide - 1) * span + wide * span * u01(rng);
      qdot[i] = fast_factor * speed(rng);
      if (u01(rng) < 0.2) q[i] = 0;
      if (u01(rng) < 0.3) qdot[i] = 0;
    }
    model.SetState(q, qdot, fast.get());
    DynamicsReference::SetState(model, q, qdot, ref.get());
    for (int b = 0; b < model.num_bodies(); ++b) {
      ASSERT_TRUE(SameBits(DynamicsReference::Poses(*fast)[b].matrix(),
                           DynamicsReference::Poses(*ref)[b].matrix()))
          << "pose of body " << b << " at sample " << s;
      ASSERT_TRUE(SameBits(DynamicsReference::AngularVelocities(*fast)[b],
                           DynamicsReference::AngularVelocities(*ref)[b]));
      ASSERT_TRUE(SameBits(DynamicsReference::OriginVelocities(*fast)[b],
                           DynamicsReference::OriginVelocities(*ref)[b]));
    }
    for (int k = 0; k < n; ++k) {
      ASSERT_TRUE(SameBits(DynamicsReference::Axes(*fast)[k], DynamicsReference::Axes(*ref)[k]));
      ASSERT_TRUE(
          SameBits(DynamicsReference::AxisPoints(*fast)[k], DynamicsReference::AxisPoints(*ref)[k]));
    }
    DynamicsReference::CalcMassMatrix(model, *ref, &M_ref);
    DynamicsReference::CalcGravityCompensation(model, *ref, &g_ref);
    DynamicsReference::CalcBiasForces(model, *ref, &c_ref);
    model.CalcDynamicsTerms(*fast, &M, &g, &c);
    model.CalcMassMatrix(*fast, &M1);
    model.CalcGravityCompensation(*fast, &g1);
    model.CalcBiasForces(*fast, &c1);
    ASSERT_TRUE(SameBits(M, M_ref)) << "M at sample " << s;
    ASSERT_TRUE(SameBits(g, g_ref)) << "g at sample " << s;
    ASSERT_TRUE(SameBits(c, c_ref)) << "c at sample " << s;
    ASSERT_TRUE(SameBits(M1, M_ref)) << "M alone at sample " << s;
    ASSERT_TRUE(SameBits(g1, g_ref)) << "g alone at sample " << s;
    ASSERT_TRUE(SameBits(c1, c_ref)) << "c alone at sample " << s;
  }
}

TEST(DynamicsIdentity, M545MatchesTheReferenceBitForBit) {
  const RobotModel model(LoadRobotDescription(BuiltinRobotPath()));
  ExpectIdentical(model, 20000, 1);
}

// The small URDF arm: a continuous, a revolute and a prismatic joint and a
// fixed tool mount, none of them in the M545's order.
TEST(DynamicsIdentity, UrdfArmMatchesTheReferenceBitForBit) {
  RobotSource s;
  const std::string dir = APVERIFY_TEST_DATA_DIR "/urdf";
  s.path = dir + "/arm.urdf";
  s.srdf = dir + "/arm.srdf";
  s.package_paths = {dir + "/arm_pkg"};
  s.use_ros_package_path = false;
  const RobotModel model(LoadRobot(s));
  ExpectIdentical(model, 20000, 2);
}

}  // namespace
}  // namespace apverify::model
