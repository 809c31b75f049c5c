// The classic additive artificial-potential method "AP" (paper sec. 2.3):
// f = f_o + f_A + f_D with eqs. (6)-(10).

#include "analysis/safety/safety_laws.h"
#include "analysis/safety/safety_module_internal.h"

namespace apverify::analysis::internal {
namespace {

class ApModule final : public SafetyModule {
 public:
  ApModule(const ApParams& params, int num_dofs)
      : SafetyModule(num_dofs),
        params_(params),
        f_A_(num_dofs),
        f_D_(num_dofs),
        M_qdot_(num_dofs) {}

  void Compute(const SafetyInput& in, Eigen::VectorXd* f,
               SafetyDiagnostics* diag) override {
    CheckInputSizes(in);
    if (!InputsFinite(in, true)) return SafeCommand(in, f, diag);
    const double d0 = params_.d0;
    f_A_.setZero();
    f_D_.setZero();
    double V_A = 0.0;
    int num_pairs = 0;
    const model::Proximity& prox = in.prox;
    for (int k = 0; k < prox.num_within; ++k) {
      const model::PairProximity& pair = prox.within[k];
      if (!HasPair(pair) || pair.distance > d0) continue;
      CheckPairSizes(pair);
      ++num_pairs;
      V_A += SpringPotential(pair.distance, d0, params_.alpha);  // eqs. (6-7)
      AddApPotentialForce(pair, d0, params_.alpha, f_A_);        // eq. (8)
      if (params_.enable_damping) {
        AddApDamping(pair, in.qdot, d0, params_.kappa, f_D_);  // eqs. (9-10)
      }
    }
    // Sec. 2.3: f = f_o + f_A + f_D.
    if (f->size() != num_dofs()) f->resize(num_dofs());
    *f = in.f_o;
    if (num_pairs > 0) {
      *f += f_A_;
      *f += f_D_;
    }
    if (diag == nullptr) return;
    *diag = SafetyDiagnostics{};
    FillClosest(prox, diag);
    diag->num_pairs = num_pairs;
    M_qdot_.noalias() = in.M * in.qdot;
    diag->T = 0.5 * in.qdot.dot(M_qdot_);
    diag->V_A = V_A;
    diag->E_A = diag->T + V_A;
    diag->V_c_hat = energy_bound();
    // eq. (3): dE_A/dt = qdot^T f~ with f~ = f - g - f_A (f_A = -dV_A/dq^T).
    diag->E_A_dot = in.qdot.dot(*f) - in.qdot.dot(in.g) - in.qdot.dot(f_A_);
  }

  double energy_bound() const override { return params_.VcHat(); }
  double ProximityCutoff() const override { return params_.d0; }
  const char* name() const override { return ToString(method()); }
  Method method() const override { return Method::kAp; }

 private:
  ApParams params_;
  Eigen::VectorXd f_A_, f_D_, M_qdot_;
};

}  // namespace

std::unique_ptr<SafetyModule> MakeApModule(const ApParams& params,
                                           int num_dofs) {
  return std::make_unique<ApModule>(params, num_dofs);
}

}  // namespace apverify::analysis::internal
