#pragma once
// Hand-computed systems for the safety-law tests: a 3-dof system with a
// diagonal mass matrix and one closest pair (every number below worked out
// by hand in the comments), round-number parameters, and seeded random
// systems of any size.
#include <cmath>
#include <initializer_list>
#include <memory>
#include <random>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "analysis/safety/safety_module.h"
#include "analysis/safety/safety_params.h"
#include "model/proximity.h"

namespace apverify::analysis::testing {

using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;

constexpr double kTol = 1e-12;

inline void ExpectVectorNear(const VectorXd& actual, const VectorXd& expected, double tol) {
  ASSERT_EQ(actual.size(), expected.size());
  for (Eigen::Index k = 0; k < actual.size(); ++k)
    EXPECT_NEAR(actual[k], expected[k], tol) << "entry " << k;
}

inline VectorXd Vec(std::initializer_list<double> values) {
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
inline model::PairProximity HandPair(double d) {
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
inline System HandSystem(double d, const VectorXd& qdot,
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

inline const VectorXd kQdotA = Vec({0.5, -0.5, 0.25});
inline const VectorXd kQdotB = Vec({1.0, -1.0, 0.5});  // 2 qdot_a: T = 3.125

// Round-number AP+ parameters for the hand cases (V_c_hat = 10 J).
inline ApPlusParams HandApPlus() {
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

inline ApParams HandAp() {
  ApParams p;
  p.d0 = 1.0;
  p.alpha = 10.0;
  p.kappa = 2.0;
  return p;
}

inline std::unique_ptr<SafetyModule> MakeApPlus(const ApPlusParams& p, int n = 3) {
  SafetyParams params;
  params.ap_plus = p;
  return MakeSafetyModule(Method::kApPlus, params, n);
}

// A random N-DOF state with one closest pair at distance d (Table 1 scale).
inline System RandomSystem(std::mt19937_64* rng, int n, double d) {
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
inline void SetKineticEnergy(System* s, double T_target) {
  const double T = 0.5 * s->qdot.dot(s->M * s->qdot);
  s->qdot *= std::sqrt(T_target / T);
}

}  // namespace apverify::analysis::testing
