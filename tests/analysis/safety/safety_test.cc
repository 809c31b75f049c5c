// Tests of the safety laws AP (paper sec. 2.3) and AP+ (paper sec. 3):
// each equation against hand-computed numbers, the modules end to end, the
// zones, the parameter rules, the energy-dissipation invariant and the
// allocation-free Compute().

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/support/counting_allocator.h"

#include "analysis/safety/safety_laws.h"
#include "analysis/safety/safety_module.h"
#include "analysis/safety/safety_params.h"
#include "model/proximity.h"

namespace apverify::analysis {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;

constexpr double kTol = 1e-12;

using apverify::testing::CountAllocations;

void ExpectVectorNear(const VectorXd& actual, const VectorXd& expected,
                      double tol) {
  ASSERT_EQ(actual.size(), expected.size());
  for (Eigen::Index k = 0; k < actual.size(); ++k) {
    EXPECT_NEAR(actual[k], expected[k], tol) << "entry " << k;
  }
}

VectorXd Vec(std::initializer_list<double> values) {
  VectorXd v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index k = 0;
  for (double x : values) v[k++] = x;
  return v;
}

// ---------------------------------------------------------------------------
// The hand-computed 3-DOF system used throughout.
//   M = diag(2, 4, 1), g = (1, 2, 0).
//   Closest pair (bodies 1, 2): e_ij = (0.6, 0.8, 0),
//     J_i = [1 0 0; 0 1 0; 0 0 0]   (p_ij moves along x with q1, y with q2),
//     J_j = [0 0 -1; 0 0 0; 0 0 1]  (p_ji moves along (-1, 0, 1) with q3).
//   grad = (J_i - J_j)^T e_ij: column k of J_i - J_j = [1 0 1; 0 1 0; 0 0 -1]
//     dotted with e: (0.6, 0.8, 0.6 - 0) = (0.6, 0.8, 0.6), |grad|^2 = 1.36.
// ---------------------------------------------------------------------------
model::PairProximity HandPair(double d) {
  model::PairProximity pair;
  pair.body_i = 1;
  pair.body_j = 2;
  pair.distance = d;
  pair.e_ij = Vector3d(0.6, 0.8, 0.0);
  pair.p_Wj = Vector3d::Zero();
  pair.p_Wi = d * pair.e_ij;
  pair.J_i = Eigen::Matrix3Xd::Zero(3, 3);
  pair.J_i(0, 0) = 1.0;
  pair.J_i(1, 1) = 1.0;
  pair.J_j = Eigen::Matrix3Xd::Zero(3, 3);
  pair.J_j(0, 2) = -1.0;
  pair.J_j(2, 2) = 1.0;
  return pair;
}

struct System {
  VectorXd q, qdot, f_o, g;
  MatrixXd M;
  model::Proximity prox;
  SafetyInput Input() const { return SafetyInput{q, qdot, f_o, M, g, prox}; }
};

// qdot_a = (0.5, -0.5, 0.25): T = 1/2 (2*0.25 + 4*0.25 + 1*0.0625) = 0.78125,
//   d*_dot = grad . qdot = 0.3 - 0.4 + 0.15 = 0.05.
// f_o = (-1, 0, -2): f~_o = f_o - g = (-2, -2, -2).
System HandSystem(double d, const VectorXd& qdot,
                  const VectorXd& f_o = Vec({-1, 0, -2})) {
  System s;
  s.q = VectorXd::Zero(3);
  s.qdot = qdot;
  s.f_o = f_o;
  s.g = Vec({1, 2, 0});
  s.M = Vec({2, 4, 1}).asDiagonal();
  s.prox.closest = HandPair(d);
  s.prox.within = {s.prox.closest};
  s.prox.num_within = 1;
  return s;
}

const VectorXd kQdotA = Vec({0.5, -0.5, 0.25});
const VectorXd kQdotB = Vec({1.0, -1.0, 0.5});  // 2 qdot_a: T = 3.125

// Round-number AP+ parameters for the hand cases (V_c_hat = 10 J).
ApPlusParams HandApPlus() {
  ApPlusParams p;
  p.d0 = 1.0;
  p.d_start = 0.5;
  p.d_end = 0.25;
  p.alpha = 10.0;
  p.kappa = 2.0;
  p.epsilon = 10.0;
  p.E_A_trans = 6.0;
  p.E_A_max = 8.0;
  p.a_max = 1.0;
  p.f_max = 4.0;
  p.gamma = 2.0;
  return p;
}

ApParams HandAp() {
  ApParams p;
  p.d0 = 1.0;
  p.alpha = 10.0;
  p.kappa = 2.0;
  return p;
}

std::unique_ptr<SafetyModule> MakeApPlus(const ApPlusParams& p, int n = 3) {
  SafetyParams params;
  params.ap_plus = p;
  return MakeSafetyModule(Method::kApPlus, params, n);
}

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

// ===========================================================================
// AP+ end to end (eqs. 14-28) on the hand system.
// ===========================================================================

// Transitional zone with both limiting stages: every intermediate and f by hand.
TEST(ApPlus, HandTransitionalWithBothLimitingStages) {
  // d* = 0.375, qdot_a, f_o = (-1, 0, -2), hand parameters.
  // V_A = 6.25 (14); T = 0.78125; E_A = 7.03125 in [6, 8] -> transitional.
  // lambda_E = 0.484375 (19), lambda_D = 0.515625 (20), lambda_A = 0.03125 (21).
  // d*_dot = 0.05, omega_A = 0.5 (16). f_A = (6, 8, 6) (15). f_D = (-1, 1, -1) (17).
  // Stage 1 (d* = 0.375 <= 0.5): lambda_d = 0.5 (23); f~_o = (-2, -2, -2);
  //   qddot_o = M^-1 f~_o = (-1, -0.5, -2) (24);
  //   a_c = -grad . qddot_o = 0.6 + 0.4 + 1.2 = 2.2; mu = (2.2 - 0.5)/1.36 = 1.25;
  //   qddot'_o = qddot_o + 1.25 grad = (-0.25, 0.5, -1.25) (25);
  //   f'_o = M qddot'_o = (-0.5, 2, -1.25) (27), |f'_o|^2 = 0.25 + 4 + 1.5625 = 5.8125.
  // Stage 2 (E_A >= 6): lambda_E f_max = 1.9375 < |f'_o| -> nu = 1.9375/sqrt(5.8125) (28).
  // eq. (22): f = nu f'_o + g + 0.03125*0.5 f_A + 0.515625 f_D
  //   = nu (-0.5, 2, -1.25) + (1, 2, 0) + (0.09375, 0.125, 0.09375)
  //     + (-0.515625, 0.515625, -0.515625)
  //   = nu (-0.5, 2, -1.25) + (0.578125, 2.640625, -0.421875).
  const System s = HandSystem(0.375, kQdotA);
  auto module = MakeApPlus(HandApPlus());
  VectorXd f;
  SafetyDiagnostics diag;
  module->Compute(s.Input(), &f, &diag);
  const double nu = 1.9375 / std::sqrt(5.8125);
  ExpectVectorNear(f,
                   nu * Vec({-0.5, 2, -1.25}) + Vec({0.578125, 2.640625, -0.421875}),
                   kTol);
  EXPECT_EQ(diag.body_i, 1);
  EXPECT_EQ(diag.body_j, 2);
  EXPECT_EQ(diag.d_star, 0.375);
  EXPECT_EQ(diag.num_pairs, 1);
  EXPECT_NEAR(diag.V_A, 6.25, kTol);
  EXPECT_NEAR(diag.T, 0.78125, kTol);
  EXPECT_NEAR(diag.E_A, 7.03125, kTol);
  EXPECT_NEAR(diag.V_c_hat, 10.0, kTol);
  EXPECT_NEAR(diag.lambda_E, 0.484375, kTol);
  EXPECT_NEAR(diag.lambda_D, 0.515625, kTol);
  EXPECT_NEAR(diag.lambda_A, 0.03125, kTol);
  EXPECT_NEAR(diag.d_star_dot, 0.05, kTol);
  EXPECT_NEAR(diag.omega_A, 0.5, 1e-11);
  EXPECT_NEAR(diag.lambda_d, 0.5, kTol);
  EXPECT_NEAR(diag.a_c, 2.2, kTol);
  EXPECT_NEAR(diag.mu, 1.25, kTol);
  EXPECT_NEAR(diag.nu, nu, kTol);
  EXPECT_NEAR(diag.f_o_L_norm, 1.9375, kTol);  // = lambda_E f_max (18)
  EXPECT_EQ(diag.zone, Zone::kTransitional);
  EXPECT_TRUE(diag.acceleration_limited);
  EXPECT_TRUE(diag.norm_limited);
  // E_A_dot = qdot . (f - g - f_A).
  const VectorXd f_A = Vec({6, 8, 6});
  EXPECT_NEAR(diag.E_A_dot, kQdotA.dot(f - s.g - f_A), kTol);
}

// Limited-acceleration zone (E_A < E_A_trans, d* <= d_start): only stage 1 acts, f = f'_o + g.
TEST(ApPlus, HandLimitedAccelerationOnly) {
  // E_A_trans = 7.5, E_A_max = 9.5: E_A = 7.03125 < 7.5, lambda_E = 1.234375 > 1,
  // so lambda_A = lambda_D = 0 and no norm limit. From the case above
  // f = f'_o + g = (-0.5, 2, -1.25) + (1, 2, 0) = (0.5, 4, -1.25).
  ApPlusParams p = HandApPlus();
  p.E_A_trans = 7.5;
  p.E_A_max = 9.5;
  const System s = HandSystem(0.375, kQdotA);
  VectorXd f;
  SafetyDiagnostics diag;
  MakeApPlus(p)->Compute(s.Input(), &f, &diag);
  ExpectVectorNear(f, Vec({0.5, 4, -1.25}), kTol);
  EXPECT_EQ(diag.zone, Zone::kLimitedAcceleration);
  EXPECT_NEAR(diag.lambda_E, 1.234375, kTol);
  EXPECT_EQ(diag.lambda_A, 0.0);
  EXPECT_EQ(diag.lambda_D, 0.0);
  EXPECT_EQ(diag.nu, 1.0);
  EXPECT_FALSE(diag.norm_limited);
  // eq. (26) holds with equality: -grad^T M^-1 (f - g) = lambda_d a_max = 0.5.
  const VectorXd qddot = s.M.llt().solve(f - s.g);
  EXPECT_NEAR(-Vec({0.6, 0.8, 0.6}).dot(qddot), 0.5, kTol);
}

// Avoidance zone (E_A > E_A_max): f_o^L = 0, f = g + omega_A f_A + f_D with omega_A = 0 here.
TEST(ApPlus, HandAvoidance) {
  // qdot_b = (1, -1, 0.5): T = 3.125, E_A = 9.375 > 8 -> lambda_E = 0,
  // lambda_D = lambda_A = 1; d*_dot = 0.1 -> omega_A = 1 - 1 = 0;
  // f_D = -2 (1, -1, 1) = (-2, 2, -2). f = (1, 2, 0) + (-2, 2, -2) = (-1, 4, -2).
  // dE_A/dt = qdot . (f - g - f_A) = (1, -1, 0.5) . (-8, -6, -8) = -8 + 6 - 4 = -6.
  const System s = HandSystem(0.375, kQdotB);
  VectorXd f;
  SafetyDiagnostics diag;
  MakeApPlus(HandApPlus())->Compute(s.Input(), &f, &diag);
  ExpectVectorNear(f, Vec({-1, 4, -2}), kTol);
  EXPECT_EQ(diag.zone, Zone::kAvoidance);
  EXPECT_NEAR(diag.E_A, 9.375, kTol);
  EXPECT_EQ(diag.lambda_E, 0.0);
  EXPECT_EQ(diag.lambda_D, 1.0);
  EXPECT_EQ(diag.lambda_A, 1.0);
  EXPECT_NEAR(diag.omega_A, 0.0, 1e-12);
  EXPECT_EQ(diag.nu, 0.0);
  EXPECT_EQ(diag.f_o_L_norm, 0.0);
  EXPECT_NEAR(diag.E_A_dot, -6.0, kTol);
}

// At E_A = E_A_max exactly (lambda_E = 0) f_o^L = 0 already: f = g + f_D = (1, 2, -4).
TEST(ApPlus, HandAtEnergyCeilingNominalIsCut) {
  // d* = 0.25: V_A = 7.5; qdot = (0, 0, 1): T = 0.5; E_A = 8 = E_A_max (transitional).
  // d*_dot = 0.6 -> omega_A = 0; J_2 qdot = (-1, 0, 1), J_2^T (.) = (0, 0, 2),
  // f_D = -2 (0, 0, 2) = (0, 0, -4); f = g + f_D = (1, 2, -4).
  const System s = HandSystem(0.25, Vec({0, 0, 1}));
  VectorXd f;
  SafetyDiagnostics diag;
  MakeApPlus(HandApPlus())->Compute(s.Input(), &f, &diag);
  EXPECT_EQ(diag.E_A, 8.0);
  EXPECT_EQ(diag.zone, Zone::kTransitional);
  EXPECT_EQ(diag.f_o_L_norm, 0.0);
  ExpectVectorNear(f, Vec({1, 2, -4}), kTol);
}

// Nominal zone: far (d* > d_start) and slow (E_A < E_A_trans) -> f == f_o bit for bit.
TEST(ApPlus, HandNominalPassesUnchanged) {
  // d* = 0.8: V_A = 2, E_A = 2.78125 < 6; lambda_E = 2.609375 > 1 -> lambda_A = lambda_D = 0.
  const System s = HandSystem(0.8, kQdotA, Vec({3.5, -7.25, 11}));
  VectorXd f;
  SafetyDiagnostics diag;
  MakeApPlus(HandApPlus())->Compute(s.Input(), &f, &diag);
  EXPECT_EQ(f, s.f_o);
  EXPECT_EQ(diag.zone, Zone::kNominal);
  EXPECT_NEAR(diag.lambda_E, 2.609375, kTol);
  EXPECT_FALSE(diag.acceleration_limited);
  EXPECT_FALSE(diag.norm_limited);
  EXPECT_NEAR(diag.f_o_L_norm, (s.f_o - s.g).norm(), kTol);
}

// Table 1 defaults: d* = 0.5 m, slow -> V_A = 3000 J < 4800 J, f == f_o.
TEST(ApPlus, TableOneDefaultsPassNominalWhenFarAndSlow) {
  const System s = HandSystem(0.5, kQdotA, Vec({1200, -300, 45}));
  VectorXd f;
  SafetyDiagnostics diag;
  MakeApPlus(ApPlusParams{})->Compute(s.Input(), &f, &diag);
  EXPECT_EQ(f, s.f_o);
  EXPECT_NEAR(diag.V_A, 3000.0, 1e-9);
  EXPECT_EQ(diag.zone, Zone::kNominal);
  EXPECT_NEAR(diag.V_c_hat, 8000.0, 1e-9);
}

// Ablation switches change exactly their term of eq. (22) in the hand transitional case.
TEST(ApPlus, HandAblations) {
  const System s = HandSystem(0.375, kQdotA);
  VectorXd f_ref, f;
  MakeApPlus(HandApPlus())->Compute(s.Input(), &f_ref, nullptr);

  // hold_omega_one: lambda_A (1 - 0.5) f_A = 0.015625 (6, 8, 6) more.
  ApPlusParams p = HandApPlus();
  p.hold_omega_one = true;
  SafetyDiagnostics diag;
  MakeApPlus(p)->Compute(s.Input(), &f, &diag);
  EXPECT_EQ(diag.omega_A, 1.0);
  ExpectVectorNear(f - f_ref, Vec({0.09375, 0.125, 0.09375}), kTol);

  // enable_damping = false: minus lambda_D f_D = -0.515625 (-1, 1, -1).
  p = HandApPlus();
  p.enable_damping = false;
  MakeApPlus(p)->Compute(s.Input(), &f, nullptr);
  ExpectVectorNear(f - f_ref, Vec({0.515625, -0.515625, 0.515625}), kTol);

  // enable_limiting = false: f_o^L = f~_o, f = f_o + lambda_A omega_A f_A + lambda_D f_D
  //   = (-1, 0, -2) + (0.09375, 0.125, 0.09375) + (-0.515625, 0.515625, -0.515625).
  p = HandApPlus();
  p.enable_limiting = false;
  MakeApPlus(p)->Compute(s.Input(), &f, &diag);
  ExpectVectorNear(f, Vec({-1.421875, 0.640625, -2.421875}), kTol);
  EXPECT_EQ(diag.mu, 0.0);
  EXPECT_EQ(diag.nu, 1.0);
  EXPECT_FALSE(diag.acceleration_limited);
  EXPECT_FALSE(diag.norm_limited);
}

// Without any collision pair (body_i < 0) d* = +inf: slow motion passes f_o unchanged.
TEST(ApPlus, NoPairMeansInfiniteDistance) {
  System s = HandSystem(0.375, kQdotA);
  s.prox.closest = model::PairProximity{};
  s.prox.within.clear();
  s.prox.num_within = 0;
  VectorXd f;
  SafetyDiagnostics diag;
  MakeApPlus(HandApPlus())->Compute(s.Input(), &f, &diag);
  EXPECT_EQ(f, s.f_o);
  EXPECT_EQ(diag.d_star, std::numeric_limits<double>::infinity());
  EXPECT_EQ(diag.V_A, 0.0);
  EXPECT_EQ(diag.num_pairs, 0);
}

// A pair with zero e_ij (contact) gives grad = 0: no NaN from mu's 0/0.
TEST(ApPlus, ContactWithZeroNormalStaysFinite) {
  System s = HandSystem(0.0, kQdotA);
  s.prox.closest.e_ij.setZero();
  VectorXd f;
  SafetyDiagnostics diag;
  MakeApPlus(HandApPlus())->Compute(s.Input(), &f, &diag);
  EXPECT_TRUE(f.allFinite());
  EXPECT_EQ(diag.mu, 0.0);
  EXPECT_EQ(diag.zone, Zone::kAvoidance);  // V_A = 10 > 8
}

// Wrong input sizes are rejected with a message naming the input.
TEST(ApPlus, RejectsWrongSizes) {
  System s = HandSystem(0.375, kQdotA);
  auto module = MakeApPlus(HandApPlus());
  VectorXd f;
  s.qdot = VectorXd::Zero(2);
  EXPECT_THROW(
      {
        try {
          module->Compute(s.Input(), &f, nullptr);
        } catch (const std::invalid_argument& e) {
          EXPECT_THAT(e.what(), HasSubstr("qdot"));
          throw;
        }
      },
      std::invalid_argument);
  s = HandSystem(0.375, kQdotA);
  s.prox.closest.J_j = Eigen::Matrix3Xd::Zero(3, 2);
  EXPECT_THROW(module->Compute(s.Input(), &f, nullptr), std::invalid_argument);
  s = HandSystem(0.375, kQdotA);
  s.M(0, 0) = -1.0;  // not positive definite, stage 1 needs M^-1
  EXPECT_THROW(module->Compute(s.Input(), &f, nullptr), std::invalid_argument);
}

// ===========================================================================
// ap+switch (eq. 13), AP (eqs. 6-10), none.
// ===========================================================================

// eq. (13): f = f_o for E_A <= E_A_max, else g + f_A + f_D = (1,2,0) + (6,8,6) + (-2,2,-2) = (5,12,4).
TEST(ApPlusSwitch, HandBothBranches) {
  SafetyParams params;
  params.ap_plus = HandApPlus();
  auto module = MakeSafetyModule(Method::kApPlusSwitch, params, 3);
  EXPECT_STREQ(module->name(), "ap+switch");
  VectorXd f;
  SafetyDiagnostics diag;
  const System slow = HandSystem(0.375, kQdotA);  // E_A = 7.03125 <= 8
  module->Compute(slow.Input(), &f, &diag);
  EXPECT_EQ(f, slow.f_o);
  EXPECT_EQ(diag.zone, Zone::kNominal);
  const System fast = HandSystem(0.375, kQdotB);  // E_A = 9.375 > 8
  module->Compute(fast.Input(), &f, &diag);
  ExpectVectorNear(f, Vec({5, 12, 4}), kTol);
  EXPECT_EQ(diag.zone, Zone::kAvoidance);
  EXPECT_EQ(diag.f_o_L_norm, 0.0);
  // dE_A/dt = qdot . f_D = (1, -1, 0.5) . (-2, 2, -2) = -5.
  EXPECT_NEAR(diag.E_A_dot, -5.0, kTol);
}

// AP, eqs. (6)-(10): two pairs within d0 summed, a third beyond d0 ignored.
TEST(Ap, HandTwoPairsPlusOneBeyondRange) {
  // Pair A = hand pair at d = 0.375: U = 1.953125, f_A = (3.75, 5, 3.75),
  //   f_D = (0.075, 0.1, -0.1125) (see Eq9Eq10ApDamping).
  // Pair B (bodies 2, 3) at d = 0.5, e = (0, 0, 1), J_i = [0 0 0; 0 0 0; 0 1 0], J_j = 0:
  //   U = 5 * 0.25 = 1.25; grad = (0, 1, 0); f_A = 10 * 0.5 * (0, 1, 0) = (0, 5, 0);
  //   factor = 2 * 0.5 = 1; e . J_i qdot = qdot_2 = -0.5; F = 0.5 e; J_i^T F = (0, 0.5, 0).
  // Pair C at d = 1.2 > d0: nothing.
  // V_A = 3.203125; f = f_o + (3.75, 10, 3.75) + (0.075, 0.6, -0.1125)
  //   = (-1, 0, -2) + (3.825, 10.6, 3.6375) = (2.825, 10.6, 1.6375).
  System s = HandSystem(0.375, kQdotA);
  model::PairProximity b;
  b.body_i = 2;
  b.body_j = 3;
  b.distance = 0.5;
  b.e_ij = Vector3d(0, 0, 1);
  b.J_i = Eigen::Matrix3Xd::Zero(3, 3);
  b.J_i(2, 1) = 1.0;
  b.J_j = Eigen::Matrix3Xd::Zero(3, 3);
  model::PairProximity c = HandPair(1.2);
  c.body_i = 0;
  s.prox.within = {s.prox.closest, b, c};
  s.prox.num_within = 3;
  SafetyParams params;
  params.ap = HandAp();
  auto module = MakeSafetyModule(Method::kAp, params, 3);
  EXPECT_STREQ(module->name(), "ap");
  EXPECT_EQ(module->ProximityCutoff(), 1.0);
  EXPECT_DOUBLE_EQ(module->energy_bound(), 5.0);  // 10 * 1^2 / 2
  VectorXd f;
  SafetyDiagnostics diag;
  module->Compute(s.Input(), &f, &diag);
  ExpectVectorNear(f, Vec({2.825, 10.6, 1.6375}), kTol);
  EXPECT_EQ(diag.num_pairs, 2);
  EXPECT_NEAR(diag.V_A, 3.203125, kTol);
  EXPECT_NEAR(diag.E_A, 0.78125 + 3.203125, kTol);
  EXPECT_DOUBLE_EQ(diag.V_c_hat, 5.0);
  EXPECT_EQ(diag.zone, Zone::kNotApplicable);
  EXPECT_TRUE(std::isnan(diag.lambda_E));
  // dE_A/dt = qdot . (f_o - g + f_D) = (0.5, -0.5, 0.25) . (-1.925, -1.4, -2.1125).
  EXPECT_NEAR(diag.E_A_dot, kQdotA.dot(Vec({-1.925, -1.4, -2.1125})), kTol);

  // Ablation: without damping f = f_o + f_A = (2.75, 10, 1.75).
  params.ap.enable_damping = false;
  MakeSafetyModule(Method::kAp, params, 3)->Compute(s.Input(), &f, nullptr);
  ExpectVectorNear(f, Vec({2.75, 10, 1.75}), kTol);
}

// Method "none" passes f_o through and asks for no pairs.
TEST(PassThrough, ReturnsNominal) {
  auto module = MakeSafetyModule(Method::kNone, SafetyParams{}, 3);
  const System s = HandSystem(0.01, kQdotB);
  VectorXd f;
  SafetyDiagnostics diag;
  module->Compute(s.Input(), &f, &diag);
  EXPECT_EQ(f, s.f_o);
  EXPECT_STREQ(module->name(), "none");
  EXPECT_EQ(module->ProximityCutoff(), 0.0);
  EXPECT_EQ(diag.d_star, 0.01);
  EXPECT_NEAR(diag.T, 3.125, kTol);
}

// ===========================================================================
// Zones, parameters, methods.
// ===========================================================================

// Zone boundaries with Table 1 (E_A_trans = 4800, E_A_max = 6800, d_start = 0.2), and ToString.
TEST(Zones, ClassificationBoundaries) {
  const ApPlusParams p;
  EXPECT_EQ(ClassifyZone(0.5, 1000.0, p), Zone::kNominal);
  EXPECT_EQ(ClassifyZone(0.21, 4799.0, p), Zone::kNominal);
  EXPECT_EQ(ClassifyZone(0.2, 4799.0, p), Zone::kLimitedAcceleration);  // d* = d_start
  EXPECT_EQ(ClassifyZone(0.5, 4800.0, p), Zone::kTransitional);  // E_A = E_A_trans
  EXPECT_EQ(ClassifyZone(0.1, 6800.0, p), Zone::kTransitional);  // E_A = E_A_max
  EXPECT_EQ(ClassifyZone(0.1, 6000.0, p), Zone::kTransitional);  // energy first
  EXPECT_EQ(ClassifyZone(0.5, 6800.5, p), Zone::kAvoidance);
  EXPECT_STREQ(ToString(Zone::kNominal), "nominal");
  EXPECT_STREQ(ToString(Zone::kLimitedAcceleration), "limited-acceleration");
  EXPECT_STREQ(ToString(Zone::kTransitional), "transitional");
  EXPECT_STREQ(ToString(Zone::kAvoidance), "avoidance");
  EXPECT_STREQ(ToString(Zone::kNotApplicable), "n/a");
}

// With Table 1, V_A(d_start) = 6000 J > E_A_trans, so the limited-acceleration zone is empty.
TEST(Zones, TableOneHasNoPureLimitedAccelerationZone) {
  const ApPlusParams p;
  for (double d = 0.0; d <= p.d_start; d += 0.001) {
    for (double T = 0.0; T < 2000.0; T += 50.0) {
      const double E_A = ApPlusPotential(d, p.d0, p.alpha) + T;
      EXPECT_NE(ClassifyZone(d, E_A, p), Zone::kLimitedAcceleration)
          << "d*=" << d << " T=" << T;
    }
  }
}

// Table 1 defaults validate cleanly, without warnings, and give V_c_hat = 8000 J for both methods.
TEST(Params, TableOneDefaults) {
  const SafetyParams params;
  EXPECT_TRUE(params.Validate(Method::kAp).empty());
  EXPECT_TRUE(params.Validate(Method::kApPlus).empty());
  EXPECT_TRUE(params.Warnings(Method::kApPlus).empty());
  EXPECT_EQ(params.ap.d0, 0.8);
  EXPECT_EQ(params.ap.alpha, 25000.0);
  EXPECT_EQ(params.ap.kappa, 10000.0);
  EXPECT_EQ(params.ap_plus.d_start, 0.2);
  EXPECT_EQ(params.ap_plus.d_end, 0.144);
  EXPECT_EQ(params.ap_plus.alpha, 10000.0);
  EXPECT_EQ(params.ap_plus.kappa, 2500.0);
  EXPECT_EQ(params.ap_plus.epsilon, 10.0);
  EXPECT_EQ(params.ap_plus.E_A_trans, 4800.0);
  EXPECT_EQ(params.ap_plus.E_A_max, 6800.0);
  EXPECT_EQ(params.ap_plus.a_max, 5.0);
  EXPECT_EQ(params.ap_plus.f_max, 50000.0);
  EXPECT_EQ(params.ap_plus.gamma, 8.0);
  EXPECT_DOUBLE_EQ(params.ap.VcHat(), 8000.0);       // 25000 * 0.64 / 2
  EXPECT_DOUBLE_EQ(params.ap_plus.VcHat(), 8000.0);  // 10000 * 0.8
}

struct ApPlusRule {
  const char* name;
  void (*mutate)(ApPlusParams*);
  const char* expected;  // the single message
};

class ApPlusRuleTest : public ::testing::TestWithParam<ApPlusRule> {};

// Each AP+ rule, broken alone, yields exactly one message naming field, value and rule.
TEST_P(ApPlusRuleTest, OneMessageNamingTheField) {
  ApPlusParams p;
  GetParam().mutate(&p);
  EXPECT_THAT(p.Validate(), ElementsAre(GetParam().expected));
}

INSTANTIATE_TEST_SUITE_P(
    Params, ApPlusRuleTest,
    ::testing::Values(
        ApPlusRule{"d0", [](ApPlusParams* p) { p->d0 = 0; },
                   "ApPlusParams.d0 = 0 violates d0 > 0"},
        ApPlusRule{"alpha", [](ApPlusParams* p) { p->alpha = -1; },
                   "ApPlusParams.alpha = -1 violates alpha > 0"},
        ApPlusRule{"kappa", [](ApPlusParams* p) { p->kappa = 0; },
                   "ApPlusParams.kappa = 0 violates kappa > 0"},
        ApPlusRule{"epsilon", [](ApPlusParams* p) { p->epsilon = 0; },
                   "ApPlusParams.epsilon = 0 violates epsilon > 0"},
        ApPlusRule{"a_max", [](ApPlusParams* p) { p->a_max = -5; },
                   "ApPlusParams.a_max = -5 violates a_max > 0"},
        ApPlusRule{"f_max", [](ApPlusParams* p) { p->f_max = 0; },
                   "ApPlusParams.f_max = 0 violates f_max > 0"},
        ApPlusRule{"gamma", [](ApPlusParams* p) { p->gamma = 1; },
                   "ApPlusParams.gamma = 1 violates gamma > 1"},
        ApPlusRule{"d_end", [](ApPlusParams* p) { p->d_end = 0; },
                   "ApPlusParams.d_end = 0 violates 0 < d_end < d_start"},
        ApPlusRule{"d_start", [](ApPlusParams* p) { p->d_start = 0.1; },
                   "ApPlusParams.d_start = 0.1 violates 0 < d_end < d_start "
                   "(d_end = 0.144)"},
        ApPlusRule{"E_A_trans", [](ApPlusParams* p) { p->E_A_trans = 0; },
                   "ApPlusParams.E_A_trans = 0 violates 0 < E_A_trans < "
                   "E_A_max"},
        ApPlusRule{"E_A_max", [](ApPlusParams* p) { p->E_A_max = 4800; },
                   "ApPlusParams.E_A_max = 4800 violates 0 < E_A_trans < "
                   "E_A_max (E_A_trans = 4800)"},
        ApPlusRule{"alpha_nan",
                   [](ApPlusParams* p) {
                     p->alpha = std::numeric_limits<double>::quiet_NaN();
                   },
                   "ApPlusParams.alpha = nan violates alpha finite"},
        ApPlusRule{"d0_inf",
                   [](ApPlusParams* p) {
                     p->d0 = std::numeric_limits<double>::infinity();
                   },
                   "ApPlusParams.d0 = inf violates d0 finite"}),
    [](const ::testing::TestParamInfo<ApPlusRule>& info) {
      return std::string(info.param.name);
    });

// Each AP rule (d0, alpha, kappa > 0) gives one message naming the field.
TEST(Params, ApRules) {
  ApParams p;
  p.d0 = -0.1;
  EXPECT_THAT(p.Validate(), ElementsAre("ApParams.d0 = -0.1 violates d0 > 0"));
  p = ApParams{};
  p.alpha = 0;
  EXPECT_THAT(p.Validate(), ElementsAre("ApParams.alpha = 0 violates alpha > 0"));
  p = ApParams{};
  p.kappa = -3;
  EXPECT_THAT(p.Validate(), ElementsAre("ApParams.kappa = -3 violates kappa > 0"));
}

// E_A_max >= V_c_hat = alpha d0 is a loud warning, not an error; the factory still builds it.
TEST(Params, EnergyCeilingAboveBoundIsAWarningOnly) {
  SafetyParams params;
  params.ap_plus.E_A_max = 8000.0;  // = 10000 * 0.8
  EXPECT_TRUE(params.Validate(Method::kApPlus).empty());
  const std::vector<std::string> warnings = WarningTexts(params.Warnings(Method::kApPlus));
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_THAT(warnings[0], HasSubstr("UNSAFE"));
  EXPECT_THAT(warnings[0], HasSubstr("E_A_max = 8000"));
  EXPECT_THAT(warnings[0], HasSubstr("V_c_hat"));
  EXPECT_NO_THROW(MakeSafetyModule(Method::kApPlus, params, 3));
  params.ap_plus.E_A_max = 7999.0;
  EXPECT_TRUE(params.Warnings(Method::kApPlus).empty());
}

// Ablation switches are reported as warnings; ap+switch omits those it does not use.
TEST(Params, AblationWarnings) {
  SafetyParams params;
  params.ap_plus.enable_damping = false;
  params.ap_plus.hold_omega_one = true;
  params.ap_plus.enable_limiting = false;
  EXPECT_EQ(params.Warnings(Method::kApPlus).size(), 3u);
  EXPECT_THAT(WarningTexts(params.Warnings(Method::kApPlusSwitch)),
              ElementsAre(HasSubstr("enable_damping")));
  EXPECT_TRUE(params.Warnings(Method::kAp).empty());
}

// The factory rejects invalid parameters (message names the field) and num_dofs < 1; validates only what the method uses.
TEST(Params, FactoryValidates) {
  SafetyParams params;
  params.ap_plus.gamma = 0.5;
  try {
    MakeSafetyModule(Method::kApPlus, params, 3);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("ApPlusParams.gamma = 0.5 violates gamma > 1"));
  }
  EXPECT_THROW(MakeSafetyModule(Method::kApPlusSwitch, params, 3),
               std::invalid_argument);
  EXPECT_NO_THROW(MakeSafetyModule(Method::kAp, params, 3));
  EXPECT_NO_THROW(MakeSafetyModule(Method::kNone, params, 3));
  EXPECT_THROW(MakeSafetyModule(Method::kNone, SafetyParams{}, 0),
               std::invalid_argument);
}

