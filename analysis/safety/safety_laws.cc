#include "analysis/safety/safety_laws.h"

#include <algorithm>

namespace apverify::analysis {

void DistanceGradient(const model::PairProximity& pair,
                      Eigen::Ref<Eigen::VectorXd> out) {
  // J_ij^T e_ij + J_ji^T e_ji with e_ji = -e_ij (eq. 4).
  out.noalias() = pair.J_i.transpose() * pair.e_ij;
  out.noalias() -= pair.J_j.transpose() * pair.e_ij;
}

double SpringPotential(double d, double d0, double alpha) {
  // eq. (7)
  if (d > d0) return 0.0;
  const double gap = d0 - d;
  return 0.5 * alpha * gap * gap;
}

void AddApPotentialForce(const model::PairProximity& pair, double d0,
                         double alpha, Eigen::Ref<Eigen::VectorXd> out) {
  // eq. (8): alpha (d0 - d_ij) (J_ij^T e_ij + J_ji^T e_ji), e_ji = -e_ij.
  if (pair.distance > d0) return;
  const Eigen::Vector3d force = alpha * (d0 - pair.distance) * pair.e_ij;
  out.noalias() += pair.J_i.transpose() * force;
  out.noalias() -= pair.J_j.transpose() * force;
}

void AddApDamping(const model::PairProximity& pair, const Eigen::VectorXd& qdot,
                  double d0, double kappa, Eigen::Ref<Eigen::VectorXd> out) {
  if (pair.distance > d0) return;
  const double factor = kappa * (1.0 - pair.distance / d0);  // eq. (9)
  const Eigen::Vector3d& e_ij = pair.e_ij;
  const Eigen::Vector3d v_i = pair.J_i * qdot;  // J_ij qdot
  const Eigen::Vector3d v_j = pair.J_j * qdot;  // J_ji qdot
  // eq. (9): F_D,ij = -factor (e_ij . J_ij qdot) e_ij.
  const Eigen::Vector3d F_ij = -factor * e_ij.dot(v_i) * e_ij;
  // eq. (9) for (j, i): F_D,ji = -factor (e_ji . J_ji qdot) e_ji; the two
  // signs of e_ji = -e_ij cancel.
  const Eigen::Vector3d F_ji = -factor * e_ij.dot(v_j) * e_ij;
  // eq. (10): J_ij^T F_D,ij + J_ji^T F_D,ji.
  out.noalias() += pair.J_i.transpose() * F_ij;
  out.noalias() += pair.J_j.transpose() * F_ji;
}

double ApPlusPotential(double d_star, double d0, double alpha) {
  // eq. (14)
  return std::max(0.0, alpha * (d0 - d_star));
}

void ApPlusPotentialForce(const Eigen::VectorXd& grad, double d_star,
                          double d0, double alpha,
                          Eigen::Ref<Eigen::VectorXd> out) {
  // eq. (15): alpha (J_1*^T e_1* + J_2*^T e_2*) if d* <= d0.
  if (d_star <= d0) {
    out = alpha * grad;
  } else {
    out.setZero();
  }
}

double OmegaA(double d_star_dot, double epsilon) {
  // eq. (16)
  return std::max(0.0, std::min(1.0, 1.0 - epsilon * d_star_dot));
}

void ApPlusDamping(const model::PairProximity& closest,
                   const Eigen::VectorXd& qdot, double kappa,
                   Eigen::Ref<Eigen::VectorXd> out) {
  // eq. (17): -kappa (J_1*^T J_1* + J_2*^T J_2*) qdot.
  const Eigen::Vector3d v_1 = closest.J_i * qdot;
  const Eigen::Vector3d v_2 = closest.J_j * qdot;
  out.noalias() = closest.J_i.transpose() * v_1;
  out.noalias() += closest.J_j.transpose() * v_2;
  out *= -kappa;
}

double LambdaE(double E_A, double E_A_trans, double E_A_max) {
  // eq. (19)
  return std::max(0.0, (E_A_max - E_A) / (E_A_max - E_A_trans));
}

double LambdaD(double lambda_E) {
  // eq. (20)
  return std::max(0.0, 1.0 - lambda_E);
}

double LambdaA(double lambda_E, double gamma) {
  // eq. (21)
  return std::max(0.0, 1.0 - gamma * lambda_E);
}

double LambdaDist(double d_star, double d_start, double d_end) {
  // eq. (23)
  return std::max(0.0, (d_star - d_end) / (d_start - d_end));
}

double Mu(double a_c, double lambda_d, double a_max, double grad_squared_norm) {
  // Closed form after eq. (26). With grad = 0 the approach acceleration a_c is
  // identically 0 <= lambda_d a_max, so mu = 0 satisfies (26).
  if (!(grad_squared_norm > 0.0)) return 0.0;
  return std::max(0.0, (a_c - lambda_d * a_max) / grad_squared_norm);
}

double Nu(double lambda_E, double f_max, double f_prime_norm) {
  // eq. (28), written to avoid 0/0 when |f'_o| = 0.
  const double limit = lambda_E * f_max;  // eq. (18)
  if (f_prime_norm <= limit) return 1.0;
  return limit / f_prime_norm;
}

}  // namespace apverify::analysis
