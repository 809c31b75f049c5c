#include "analysis/simulation/control_loop.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "analysis/safety/safety_laws.h"

namespace apverify::analysis {

ControlLoop::ControlLoop(const Scenario& scenario, const NominalController& controller)
    : scenario_(scenario),
      model_(*scenario.model),
      data_(model_.MakeData()),
      prox_(model_.MakeProximity()),
      module_(MakeSafetyModule(scenario.method, scenario.params, model_.num_dofs())),
      controller_(controller.Clone()),
      effort_(model_.effort_limits()) {
  const int n = model_.num_dofs();
  // The loop's distance queries follow one trajectory, tick after tick: GJK
  // starts from each pair's last separation (the same distances to GJK's
  // tolerance; tests/model/proximity_test.cc).
  data_->set_warm_start(true);
  if (scenario.q0.size() != n || scenario.qdot0.size() != n)
    throw std::invalid_argument("the initial state has " + std::to_string(scenario.q0.size()) +
                                " entries; the robot has " + std::to_string(n) + " dofs");
  M_.resize(n, n);
  g_.resize(n);
  c_.resize(n);
  f_o_.resize(n);
  f_.resize(n);
  f_applied_.resize(n);
  f_probe_.resize(n);
  // AP needs every pair within d0; AP+ only the closest, and for the method
  // none the monitor needs no more either.
  cutoff_ = module_->ProximityCutoff();
  energy_bound_ = scenario.method == Method::kNone ? scenario.params.ap_plus.VcHat()
                                                   : module_->energy_bound();
}

void ControlLoop::Tick(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot) {
  model_.SetState(q, qdot, data_.get());
  model_.CalcDynamicsTerms(*data_, &M_, &g_, &c_);
  model_.CalcProximity(data_.get(), cutoff_, geometry::Backend::kFast, &prox_);
  controller_->Compute(context(t), &f_o_);
  const SafetyInput in{q, qdot, f_o_, M_, g_, prox_};
  module_->Compute(in, &f_, &diag_);
  nominal_influence_ = NAN;
  if (probe_nominal_ && HasEnergyLaw(scenario_.method)) {
    const double E_max = scenario_.params.ap_plus.E_A_max;
    const bool cut = scenario_.method == Method::kApPlus ? diag_.E_A >= E_max : diag_.E_A > E_max;
    if (cut) {
      const SafetyInput no_nominal{q, qdot, g_, M_, g_, prox_};  // f_o := g
      module_->Compute(no_nominal, &f_probe_, &diag_probe_);
      nominal_influence_ = (f_ - f_probe_).norm();
    }
  }
  if (scenario_.method == Method::kNone) {
    // No module: monitored with AP+'s potential (eq. 14) and E_A = T + V_A.
    const ApPlusParams& p = scenario_.params.ap_plus;
    diag_.V_A = ApPlusPotential(diag_.d_star, p.d0, p.alpha);
    diag_.E_A = diag_.T + diag_.V_A;
    diag_.V_c_hat = energy_bound_;
  }
  // The plant's actuators saturate at their effort limits.
  tick_saturated_ = false;
  for (int i = 0; i < f_.size(); ++i) {
    const double ratio = std::abs(f_[i]) / effort_[i];
    max_saturation_ratio_ = std::max(max_saturation_ratio_, ratio);
    if (ratio > 1) {
      tick_saturated_ = true;
      f_applied_[i] = std::copysign(effort_[i], f_[i]);
    } else {
      f_applied_[i] = f_[i];
    }
  }
  ever_saturated_ = ever_saturated_ || tick_saturated_;
}

void ControlLoop::CalcForce(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                            Eigen::VectorXd* tau) {
  Tick(t, q, qdot);
  *tau = f_applied_;
}

ControlContext ControlLoop::context(double t) const {
  return ControlContext{t, data_->q(), data_->qdot(), M_, g_, c_, model_, *data_};
}

}  // namespace apverify::analysis