// Method names round-trip through ToString/ParseMethod; unknown names are rejected.
TEST(Params, MethodNames) {
  for (Method m : {Method::kNone, Method::kAp, Method::kApPlus,
                   Method::kApPlusSwitch}) {
    Method parsed = Method::kNone;
    ASSERT_TRUE(ParseMethod(ToString(m), &parsed)) << ToString(m);
    EXPECT_EQ(parsed, m);
    EXPECT_STREQ(MakeSafetyModule(m, SafetyParams{}, 2)->name(), ToString(m));
  }
  Method m = Method::kAp;
  EXPECT_FALSE(ParseMethod("AP++", &m));
  EXPECT_EQ(m, Method::kAp);
}

// ===========================================================================
// Randomized invariants (seeded).
// ===========================================================================

// A random N-DOF state with one closest pair at distance d (Table 1 scale).
System RandomSystem(std::mt19937_64* rng, int n, double d) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  auto rand_matrix = [&](int rows, int cols, double scale) {
    MatrixXd m(rows, cols);
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) m(r, c) = scale * u(*rng);
    return m;
  };
  System s;
  s.q = rand_matrix(n, 1, 3.0);
  const MatrixXd A = rand_matrix(n, n, 1.0);
  s.M = 500.0 * (A * A.transpose()) + 50.0 * MatrixXd::Identity(n, n);
  s.g = rand_matrix(n, 1, 2e4);
  s.f_o = rand_matrix(n, 1, 1e5);
  s.qdot = rand_matrix(n, 1, 1.0);
  model::PairProximity pair;
  pair.body_i = 3;
  pair.body_j = 0;
  pair.distance = d;
  Vector3d e(normal(*rng), normal(*rng), normal(*rng));
  pair.e_ij = e.normalized();
  pair.J_i = rand_matrix(3, n, 2.0);
  pair.J_j = rand_matrix(3, n, 2.0);
  s.prox.closest = pair;
  s.prox.within = {pair};
  s.prox.num_within = 1;
  return s;
}

