// The energy-bounded method "AP+" (paper sec. 3): the transitional law
// (eq. 22) with limiting of the nominal control (eqs. 23-28), and the basic
// switching law (eq. 13) it refines.

#include <cmath>
#include <limits>
#include <stdexcept>

#include "analysis/safety/safety_laws.h"
#include "analysis/safety/safety_module_internal.h"

namespace apverify::analysis::internal {
namespace {

// What AP+ and the switching law compute first, at the closest pair: T, V_A
// of eq. (14), E_A = T + V_A (sec. 2.1) and f_A of eq. (15) (into *f_A).
struct Energy {
  double T, V_A, E_A;
};
Energy EnergyAt(const SafetyInput& in, const ApPlusParams& p, double d_star,
                const Eigen::VectorXd& grad, Eigen::VectorXd* M_qdot, Eigen::VectorXd* f_A) {
  M_qdot->noalias() = in.M * in.qdot;
  const double T = 0.5 * in.qdot.dot(*M_qdot);
  const double V_A = ApPlusPotential(d_star, p.d0, p.alpha);  // eq. (14)
  ApPlusPotentialForce(grad, d_star, p.d0, p.alpha, *f_A);    // eq. (15)
  return {T, V_A, T + V_A};
}

// The diagnostics both laws share: the pair, the energies, V_c_hat and
// eq. (3)'s E_A_dot with f~ = f - g - f_A (f_A = -dV_A/dq^T, unscaled).
void FillEnergy(const SafetyInput& in, const ApPlusParams& p, bool has_pair, double d_star,
                const Energy& e, const Eigen::VectorXd& f, const Eigen::VectorXd& f_A,
                SafetyDiagnostics* diag) {
  *diag = SafetyDiagnostics{};
  FillClosest(in.prox, diag);
  diag->num_pairs = (has_pair && d_star <= p.d0) ? 1 : 0;
  diag->V_A = e.V_A;
  diag->T = e.T;
  diag->E_A = e.E_A;
  diag->V_c_hat = p.VcHat();
  diag->E_A_dot = in.qdot.dot(f) - in.qdot.dot(in.g) - in.qdot.dot(f_A);
}


// Transitional law, eq. (22): f = f_o^L + g + lambda_A omega_A f_A +
// lambda_D f_D.
class ApPlusModule final : public SafetyModule {
 public:
  ApPlusModule(const ApPlusParams& params, int num_dofs)
      : SafetyModule(num_dofs),
        p_(params),
        grad_(num_dofs),
        f_A_(num_dofs),
        f_D_(num_dofs),
        f_tilde_(num_dofs),
        qddot_o_(num_dofs),
        M_grad_(num_dofs),
        f_prime_(num_dofs),
        M_qdot_(num_dofs),
        llt_(num_dofs) {}

