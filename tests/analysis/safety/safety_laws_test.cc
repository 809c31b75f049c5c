// The equations of the safety laws one by one (paper eqs. 7-10, 14-17,
// 19-21, 23, mu after 26, and 28), each against numbers worked out by hand.
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "analysis/safety/safety_laws.h"
#include "analysis/safety/safety_module.h"
#include "analysis/safety/safety_params.h"
#include "tests/analysis/safety/hand_system.h"

namespace apverify::analysis {
namespace {

using namespace apverify::analysis::testing;  // NOLINT: the hand systems
using ::testing::ElementsAre;
using ::testing::HasSubstr;

// ===========================================================================
// Individual equations.
// ===========================================================================

// (J_i - J_j)^T e_ij of the hand pair is (0.6, 0.8, 0.6).
TEST(SafetyLaws, DistanceGradientOfHandPair) {
  VectorXd grad(3);
  DistanceGradient(HandPair(0.375), grad);
  ExpectVectorNear(grad, Vec({0.6, 0.8, 0.6}), kTol);
}

// eq. (7): U(0.375) = 10/2 * (1 - 0.375)^2 = 5 * 0.390625 = 1.953125; 0 at and beyond d0.
TEST(SafetyLaws, Eq7SpringPotential) {
  EXPECT_DOUBLE_EQ(SpringPotential(0.375, 1.0, 10.0), 1.953125);
  EXPECT_DOUBLE_EQ(SpringPotential(0.0, 1.0, 10.0), 5.0);
  EXPECT_EQ(SpringPotential(1.0, 1.0, 10.0), 0.0);
  EXPECT_EQ(SpringPotential(1.2, 1.0, 10.0), 0.0);
}

// eq. (8): alpha (d0 - d) grad = 10 * 0.625 * (0.6, 0.8, 0.6) = (3.75, 5, 3.75), added; nothing beyond d0.
TEST(SafetyLaws, Eq8ApPotentialForce) {
  VectorXd out = Vec({1, 1, 1});
  AddApPotentialForce(HandPair(0.375), 1.0, 10.0, out);
  ExpectVectorNear(out, Vec({4.75, 6.0, 4.75}), kTol);
  AddApPotentialForce(HandPair(1.01), 1.0, 10.0, out);
  ExpectVectorNear(out, Vec({4.75, 6.0, 4.75}), 0.0);
}

// eqs. (9)-(10): point dampers along e at both closest points, factor kappa (1 - d/d0).
TEST(SafetyLaws, Eq9Eq10ApDamping) {
  // factor = 2 * (1 - 0.375) = 1.25; qdot = (0.5, -0.5, 0.25).
  // J_ij qdot = (0.5, -0.5, 0), e_ij . J_ij qdot = 0.3 - 0.4 = -0.1
  //   F_D,ij = -1.25 * (-0.1) e_ij = 0.125 e_ij = (0.075, 0.1, 0)
  //   J_ij^T F_D,ij = (0.075, 0.1, 0).
  // J_ji qdot = (-0.25, 0, 0.25), e_ji . J_ji qdot = -(0.6 * -0.25) = 0.15
  //   F_D,ji = -1.25 * 0.15 e_ji = 0.1875 e_ij = (0.1125, 0.15, 0)
  //   J_ji^T F_D,ji = (0, 0, -1 * 0.1125) = (0, 0, -0.1125).
  // Sum: (0.075, 0.1, -0.1125).
  VectorXd out = VectorXd::Zero(3);
  AddApDamping(HandPair(0.375), kQdotA, 1.0, 2.0, out);
  ExpectVectorNear(out, Vec({0.075, 0.1, -0.1125}), kTol);
  // Dissipative: qdot . f_D = 0.0375 - 0.05 - 0.028125 = -0.040625 < 0.
  EXPECT_NEAR(kQdotA.dot(out), -0.040625, kTol);
  // No contribution beyond d0.
  VectorXd far = VectorXd::Zero(3);
  AddApDamping(HandPair(1.2), kQdotA, 1.0, 2.0, far);
  EXPECT_EQ(far.norm(), 0.0);
}

// eq. (14): V_A = max{0, alpha (d0 - d*)}: 10 * 0.625 = 6.25; 10 at contact; 0 beyond d0.
TEST(SafetyLaws, Eq14ApPlusPotential) {
  EXPECT_DOUBLE_EQ(ApPlusPotential(0.375, 1.0, 10.0), 6.25);
  EXPECT_DOUBLE_EQ(ApPlusPotential(0.0, 1.0, 10.0), 10.0);
  EXPECT_EQ(ApPlusPotential(1.5, 1.0, 10.0), 0.0);
  EXPECT_EQ(ApPlusPotential(std::numeric_limits<double>::infinity(), 1, 10), 0.0);
}

// eq. (15): f_A = alpha grad = 10 (0.6, 0.8, 0.6) = (6, 8, 6) for d* <= d0; 0 beyond.
TEST(SafetyLaws, Eq15ApPlusPotentialForce) {
  const VectorXd grad = Vec({0.6, 0.8, 0.6});
  VectorXd out(3);
  ApPlusPotentialForce(grad, 0.375, 1.0, 10.0, out);
  ExpectVectorNear(out, Vec({6, 8, 6}), kTol);
  ApPlusPotentialForce(grad, 1.0, 1.0, 10.0, out);  // d* = d0 included
  ExpectVectorNear(out, Vec({6, 8, 6}), kTol);
  ApPlusPotentialForce(grad, 1.001, 1.0, 10.0, out);
  EXPECT_EQ(out.norm(), 0.0);
}

// eq. (16): d*_dot = grad . qdot = 0.05, omega_A = 1 - 10 * 0.05 = 0.5; clamps to [0, 1].
TEST(SafetyLaws, Eq16OmegaA) {
  VectorXd grad(3);
  DistanceGradient(HandPair(0.375), grad);
  EXPECT_NEAR(grad.dot(kQdotA), 0.05, kTol);  // 0.3 - 0.4 + 0.15
  EXPECT_DOUBLE_EQ(OmegaA(0.05, 10.0), 0.5);
  EXPECT_EQ(OmegaA(-0.2, 10.0), 1.0);  // 1 + 2 = 3 -> 1 (approaching)
  EXPECT_EQ(OmegaA(0.0, 10.0), 1.0);
  EXPECT_EQ(OmegaA(0.1, 10.0), 0.0);   // separating at exactly 1/epsilon
  EXPECT_EQ(OmegaA(0.2, 10.0), 0.0);   // 1 - 2 = -1 -> 0
}

// eq. (17): f_D = -kappa (J_1^T J_1 + J_2^T J_2) qdot = -2 (0.5, -0.5, 0.5) = (-1, 1, -1).
TEST(SafetyLaws, Eq17ApPlusDamping) {
  // J_1 qdot = (0.5, -0.5, 0) -> J_1^T (.) = (0.5, -0.5, 0).
  // J_2 qdot = (-0.25, 0, 0.25) -> J_2^T (.) = (0, 0, 0.25 + 0.25) = (0, 0, 0.5).
  VectorXd out(3);
  ApPlusDamping(HandPair(0.375), kQdotA, 2.0, out);
  ExpectVectorNear(out, Vec({-1, 1, -1}), kTol);
}

// eq. (19): lambda_E = max{0, (8 - E_A) / (8 - 6)}: 7.03125 -> 0.484375, 5 -> 1.5, 9 -> 0.
TEST(SafetyLaws, Eq19LambdaE) {
  EXPECT_DOUBLE_EQ(LambdaE(7.03125, 6.0, 8.0), 0.484375);
  EXPECT_DOUBLE_EQ(LambdaE(5.0, 6.0, 8.0), 1.5);
  EXPECT_DOUBLE_EQ(LambdaE(6.0, 6.0, 8.0), 1.0);
  EXPECT_EQ(LambdaE(8.0, 6.0, 8.0), 0.0);
  EXPECT_EQ(LambdaE(9.0, 6.0, 8.0), 0.0);
}

// eq. (20): lambda_D = max{0, 1 - lambda_E}: 0.484375 -> 0.515625, 1.5 -> 0.
TEST(SafetyLaws, Eq20LambdaD) {
  EXPECT_DOUBLE_EQ(LambdaD(0.484375), 0.515625);
  EXPECT_EQ(LambdaD(1.5), 0.0);
  EXPECT_EQ(LambdaD(0.0), 1.0);
}

// eq. (21): lambda_A = max{0, 1 - gamma lambda_E}, gamma = 2: 0.484375 -> 0.03125, 0.6 -> 0.
TEST(SafetyLaws, Eq21LambdaA) {
  EXPECT_DOUBLE_EQ(LambdaA(0.484375, 2.0), 0.03125);  // 1 - 0.96875
  EXPECT_EQ(LambdaA(0.6, 2.0), 0.0);                  // 1 - 1.2 < 0
  EXPECT_EQ(LambdaA(0.0, 8.0), 1.0);
  EXPECT_DOUBLE_EQ(LambdaA(0.0625, 8.0), 0.5);        // 1 - 0.5
}

// eq. (23): lambda_d = max{0, (d* - 0.25) / (0.5 - 0.25)}: 0.375 -> 0.5, 0.2 -> 0, 0.5 -> 1.
TEST(SafetyLaws, Eq23LambdaDist) {
  EXPECT_DOUBLE_EQ(LambdaDist(0.375, 0.5, 0.25), 0.5);
  EXPECT_EQ(LambdaDist(0.2, 0.5, 0.25), 0.0);
  EXPECT_EQ(LambdaDist(0.25, 0.5, 0.25), 0.0);
  EXPECT_DOUBLE_EQ(LambdaDist(0.5, 0.5, 0.25), 1.0);
}

// Closed form after eq. (26): mu = max{0, (a_c - lambda_d a_max) / |grad|^2} = (2.2 - 0.5) / 1.36 = 1.25.
TEST(SafetyLaws, Eq26Mu) {
  EXPECT_NEAR(Mu(2.2, 0.5, 1.0, 1.36), 1.25, kTol);
  EXPECT_EQ(Mu(0.3, 0.5, 1.0, 1.36), 0.0);   // already below the bound
  EXPECT_EQ(Mu(-2.2, 0.0, 1.0, 1.36), 0.0);  // moving apart
  EXPECT_EQ(Mu(0.0, 0.0, 1.0, 0.0), 0.0);    // grad = 0: no 0/0
}

// eq. (28): nu = min{1, lambda_E f_max / |f'_o|} = 1.9375 / sqrt(5.8125); 1 if within; 1 for |f'_o| = 0.
TEST(SafetyLaws, Eq28Nu) {
  EXPECT_DOUBLE_EQ(Nu(0.484375, 4.0, std::sqrt(5.8125)),
                   1.9375 / std::sqrt(5.8125));
  EXPECT_EQ(Nu(0.484375, 4.0, 1.0), 1.0);
  EXPECT_EQ(Nu(0.0, 4.0, 0.0), 1.0);  // 0 <= 0: no 0/0
  EXPECT_EQ(Nu(0.0, 4.0, 3.0), 0.0);  // E_A >= E_A_max: f_o^L = 0
}

}  // namespace
}  // namespace apverify::analysis