// Scales qdot so that T = T_target.
void SetKineticEnergy(System* s, double T_target) {
  const double T = 0.5 * s->qdot.dot(s->M * s->qdot);
  s->qdot *= std::sqrt(T_target / T);
}

class SeededTest : public ::testing::TestWithParam<unsigned> {};

// Sec. 3.4: with E_A > E_A_max, dE_A/dt = qdot^T (f - g - f_A) <= 0 (eq. 3), f_o^L = 0, for f_o = 0 and random f_o.
TEST_P(SeededTest, ApPlusDissipatesAboveEnergyCeiling) {
  const unsigned seed = GetParam();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const ApPlusParams p;  // Table 1
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 2 + trial % 5;
    const double d = p.d0 * (0.001 + 0.998 * u01(rng));
    System s = RandomSystem(&rng, n, d);
    if (trial % 2 == 0) s.f_o.setZero();
    const double V_A = ApPlusPotential(d, p.d0, p.alpha);
    // E_A in (E_A_max, E_A_max + 5000]; for V_A > E_A_max any T > 0 works.
    const double E_target = std::max(p.E_A_max, V_A) + 5000.0 * (1e-6 + u01(rng));
    SetKineticEnergy(&s, E_target - V_A);
    auto module = MakeApPlus(p, n);
    VectorXd f;
    SafetyDiagnostics diag;
    module->Compute(s.Input(), &f, &diag);
    const std::string where = "seed=" + std::to_string(seed) +
                              " trial=" + std::to_string(trial) +
                              " d*=" + std::to_string(d);
    ASSERT_GT(diag.E_A, p.E_A_max) << where;
    EXPECT_EQ(diag.zone, Zone::kAvoidance) << where;
    EXPECT_EQ(diag.f_o_L_norm, 0.0) << where;
    // Independent f_A = -dV_A/dq^T = alpha (J_i - J_j)^T e_ij (eqs. 14-15).
    const VectorXd f_A =
        p.alpha * (s.prox.closest.J_i - s.prox.closest.J_j).transpose() *
        s.prox.closest.e_ij;
    const double E_A_dot = s.qdot.dot(f - s.g - f_A);
    const double scale = s.qdot.norm() * (f.norm() + s.g.norm() + f_A.norm());
    EXPECT_LE(E_A_dot, 1e-12 * scale) << where;
    EXPECT_NEAR(diag.E_A_dot, E_A_dot, 1e-10 * scale) << where;
    // With f_o^L = 0: f = g + omega_A f_A + f_D exactly as eq. (22) with lambda = 1.
    VectorXd f_D(n);
    ApPlusDamping(s.prox.closest, s.qdot, p.kappa, f_D);
    const double omega = OmegaA(s.qdot.dot(f_A) / p.alpha, p.epsilon);
    ExpectVectorNear(f, s.g + omega * f_A + f_D, 1e-9 * (s.g.norm() + f_A.norm() + f_D.norm()));
  }
}

