// The recursive forward dynamics (RobotModel::CalcForwardDynamics: CRBA,
// RNEA, L D L^T): by hand on a turntable with a radial slider (Coriolis and
// centripetal terms, a body welded to a moving one), and against
// M^-1 (tau - c - g) from CalcDynamicsTerms (the Jacobians' virtual work, an
// independent algorithm) at random states of the M545, the UR5 and the
// slider; SmallLdlt by hand and against Eigen's LLT.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include "model/robot_model.h"
#include "model/robot_source.h"
#include "model/small_ldlt.h"
#include "tests/support/test_robots.h"

namespace apverify::model {
namespace {

// A random state of `model`: each dof's q within `spread` of its range's
// half-width about the middle, qdot up to `speed`, tau up to the effort
// limit; drawn dof by dof (q, qdot, tau) from u(rng), u uniform on [-1, 1].
template <class Rng>
void RandomState(const RobotModel& model, double spread, double speed, Rng& rng,
                 std::uniform_real_distribution<double>& u, Eigen::VectorXd* q,
                 Eigen::VectorXd* qdot, Eigen::VectorXd* tau) {
  for (int i = 0; i < model.num_dofs(); ++i) {
    const Dof& d = model.dofs()[i];
    (*q)[i] = 0.5 * (d.lower + d.upper) + spread * (d.upper - d.lower) * u(rng);
    (*qdot)[i] = speed * u(rng);
    (*tau)[i] = d.effort * u(rng);
  }
}

// A turntable about z (Izz 3 kg m^2 about its axis) carrying a 20 kg slider
// along its x axis (Izz 0.5 about its centre of mass, at the slider's origin),
// and a 5 kg tip welded to the slider at the same point (Izz 0.25). Gravity
// is along -z, so it acts on neither dof.
const char* kTurntable = R"(name: turntable
gravity: [0, 0, -9.81]
bodies:
  - {name: base, mass: 10, com: [0, 0, 0], inertia: {ixx: 1, iyy: 1, izz: 1}}
  - {name: table, mass: 8, com: [0, 0, 0], inertia: {ixx: 2, iyy: 2, izz: 3}}
  - {name: slider, mass: 20, com: [0, 0, 0], inertia: {ixx: 0.4, iyy: 0.4, izz: 0.5}}
  - {name: tip, mass: 5, com: [0, 0, 0], inertia: {ixx: 0.2, iyy: 0.2, izz: 0.25}}
joints:
  - {name: turn, type: revolute, parent: base, child: table, axis: [0, 0, 1], lower: -3,
     upper: 3, effort: 100}
  - {name: slide, type: prismatic, parent: table, child: slider, axis: [1, 0, 0], lower: -2,
     upper: 2, effort: 100}
  - {name: weld, type: fixed, parent: slider, child: tip}
)";

// In polar coordinates (theta, r) with the moving mass m = 25 kg at radius r
// and J = 3 + 0.5 + 0.25 about the axis:
//   (J + m r^2) theta'' + 2 m r r' theta' = tau_theta,
//   m r'' - m r theta'^2 = f_r,
// so theta'' = (tau - 2 m r r' theta') / (J + m r^2), r'' = f / m + r theta'^2.
TEST(ForwardDynamics, TurntableWithSliderByHand) {
  const RobotModel model(ParseRobotDescription("turntable.yaml", kTurntable));
  ASSERT_EQ(model.num_dofs(), 2);
  auto data = model.MakeData();
  const double m = 25, J = 3.75;
  Eigen::VectorXd q(2), qdot(2), tau(2), qddot(2);
  struct Case {
    double theta, r, theta_dot, r_dot, tau, f;
  };
  for (const Case& k : {Case{0, 0, 0, 0, 10, 5}, Case{0.4, 1.2, 0.7, -0.3, 10, 5},
                        Case{-2.0, -0.8, -1.5, 2.0, -4, 30}, Case{1.0, 0.5, 3.0, 0, 0, 0}}) {
    q << k.theta, k.r;
    qdot << k.theta_dot, k.r_dot;
    tau << k.tau, k.f;
    model.CalcForwardDynamics(q, qdot, tau, data.get(), &qddot);
    const double theta_dd =
        (k.tau - 2 * m * k.r * k.r_dot * k.theta_dot) / (J + m * k.r * k.r);
    const double r_dd = k.f / m + k.r * k.theta_dot * k.theta_dot;
    EXPECT_NEAR(qddot[0], theta_dd, 1e-13 * (1 + std::abs(theta_dd))) << "theta " << k.theta;
    EXPECT_NEAR(qddot[1], r_dd, 1e-13 * (1 + std::abs(r_dd))) << "theta " << k.theta;
  }
  // One case in numbers: theta' = 0.7, r = 1.2, r' = -0.3, tau = 10, f = 5:
  // theta'' = (10 + 12.6) / 39.75 = 0.568553 rad/s^2, r'' = 0.2 + 0.588 m/s^2.
  q << 0.4, 1.2;
  qdot << 0.7, -0.3;
  tau << 10, 5;
  model.CalcForwardDynamics(q, qdot, tau, data.get(), &qddot);
  EXPECT_NEAR(qddot[0], 22.6 / 39.75, 1e-13);
  EXPECT_NEAR(qddot[1], 0.788, 1e-13);
  // A wrong size is an error, not a read past the end.
  EXPECT_THROW(model.CalcForwardDynamics(q, qdot, Eigen::VectorXd::Zero(3), data.get(), &qddot),
               std::invalid_argument);
}

// L D L^T by hand: M = [[4, 2], [2, 5]] = [[1, 0], [0.5, 1]] diag(4, 4)
// [[1, 0.5], [0, 1]], so M x = (8, 13) has x = (14, 36) / 16 = (0.875, 2.25); against Eigen's
// LLT on random positive definite matrices of 1 to 8 rows; a matrix that is
// not positive definite, or not finite, is refused.
TEST(SmallLdlt, SolvesByHandAndAsEigen) {
  SmallLdlt ldlt(2);
  Eigen::MatrixXd M(2, 2);
  M << 4, 2, 2, 5;
  ASSERT_TRUE(ldlt.Compute(M));
  Eigen::VectorXd b(2), x(2);
  b << 8, 13;
  ldlt.Solve(b, &x);
  EXPECT_NEAR(x[0], 0.875, 1e-15);
  EXPECT_NEAR(x[1], 2.25, 1e-15);
  ldlt.Solve(b, &b);  // in place
  EXPECT_NEAR(b[1], 2.25, 1e-15);
  M << 1, 2, 2, 1;  // eigenvalues 3 and -1
  EXPECT_FALSE(ldlt.Compute(M));
  M << std::nan(""), 0, 0, 1;
  EXPECT_FALSE(ldlt.Compute(M));
  M << 1, 0.5, 0.5, std::numeric_limits<double>::infinity();  // an infinite last pivot
  EXPECT_FALSE(ldlt.Compute(M));
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int n = 1; n <= 10; ++n) {  // unrolled up to 8, loops beyond
    SmallLdlt f(n);
    for (int s = 0; s < 50; ++s) {
      Eigen::MatrixXd A(n, n);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) A(i, j) = u(rng);
      const Eigen::MatrixXd P = A * A.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
      Eigen::VectorXd r(n), y(n);
      for (int i = 0; i < n; ++i) r[i] = u(rng);
      ASSERT_TRUE(f.Compute(P));
      f.Solve(r, &y);
      const Eigen::VectorXd ref = P.llt().solve(r);
      EXPECT_LT((y - ref).norm(), 1e-10 * (1 + ref.norm())) << "n " << n << " sample " << s;
    }
  }
}

