// The safety modules end to end on hand-computed systems: AP+ in every
// zone (eqs. 14-28), ap+switch (eq. 13), AP (eqs. 6-10), none; the zones and
// the parameters' rules.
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
  // eq. (3): E_A_dot = qdot . (f - g - f_A) with f from above and f_A = (6, 8, 6):
  // f - g - f_A = nu (-0.5, 2, -1.25) + (-6.421875, -7.359375, -6.421875), so
  // qdot_a . (.) = nu (-0.25 - 1 - 0.3125) + (-3.2109375 + 3.6796875 - 1.60546875)
  //              = -1.5625 nu - 1.13671875.
  EXPECT_NEAR(diag.E_A_dot, -1.5625 * nu - 1.13671875, kTol);
}

// A full (non-diagonal) mass matrix and N = 2: both limiting stages by hand.
TEST(ApPlus, HandFullMassMatrixTwoDofs) {
  // M = [2 1; 1 2] (M^-1 = [2 -1; -1 2] / 3), g = (1, 0), qdot = (0.5, -0.25).
  // One pair: e = (0.6, 0.8, 0), J_i = [1 0; 0 1; 0 0], J_j = 0, d* = 0.375:
  //   grad = J_i^T e = (0.6, 0.8), |grad|^2 = 1; d*_dot = 0.3 - 0.2 = 0.1.
  // T = 1/2 (2 0.25 - 2 0.125 + 2 0.0625) = 0.1875; V_A = 10 0.625 = 6.25 (14);
  //   E_A = 6.4375: lambda_E = (8 - 6.4375) / 2 = 0.78125 (19), lambda_D =
  //   0.21875 (20), lambda_A = max(0, 1 - 1.5625) = 0 (21); omega_A = 1 - 1 = 0 (16).
  // f_D = -2 J_i^T J_i qdot = (-1, 0.5) (17).
  // Stage 1: f~_o = f_o - g = (-3, -1); qddot_o = M^-1 f~_o = (-5/3, 1/3) (24);
  //   a_c = -grad . qddot_o = 1 - 4/15 = 11/15; lambda_d = 0.5 (23), so
  //   mu = 11/15 - 1/2 = 7/30; qddot'_o = qddot_o + mu grad = (-229/150, 78/150)
  //   (25); f'_o = M qddot'_o = (-380/150, -73/150) (27).
  // Stage 2: |f'_o| = 2.5797... < lambda_E f_max = 3.125: nu = 1 (28).
  // eq. (22): f = f'_o + g + 0 + 0.21875 (-1, 0.5) = (-1.75208333..., -0.37729166...).
  System s;
  s.q = VectorXd::Zero(2);
  s.qdot = Vec({0.5, -0.25});
  s.f_o = Vec({-2, -1});
  s.g = Vec({1, 0});
  s.M.resize(2, 2);
  s.M << 2, 1, 1, 2;
  model::PairProximity pair;
  pair.body_i = 1;
  pair.body_j = 2;
  pair.distance = 0.375;
  pair.e_ij = Vector3d(0.6, 0.8, 0.0);
  pair.J_i = Eigen::Matrix3Xd::Zero(3, 2);
  pair.J_i(0, 0) = 1.0;
  pair.J_i(1, 1) = 1.0;
  pair.J_j = Eigen::Matrix3Xd::Zero(3, 2);
  s.prox.closest = pair;
  s.prox.within = {pair};
  s.prox.num_within = 1;
  VectorXd f;
  SafetyDiagnostics diag;
  MakeApPlus(HandApPlus(), 2)->Compute(s.Input(), &f, &diag);
  EXPECT_NEAR(diag.T, 0.1875, kTol);
  EXPECT_NEAR(diag.E_A, 6.4375, kTol);
  EXPECT_NEAR(diag.lambda_E, 0.78125, kTol);
  EXPECT_NEAR(diag.a_c, 11.0 / 15.0, kTol);
  EXPECT_NEAR(diag.mu, 7.0 / 30.0, kTol);
  EXPECT_EQ(diag.nu, 1.0);
  EXPECT_EQ(diag.zone, Zone::kTransitional);
  ExpectVectorNear(f, Vec({-380.0 / 150 + 1 - 0.21875, -73.0 / 150 + 0.109375}), kTol);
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

}  // namespace
}  // namespace apverify::analysis