// eq. (13): the switching law also dissipates above E_A_max: dE_A/dt = qdot^T f_D <= 0.
TEST_P(SeededTest, ApPlusSwitchDissipatesAboveEnergyCeiling) {
  const unsigned seed = GetParam();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  SafetyParams params;
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 2 + trial % 5;
    const double d = params.ap_plus.d0 * (0.001 + 0.998 * u01(rng));
    System s = RandomSystem(&rng, n, d);
    const double V_A = ApPlusPotential(d, params.ap_plus.d0, params.ap_plus.alpha);
    SetKineticEnergy(&s, std::max(params.ap_plus.E_A_max, V_A) - V_A +
                             1000.0 * (1e-6 + u01(rng)));
    VectorXd f;
    SafetyDiagnostics diag;
    MakeSafetyModule(Method::kApPlusSwitch, params, n)->Compute(s.Input(), &f, &diag);
    ASSERT_EQ(diag.zone, Zone::kAvoidance) << "seed=" << seed << " trial=" << trial;
    const double scale = s.qdot.norm() * (f.norm() + s.g.norm());
    EXPECT_LE(diag.E_A_dot, 1e-12 * scale) << "seed=" << seed << " trial=" << trial;
  }
}

// The invariant detects the enable_limiting = false mutant: some state then has dE_A/dt > 0 above E_A_max.
TEST_P(SeededTest, LimitingMutantViolatesDissipation) {
  const unsigned seed = GetParam();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  ApPlusParams p;
  p.enable_limiting = false;
  int violations = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const double d = p.d0 * (0.001 + 0.998 * u01(rng));
    System s = RandomSystem(&rng, 3, d);
    const double V_A = ApPlusPotential(d, p.d0, p.alpha);
    SetKineticEnergy(&s, std::max(p.E_A_max, V_A) - V_A + 100.0);
    VectorXd f;
    SafetyDiagnostics diag;
    MakeApPlus(p, 3)->Compute(s.Input(), &f, &diag);
    if (diag.E_A_dot > 0.0) ++violations;
  }
  EXPECT_GT(violations, 0) << "seed=" << seed;
}