// Angle addition from a reference: sin and cos of q0 + d within 2.5e-16 of
// libm's over the reach (exactly s0 and c0 at d = 0); qddot with a
// reference set at q0 within 1e-12 of qddot without (relative to its
// largest entry; an ulp in an angle's sine moves the M545's qddot by up to
// about 1e-13 so), at states whose angles are up to the reach away, and
// exactly it at the reference and once the reference is cleared.
TEST(ForwardDynamics, AngleReferenceKeepsSinCosAndQddot) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-1, 1);
  const double reach = ChainDynamics::kReferenceReach;
  double worst = 0;
  for (int k = 0; k < 200000; ++k) {
    const double q0 = 4 * u(rng);
    const double q = q0 + reach * u(rng);
    const double d = q - q0;  // exact (Sterbenz): the Pass's difference
    double s0, c0, s, c;
    ::sincos(q0, &s0, &c0);
    ChainDynamics::SinCosNear(d, s0, c0, &s, &c);
    worst = std::max({worst, std::abs(s - std::sin(q)), std::abs(c - std::cos(q))});
  }
  std::printf("angle addition: largest difference from libm %.2e over 200000 angles\n", worst);
  EXPECT_LT(worst, 2.5e-16);
  double s, c;
  ChainDynamics::SinCosNear(0, 0.6, 0.8, &s, &c);
  EXPECT_EQ(s, 0.6);
  EXPECT_EQ(c, 0.8);

  const RobotModel model(LoadRobotDescription(BuiltinRobotPath()));
  const int n = model.num_dofs();
  auto plain = model.MakeData(), near = model.MakeData();
  Eigen::VectorXd q0(n), q(n), qdot(n), tau(n), a(n), b(n);
  double worst_qddot = 0;
  for (int sample = 0; sample < 500; ++sample) {
    RandomState(model, 0.4, 2, rng, u, &q0, &qdot, &tau);
    model.SetAngleReference(q0, near.get());
    const double step = sample % 5 == 4 ? 3 * reach : reach;  // some beyond the reach
    for (int i = 0; i < n; ++i) q[i] = q0[i] + step * u(rng);
    model.CalcForwardDynamics(q, qdot, tau, plain.get(), &a);
    model.CalcForwardDynamics(q, qdot, tau, near.get(), &b);
    const double scale = 1 + a.cwiseAbs().maxCoeff();
    worst_qddot = std::max(worst_qddot, (a - b).cwiseAbs().maxCoeff() / scale);
    EXPECT_LT((a - b).cwiseAbs().maxCoeff() / scale, 1e-12) << "sample " << sample;
    model.CalcForwardDynamics(q0, qdot, tau, plain.get(), &a);
    model.CalcForwardDynamics(q0, qdot, tau, near.get(), &b);
    EXPECT_EQ(a, b) << "at the reference, sample " << sample;
    model.ClearAngleReference(near.get());
    model.CalcForwardDynamics(q, qdot, tau, near.get(), &b);
    model.CalcForwardDynamics(q, qdot, tau, plain.get(), &a);
    EXPECT_EQ(a, b) << "cleared, sample " << sample;
  }
  std::printf("qddot with a reference: largest relative difference %.2e\n", worst_qddot);
  EXPECT_GT(worst_qddot, 0);  // the angle addition ran (its last bits differ from libm's)
  EXPECT_THROW(model.SetAngleReference(Eigen::VectorXd::Zero(n + 1), near.get()),
               std::invalid_argument);
}

