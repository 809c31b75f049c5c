#pragma once
/// @file
/// The individual equations of the safety laws as pure, allocation-free
/// functions, so that each one can be checked on its own. The modules in
/// safety_module.h compose them. Conventions (paper sec. 2.2): for a pair
/// (i, j), e_ij points from p_ji to p_ij, e_ji = -e_ij, and J_ij, J_ji are
/// the 3xN body-point Jacobians of p_ij, p_ji (eq. 4). For the globally closest
/// pair (eq. 5): e_1* = e_ij, e_2* = -e_ij, J_1* = J_i, J_2* = J_j, hence
/// J_1*^T e_1* + J_2*^T e_2* = (J_1* - J_2*)^T e_1* = dd*/dq^T.
///
/// Vectors written through Eigen::Ref must already have size N.

#include <Eigen/Core>

#include "model/proximity.h"

namespace apverify::analysis {

// ---- Shared geometry ------------------------------------------------------

/// out = J_ij^T e_ij + J_ji^T e_ji = (J_i - J_j)^T e_ij, the gradient
/// dd_ij/dq^T of the pair distance (the bracket in eqs. 8 and 15; minus the
/// direction used in eqs. 25-26). Zero if e_ij = 0 (d_ij = 0). [m per unit q]
void DistanceGradient(const model::PairProximity& pair,
                      Eigen::Ref<Eigen::VectorXd> out);

// ---- AP, paper sec. 2.3 ---------------------------------------------------

/// U(d) of eq. (7): alpha/2 (d0 - d)^2 for d <= d0, else 0. [J]
double SpringPotential(double d, double d0, double alpha);

/// Adds the pair's term of eq. (8) to *out: if d_ij <= d0,
/// out += alpha (d0 - d_ij) (J_ij^T e_ij + J_ji^T e_ji). [N or N m]
void AddApPotentialForce(const model::PairProximity& pair, double d0,
                         double alpha, Eigen::Ref<Eigen::VectorXd> out);

/// Adds the pair's term of eq. (10) to *out: if d_ij <= d0,
/// out += J_ij^T F_D,ij + J_ji^T F_D,ji with the point damper forces of
/// eq. (9), F_D,ij = -kappa (1 - d_ij/d0) (e_ij . J_ij qdot) e_ij and
/// F_D,ji = -kappa (1 - d_ij/d0) (e_ji . J_ji qdot) e_ji. [N or N m]
void AddApDamping(const model::PairProximity& pair, const Eigen::VectorXd& qdot,
                  double d0, double kappa, Eigen::Ref<Eigen::VectorXd> out);

// ---- AP+, paper sec. 3 ----------------------------------------------------

/// V_A of eq. (14): max{0, alpha (d0 - d*)}. [J]
double ApPlusPotential(double d_star, double d0, double alpha);

/// f_A of eq. (15) from the closest pair's distance gradient `grad`
/// (DistanceGradient of the closest pair): alpha grad if d* <= d0, else 0.
void ApPlusPotentialForce(const Eigen::VectorXd& grad, double d_star,
                          double d0, double alpha,
                          Eigen::Ref<Eigen::VectorXd> out);

/// omega_A of eq. (16): max{0, min{1, 1 - epsilon d*_dot}}, with
/// d*_dot = e_1*^T (J_1* - J_2*) qdot [m/s]. [-]
double OmegaA(double d_star_dot, double epsilon);

/// f_D of eq. (17): -kappa (J_1*^T J_1* + J_2*^T J_2*) qdot (full 3-D
/// velocity of each closest point, no distance factor). [N or N m]
void ApPlusDamping(const model::PairProximity& closest,
                   const Eigen::VectorXd& qdot, double kappa,
                   Eigen::Ref<Eigen::VectorXd> out);

/// lambda_E of eq. (19): max{0, (E_A_max - E_A) / (E_A_max - E_A_trans)}. [-]
/// Exceeds 1 below E_A_trans.
double LambdaE(double E_A, double E_A_trans, double E_A_max);

/// lambda_D of eq. (20): max{0, 1 - lambda_E}. [-]
double LambdaD(double lambda_E);

/// lambda_A of eq. (21): max{0, 1 - gamma lambda_E}. [-]
double LambdaA(double lambda_E, double gamma);

/// lambda_d of eq. (23): max{0, (d* - d_end) / (d_start - d_end)}. [-]
double LambdaDist(double d_star, double d_start, double d_end);

/// mu of the closed form after eq. (26): the smallest mu >= 0 for which
/// a'_c <= lambda_d a_max, i.e. max{0, (a_c - lambda_d a_max) / |grad|^2},
/// where a_c = -grad^T qddot_o is the approach acceleration of the closest
/// points due to qddot_o (eq. 24) and grad_squared_norm = |grad|^2. Returns 0
/// when grad = 0 (then a_c = 0 and no correction is possible or needed).
/// [s^2 ... units such that mu grad is an acceleration]
double Mu(double a_c, double lambda_d, double a_max, double grad_squared_norm);

/// nu of eq. (28): min{1, lambda_E f_max / |f'_o|}, the largest nu in [0, 1]
/// with |nu f'_o| <= lambda_E f_max (eq. 18). Returns 1 whenever
/// |f'_o| <= lambda_E f_max, including |f'_o| = 0 (no scaling needed). [-]
double Nu(double lambda_E, double f_max, double f_prime_norm);

}  // namespace apverify::analysis