// eq. (18): whenever E_A >= E_A_trans, |f_o^L| <= lambda_E f_max (random states across the transitional zone).
TEST_P(SeededTest, NominalNormLimitHolds) {
  const unsigned seed = GetParam();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const ApPlusParams p;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 2 + trial % 5;
    const double d = p.d0 * u01(rng);
    System s = RandomSystem(&rng, n, d);
    const double V_A = ApPlusPotential(d, p.d0, p.alpha);
    const double E_target =
        std::max(V_A, p.E_A_trans + (p.E_A_max - p.E_A_trans + 200) * u01(rng)) + 1e-3;
    SetKineticEnergy(&s, E_target - V_A);
    VectorXd f;
    SafetyDiagnostics diag;
    MakeApPlus(p, n)->Compute(s.Input(), &f, &diag);
    ASSERT_GE(diag.E_A, p.E_A_trans);
    EXPECT_LE(diag.f_o_L_norm, diag.lambda_E * p.f_max * (1 + 1e-12) + 1e-9)
        << "seed=" << seed << " trial=" << trial;
  }
}

// eqs. (24)-(27): stage 1 only changes qddot along grad d*, and then the approach acceleration is <= lambda_d a_max.
TEST_P(SeededTest, AccelerationLimitHolds) {
  const unsigned seed = GetParam();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  ApPlusParams p;  // Table 1 limits, weak potential so that E_A < E_A_trans:
  p.alpha = 100.0;  // V_A <= 80 J, lambda_A = lambda_D = 0, f - g = f'_o.
  int limited = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 2 + trial % 5;
    const double d = p.d_start * u01(rng);
    System s = RandomSystem(&rng, n, d);
    SetKineticEnergy(&s, 100.0 * u01(rng) + 1e-6);
    VectorXd f;
    SafetyDiagnostics diag;
    MakeApPlus(p, n)->Compute(s.Input(), &f, &diag);
    const std::string where = "seed=" + std::to_string(seed) + " trial=" + std::to_string(trial);
    ASSERT_EQ(diag.zone, Zone::kLimitedAcceleration) << where;
    const VectorXd grad =
        (s.prox.closest.J_i - s.prox.closest.J_j).transpose() * s.prox.closest.e_ij;
    const Eigen::LLT<MatrixXd> llt(s.M);
    const VectorXd qddot_o = llt.solve(s.f_o - s.g);
    const VectorXd qddot_prime = llt.solve(f - s.g);
    const double bound = LambdaDist(d, p.d_start, p.d_end) * p.a_max;
    const double a_c_prime = -grad.dot(qddot_prime);
    const double scale = grad.norm() * qddot_o.norm() + 1.0;
    EXPECT_LE(a_c_prime, bound + 1e-9 * scale) << where;
    // qddot'_o - qddot_o = mu grad with mu >= 0 (eq. 25).
    const VectorXd delta = qddot_prime - qddot_o;
    ExpectVectorNear(delta, diag.mu * grad, 1e-9 * scale);
    EXPECT_GE(diag.mu, 0.0);
    if (diag.mu > 0.0) {
      ++limited;
      EXPECT_NEAR(a_c_prime, bound, 1e-9 * scale) << where;  // smallest mu
    }
  }
  EXPECT_GT(limited, 0) << "seed=" << seed;
}