// A reference taken from a state's model data (SetState's sines and
// cosines, no sincos call) is the reference at its q: the same qddot bit for
// bit at states around it (a step's stages); another state's reference gives
// other bits; data of another model is refused. SetState keeps glibc's
// sincos, which the control loop's rotations took as std::sin and std::cos
// before: the two agree bit for bit (checked here at 10^6 angles, the
// inputs volatile so that the compiler cannot merge sin and cos itself).
TEST(ForwardDynamics, AngleReferenceFromAStateIsTheSame) {
  {
    std::mt19937_64 angles(5);
    std::uniform_real_distribution<double> wide(-20, 20);
    long differ = 0;
    for (int k = 0; k < 1000000; ++k) {
      volatile double x = wide(angles);
      double s, c;
      ::sincos(x, &s, &c);
      const double s1 = std::sin(x), c1 = std::cos(x);
      differ += std::memcmp(&s, &s1, sizeof s) != 0 || std::memcmp(&c, &c1, sizeof c) != 0;
    }
    EXPECT_EQ(differ, 0) << "libm's sincos differs from its sin and cos";
  }
  const RobotModel model(LoadRobotDescription(BuiltinRobotPath()));
  const int n = model.num_dofs();
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-1, 1);
  auto state = model.MakeData(), by_q = model.MakeData(), by_state = model.MakeData();
  Eigen::VectorXd q0(n), q(n), qdot(n), tau(n), a(n), b(n);
  for (int sample = 0; sample < 300; ++sample) {
    RandomState(model, 0.6, 2, rng, u, &q0, &qdot, &tau);
    model.SetState(q0, qdot, state.get());
    model.SetAngleReference(q0, by_q.get());
    model.SetAngleReference(*state, by_state.get());
    for (int i = 0; i < n; ++i) q[i] = q0[i] + ChainDynamics::kReferenceReach * u(rng);
    model.CalcForwardDynamics(q, qdot, tau, by_q.get(), &a);
    model.CalcForwardDynamics(q, qdot, tau, by_state.get(), &b);
    ASSERT_EQ(std::memcmp(a.data(), b.data(), sizeof(double) * n), 0) << "sample " << sample;
  }
  // The reference is the state's: another state's angles give other bits.
  model.SetAngleReference(q0, by_q.get());
  model.CalcForwardDynamics(q, qdot, tau, by_q.get(), &a);
  model.SetState(q0 + Eigen::VectorXd::Constant(n, 1e-3), qdot, state.get());
  model.SetAngleReference(*state, by_state.get());
  model.CalcForwardDynamics(q, qdot, tau, by_state.get(), &b);
  EXPECT_NE(a, b);
  const RobotModel turntable(ParseRobotDescription("turntable.yaml", kTurntable));
  EXPECT_THROW(model.SetAngleReference(*turntable.MakeData(), by_q.get()), std::invalid_argument);
}