  void Compute(const SafetyInput& in, Eigen::VectorXd* f,
               SafetyDiagnostics* diag) override {
    CheckInputSizes(in);
    if (!InputsFinite(in, false)) return SafeCommand(in, f, diag);
    const model::PairProximity& closest = in.prox.closest;
    const double d_star = ClosestDistance(in, &grad_);  // eq. (5), J_1*^T e_1* + J_2*^T e_2*
    const bool has_pair = HasPair(closest);

    const Energy energy = EnergyAt(in, p_, d_star, grad_, &M_qdot_, &f_A_);
    const double E_A = energy.E_A;
    // Finite inputs can still overflow T = qdot^T M qdot / 2: fail safe.
    if (!std::isfinite(E_A)) return SafeCommand(in, f, diag);
    // eq. (16): d*_dot = e_1*^T (J_1* - J_2*) qdot, then omega_A.
    const double d_star_dot = grad_.dot(in.qdot);
    const double omega_A =
        p_.hold_omega_one ? 1.0 : OmegaA(d_star_dot, p_.epsilon);
    const double lambda_E = LambdaE(E_A, p_.E_A_trans, p_.E_A_max);  // (19)
    const double lambda_D = LambdaD(lambda_E);                       // (20)
    const double lambda_A = LambdaA(lambda_E, p_.gamma);             // (21)
    const bool damping_on = p_.enable_damping && has_pair && lambda_D > 0.0;
    if (damping_on) ApPlusDamping(closest, in.qdot, p_.kappa, f_D_);  // (17)

    // Sec. 3.5: limiting starts from f~_o = f_o - g.
    f_tilde_ = in.f_o - in.g;
    // Stage 1, sec. 3.5.1, only if d* <= d_start.
    const double lambda_d = LambdaDist(d_star, p_.d_start, p_.d_end);  // (23)
    const bool stage1 = p_.enable_limiting && has_pair && d_star <= p_.d_start;
    double a_c = SafetyDiagnostics::kNaN;
    double mu = 0.0;
    if (stage1) {
      llt_.compute(in.M);
      if (llt_.info() != Eigen::Success) {
        throw std::invalid_argument(
            "ApPlus::Compute: M is not positive definite (eq. 24 needs M^-1)");
      }
      qddot_o_ = f_tilde_;
      llt_.solveInPlace(qddot_o_);  // eq. (24): qddot_o = M^-1 f~_o
      // eq. (26) left side for qddot_o: (-J_1*^T e_1* - J_2*^T e_2*)^T qddot_o.
      a_c = -grad_.dot(qddot_o_);
      mu = Mu(a_c, lambda_d, p_.a_max, grad_.squaredNorm());  // after (26)
    }
    // eqs. (25), (27): qddot'_o = qddot_o + mu grad, so
    // f'_o = M qddot'_o = f~_o + mu M grad (and f'_o = f~_o if mu = 0).
    if (mu > 0.0) {
      M_grad_.noalias() = in.M * grad_;
      f_prime_ = f_tilde_ + mu * M_grad_;
    } else {
      f_prime_ = f_tilde_;
    }
    const double f_prime_norm = f_prime_.norm();
    // Stage 2, sec. 3.5.2, only if E_A >= E_A_trans: eq. (28).
    const bool stage2 = p_.enable_limiting && E_A >= p_.E_A_trans;
    const double nu = stage2 ? Nu(lambda_E, p_.f_max, f_prime_norm) : 1.0;

    // eq. (22). With nu = 1, f_o^L + g = f'_o + g = f_o + mu M grad; writing
    // it from f_o keeps f == f_o bit for bit when nothing limits.
    if (f->size() != num_dofs()) f->resize(num_dofs());
    if (nu == 1.0) {
      *f = in.f_o;
      if (mu > 0.0) *f += mu * M_grad_;
    } else {
      *f = nu * f_prime_;  // f_o^L, eq. (28)
      *f += in.g;
    }
    const double potential_gain = lambda_A * omega_A;
    if (potential_gain > 0.0) *f += potential_gain * f_A_;
    if (damping_on) *f += lambda_D * f_D_;

    if (diag == nullptr) return;
    FillEnergy(in, p_, has_pair, d_star, energy, *f, f_A_, diag);
    diag->lambda_E = lambda_E;
    diag->lambda_D = lambda_D;
    diag->lambda_A = lambda_A;
    diag->omega_A = omega_A;
    diag->d_star_dot = d_star_dot;
    diag->lambda_d = lambda_d;
    diag->a_c = a_c;
    diag->mu = mu;
    diag->nu = nu;
    diag->f_o_L_norm = nu * f_prime_norm;
    diag->zone = ClassifyZone(d_star, E_A, p_);
    diag->acceleration_limited = stage1;
    diag->norm_limited = stage2;
  }

  double energy_bound() const override { return p_.VcHat(); }
  // Eqs. (14)-(28) use the closest pair only: no pair list to fill.
  double ProximityCutoff() const override { return 0.0; }
  const char* name() const override { return ToString(method()); }
  Method method() const override { return Method::kApPlus; }