// Far (d* > d_start) and slow (E_A < E_A_trans): AP+ returns f == f_o exactly, for random states.
TEST_P(SeededTest, NominalPassesWhenFarAndSlow) {
  const unsigned seed = GetParam();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const ApPlusParams p;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 2 + trial % 5;
    const double d = 0.33 + 1.0 * u01(rng);  // V_A < 4700 J
    System s = RandomSystem(&rng, n, d);
    const double V_A = ApPlusPotential(d, p.d0, p.alpha);
    SetKineticEnergy(&s, (p.E_A_trans - V_A) * 0.999 * u01(rng) + 1e-9);
    VectorXd f;
    SafetyDiagnostics diag;
    MakeApPlus(p, n)->Compute(s.Input(), &f, &diag);
    ASSERT_EQ(diag.zone, Zone::kNominal) << "seed=" << seed << " trial=" << trial;
    EXPECT_EQ(f, s.f_o) << "seed=" << seed << " trial=" << trial;
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds, SeededTest,
                         ::testing::Values(1u, 2u, 3u, 42u, 20240601u));

// Why the invariant subtracts f_A: qdot^T (f - g) = dT/dt can be > 0 while dE_A/dt < 0.
TEST(ApPlus, PowerCounterexampleNeedsPotentialTerm) {
  // Hand params with kappa = 0.1; d* = 0.2: V_A = 8, T = 0.78125, E_A = 8.78125 > 8.
  // omega_A = 0.5 (d*_dot = 0.05), f_D = -0.1 (0.5, -0.5, 0.5) = (-0.05, 0.05, -0.05).
  // f - g = 0.5 (6, 8, 6) + f_D = (2.95, 4.05, 2.95);
  // qdot . (f - g) = 1.475 - 2.025 + 0.7375 = 0.1875 > 0 (kinetic energy rises),
  // qdot . f_A = 10 * 0.05 = 0.5, so dE_A/dt = 0.1875 - 0.5 = -0.3125 < 0.
  ApPlusParams p = HandApPlus();
  p.kappa = 0.1;
  const System s = HandSystem(0.2, kQdotA, Vec({0, 0, 0}));
  VectorXd f;
  SafetyDiagnostics diag;
  MakeApPlus(p)->Compute(s.Input(), &f, &diag);
  EXPECT_NEAR(kQdotA.dot(f - s.g), 0.1875, kTol);
  EXPECT_NEAR(diag.E_A_dot, -0.3125, kTol);
}