// qddot by the recursive algorithms equals M^-1 (tau - c - g) from
// CalcDynamicsTerms (the Jacobians' virtual work) solved by Eigen's LLT,
// at random states: q within and beyond the ranges, qdot up to 3 units per
// second, tau up to the effort limits. Returns the largest relative
// difference.
double CompareWithMassMatrix(const RobotModel& model, int samples, uint64_t seed) {
  const int n = model.num_dofs();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  auto data = model.MakeData();
  Eigen::MatrixXd M(n, n);
  Eigen::VectorXd g(n), c(n), q(n), qdot(n), tau(n), qddot(n);
  double worst = 0;
  for (int s = 0; s < samples; ++s) {
    RandomState(model, 0.7, 3, rng, u, &q, &qdot, &tau);
    model.SetState(q, qdot, data.get());
    model.CalcDynamicsTerms(*data, &M, &g, &c);
    const Eigen::VectorXd ref = M.llt().solve(tau - c - g);
    model.CalcForwardDynamics(q, qdot, tau, data.get(), &qddot);
    // The data's state is SetState's still.
    EXPECT_EQ(data->q(), q);
    EXPECT_TRUE(qddot.allFinite());
    for (int i = 0; i < n; ++i) {
      const double rel = std::abs(qddot[i] - ref[i]) / (1 + ref.cwiseAbs().maxCoeff());
      worst = std::max(worst, rel);
      EXPECT_LT(rel, 1e-11) << "sample " << s << " dof " << i << ": " << qddot[i] << " vs "
                            << ref[i];
    }
  }
  return worst;
}