 private:
  ApPlusParams p_;
  // Scratch, sized N at construction (Compute does not allocate).
  Eigen::VectorXd grad_;     // J_1*^T e_1* + J_2*^T e_2* = dd*/dq^T
  Eigen::VectorXd f_A_;      // eq. (15)
  Eigen::VectorXd f_D_;      // eq. (17)
  Eigen::VectorXd f_tilde_;  // f~_o = f_o - g
  Eigen::VectorXd qddot_o_;  // eq. (24)
  Eigen::VectorXd M_grad_;   // M grad, for f'_o of eq. (27)
  Eigen::VectorXd f_prime_;  // f'_o, eq. (27)
  Eigen::VectorXd M_qdot_;   // M qdot, for T
  Eigen::LLT<Eigen::MatrixXd> llt_;  // of M, eq. (24)
};

// Basic switching law, eq. (13): f = f_o if E_A <= E_A_max, else
// g + f_A + f_D (with V_A of eq. 14, f_A of eq. 15 and f_D of eq. 17).
class ApPlusSwitchModule final : public SafetyModule {
 public:
  ApPlusSwitchModule(const ApPlusParams& params, int num_dofs)
      : SafetyModule(num_dofs),
        p_(params),
        grad_(num_dofs),
        f_A_(num_dofs),
        f_D_(num_dofs),
        M_qdot_(num_dofs) {}

  void Compute(const SafetyInput& in, Eigen::VectorXd* f,
               SafetyDiagnostics* diag) override {
    CheckInputSizes(in);
    if (!InputsFinite(in, false)) return SafeCommand(in, f, diag);
    const model::PairProximity& closest = in.prox.closest;
    const double d_star = ClosestDistance(in, &grad_);  // eq. (5), J_1*^T e_1* + J_2*^T e_2*
    const bool has_pair = HasPair(closest);
    const Energy energy = EnergyAt(in, p_, d_star, grad_, &M_qdot_, &f_A_);
    const double E_A = energy.E_A;
    // Finite inputs can still overflow T = qdot^T M qdot / 2: fail safe.
    if (!std::isfinite(E_A)) return SafeCommand(in, f, diag);

    if (f->size() != num_dofs()) f->resize(num_dofs());
    const bool avoid = E_A > p_.E_A_max;  // eq. (13)
    if (!avoid) {
      *f = in.f_o;
    } else {
      // (dV_g/dq - dV_A/dq)^T + f_D = g + f_A + f_D.
      *f = in.g;
      *f += f_A_;
      if (p_.enable_damping && has_pair) {
        ApPlusDamping(closest, in.qdot, p_.kappa, f_D_);  // eq. (17)
        *f += f_D_;
      }
    }

    if (diag == nullptr) return;
    FillEnergy(in, p_, has_pair, d_star, energy, *f, f_A_, diag);
    diag->d_star_dot = grad_.dot(in.qdot);
    diag->f_o_L_norm = avoid ? 0.0 : (in.f_o - in.g).norm();
    diag->zone = avoid ? Zone::kAvoidance : Zone::kNominal;
  }

  double energy_bound() const override { return p_.VcHat(); }
  // Eqs. (13)-(17) use the closest pair only: no pair list to fill.
  double ProximityCutoff() const override { return 0.0; }
  const char* name() const override { return ToString(method()); }
  Method method() const override { return Method::kApPlusSwitch; }

 private:
  ApPlusParams p_;
  Eigen::VectorXd grad_, f_A_, f_D_, M_qdot_;
};

}  // namespace

std::unique_ptr<SafetyModule> MakeApPlusModule(const ApPlusParams& params,
                                               int num_dofs) {
  return std::make_unique<ApPlusModule>(params, num_dofs);
}

std::unique_ptr<SafetyModule> MakeApPlusSwitchModule(
    const ApPlusParams& params, int num_dofs) {
  return std::make_unique<ApPlusSwitchModule>(params, num_dofs);
}

}  // namespace apverify::analysis::internal