// ===========================================================================
// Allocation-free Compute.
// ===========================================================================

// The counting allocator sees Eigen's heap allocations (it hooks malloc) and operator new.
TEST(Allocation, CounterSeesEigenAndNew) {
  long count = CountAllocations([] {
    VectorXd v(64);
    v.setZero();
    EXPECT_EQ(v.sum(), 0.0);
  });
  EXPECT_GE(count, 1);
  count = CountAllocations([] {
    auto* p = new std::vector<int>(10);
    apverify::testing::DoNotOptimize(p);
    apverify::testing::DoNotOptimize(p->data());
    delete p;
  });
  EXPECT_GE(count, 2);
}

// The counter also sees allocations made inside the library: a wrongly sized f is resized once.
TEST(Allocation, CounterSeesLibraryResize) {
  const System s = HandSystem(0.375, kQdotA);
  auto module = MakeApPlus(HandApPlus());
  VectorXd f;  // size 0
  EXPECT_GE(CountAllocations([&] { module->Compute(s.Input(), &f, nullptr); }), 1);
  EXPECT_EQ(CountAllocations([&] { module->Compute(s.Input(), &f, nullptr); }), 0);
}

// Compute allocates nothing on the heap: every method, every zone, N = 3 and 7, many calls.
TEST(Allocation, ComputeDoesNotAllocate) {
  std::mt19937_64 rng(7);
  for (int n : {3, 7}) {
    std::vector<System> states;
    const ApPlusParams p;
    for (double d : {0.05, 0.15, 0.3, 0.6, 1.5}) {
      for (double T : {1.0, 3000.0, 9000.0}) {
        System s = RandomSystem(&rng, n, d);
        SetKineticEnergy(&s, T);
        // AP sees several pairs.
        s.prox.within.push_back(RandomSystem(&rng, n, 0.4).prox.closest);
        s.prox.within.push_back(RandomSystem(&rng, n, 0.7).prox.closest);
        s.prox.num_within = 3;
        states.push_back(std::move(s));
      }
    }
    SafetyParams params;
    params.ap_plus.hold_omega_one = (n == 7);  // exercise a switch too
    for (Method m : {Method::kNone, Method::kAp, Method::kApPlus,
                     Method::kApPlusSwitch}) {
      auto module = MakeSafetyModule(m, params, n);
      VectorXd f(n);
      SafetyDiagnostics diag;
      std::vector<Zone> zones;
      zones.reserve(states.size() * 200);
      const long count = CountAllocations([&] {
        for (int rep = 0; rep < 200; ++rep) {
          for (const System& s : states) {
            module->Compute(s.Input(), &f, &diag);
            zones.push_back(diag.zone);
            module->Compute(s.Input(), &f, nullptr);
          }
        }
      });
      EXPECT_EQ(count, 0) << ToString(m) << " n=" << n;
      if (m == Method::kApPlus) {
        for (Zone z : {Zone::kNominal, Zone::kTransitional, Zone::kAvoidance}) {
          EXPECT_NE(std::find(zones.begin(), zones.end(), z), zones.end())
              << ToString(z) << " not exercised";
        }
      }
    }
  }
}

}  // namespace
}  // namespace apverify::analysis