TEST(ForwardDynamics, EqualsTheMassMatrixSolveOnTheM545) {
  const RobotModel model(LoadRobotDescription(BuiltinRobotPath()));
  const double worst = CompareWithMassMatrix(model, 2000, 1);
  std::printf("M545: largest |qddot - M^-1 (tau - c - g)| / (1 + |qddot|_inf) %.2e\n", worst);
}

TEST(ForwardDynamics, EqualsTheMassMatrixSolveOnTheSlider) {
  const RobotModel model(
      LoadRobotDescription(std::string(APVERIFY_TEST_DATA_DIR) + "/robots/slider.yaml"));
  CompareWithMassMatrix(model, 200, 2);
}


TEST(ForwardDynamics, EqualsTheMassMatrixSolveOnATree) {
  const RobotModel model(ParseRobotDescription("tree.yaml", test::kTree));
  ASSERT_EQ(model.num_dofs(), 3);
  const double worst = CompareWithMassMatrix(model, 2000, 4);
  std::printf("tree: largest relative difference %.2e\n", worst);
}

TEST(ForwardDynamics, EqualsTheMassMatrixSolveOnTheUr5) {
  const std::string robots = APVERIFY_SHARED_ROBOTS_DIR;
  const std::string ur = robots + "/example-robot-data/robots/ur_description";
  if (!std::filesystem::is_directory(ur)) GTEST_SKIP() << ur << " is not there";
  RobotSource s;
  s.path = ur + "/urdf/ur5_robot.urdf";
  s.srdf = ur + "/srdf/ur5.srdf";
  s.package_paths = {robots};
  s.use_ros_package_path = false;
  const RobotModel model(LoadRobot(s));
  const double worst = CompareWithMassMatrix(model, 2000, 3);
  std::printf("UR5: largest relative difference %.2e\n", worst);
}

// The pass's AVX2 build gives the portable build's qddot bit for bit (no
// fused multiply-adds), at random states of the M545, the tree and the UR5.
void ExpectAvx2EqualsPortable(const RobotModel& model, uint64_t seed) {
  const int n = model.num_dofs();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  auto data = model.MakeData();
  Eigen::VectorXd q(n), qdot(n), tau(n), a(n), b(n);
  for (int sample = 0; sample < 1000; ++sample) {
    for (int i = 0; i < n; ++i) {
      q[i] = 3 * u(rng);
      qdot[i] = 3 * u(rng);
      tau[i] = 1000 * u(rng);
    }
    ChainDynamics::AllowAvx2(true);
    model.CalcForwardDynamics(q, qdot, tau, data.get(), &a);
    ChainDynamics::AllowAvx2(false);
    ASSERT_FALSE(ChainDynamics::UsesAvx2());
    model.CalcForwardDynamics(q, qdot, tau, data.get(), &b);
    ChainDynamics::AllowAvx2(true);
    ASSERT_EQ(std::memcmp(a.data(), b.data(), sizeof(double) * n), 0) << "sample " << sample;
  }
}

TEST(ForwardDynamics, Avx2BuildEqualsThePortableBuild) {
  ChainDynamics::AllowAvx2(true);
  if (!ChainDynamics::UsesAvx2()) GTEST_SKIP() << "this CPU has no AVX2";
  ExpectAvx2EqualsPortable(RobotModel(LoadRobotDescription(BuiltinRobotPath())), 9);
  ExpectAvx2EqualsPortable(RobotModel(ParseRobotDescription("tree.yaml", test::kTree)), 10);
  const std::string robots = APVERIFY_SHARED_ROBOTS_DIR;
  const std::string ur = robots + "/example-robot-data/robots/ur_description";
  if (!std::filesystem::is_directory(ur)) return;
  RobotSource s;
  s.path = ur + "/urdf/ur5_robot.urdf";
  s.srdf = ur + "/srdf/ur5.srdf";
  s.package_paths = {robots};
  s.use_ros_package_path = false;
  ExpectAvx2EqualsPortable(RobotModel(LoadRobot(s)), 11);
}

}  // namespace
}  // namespace apverify::model
