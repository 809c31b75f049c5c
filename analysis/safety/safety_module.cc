#include "analysis/safety/safety_module.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "analysis/safety/safety_laws.h"
#include "analysis/safety/safety_module_internal.h"

namespace apverify::analysis {

const char* ToString(Zone zone) {
  switch (zone) {
    case Zone::kNotApplicable: return "n/a";
    case Zone::kNominal: return "nominal";
    case Zone::kLimitedAcceleration: return "limited-acceleration";
    case Zone::kTransitional: return "transitional";
    case Zone::kAvoidance: return "avoidance";
    case Zone::kFault: return "fault";
  }
  return "unknown";
}

Zone ClassifyZone(double d_star, double E_A, const ApPlusParams& params) {
  if (E_A > params.E_A_max) return Zone::kAvoidance;         // lambda_E = 0
  if (E_A >= params.E_A_trans) return Zone::kTransitional;   // eq. (18) active
  if (d_star <= params.d_start) return Zone::kLimitedAcceleration;  // eq. (27)
  return Zone::kNominal;
}

void SafetyModule::CheckInputSizes(const SafetyInput& in) const {
  const Eigen::Index n = num_dofs_;
  auto check = [n](Eigen::Index size, const char* what) {
    if (size != n) {
      throw std::invalid_argument(std::string("SafetyModule::Compute: ") +
                                  what + " has size " + std::to_string(size) +
                                  ", expected " + std::to_string(n));
    }
  };
  check(in.q.size(), "q");
  check(in.qdot.size(), "qdot");
  check(in.f_o.size(), "f_o");
  check(in.g.size(), "g");
  check(in.M.rows(), "M (rows)");
  check(in.M.cols(), "M (cols)");
}

namespace {

// Every entry finite, as allFinite(): x * 0 is (+-)0 for a finite x and NaN
// otherwise, so the sum (vectorised, one branch) is 0 exactly then.
template <class Derived>
bool Finite(const Eigen::DenseBase<Derived>& x) {
  return (x.derived().array() * 0.0).sum() == 0;
}

bool PairFinite(const model::PairProximity& p) {
  if (!internal::HasPair(p)) return true;
  return std::isfinite(p.distance) && Finite(p.e_ij) && Finite(p.J_i) && Finite(p.J_j);
}

}  // namespace

bool SafetyModule::InputsFinite(const SafetyInput& in, bool all_within) const {
  if (!(Finite(in.q) && Finite(in.qdot) && Finite(in.f_o) && Finite(in.M) && Finite(in.g) &&
        PairFinite(in.prox.closest)))
    return false;
  if (all_within)
    for (int k = 0; k < in.prox.num_within; ++k)
      if (!PairFinite(in.prox.within[k])) return false;
  return true;
}

void SafetyModule::SafeCommand(const SafetyInput& in, Eigen::VectorXd* f,
                               SafetyDiagnostics* diag) const {
  if (f->size() != num_dofs()) f->resize(num_dofs());
  if (in.g.allFinite())
    *f = in.g;
  else
    f->setZero();
  if (diag == nullptr) return;
  *diag = SafetyDiagnostics{};
  internal::FillClosest(in.prox, diag);
  diag->V_c_hat = energy_bound();
  diag->zone = Zone::kFault;
  diag->fault = true;
}

double SafetyModule::ClosestDistance(const SafetyInput& in, Eigen::VectorXd* grad) const {
  const model::PairProximity& closest = in.prox.closest;
  if (!internal::HasPair(closest)) {
    grad->setZero();
    return std::numeric_limits<double>::infinity();
  }
  CheckPairSizes(closest);
  DistanceGradient(closest, *grad);
  return closest.distance;
}

void SafetyModule::CheckPairSizes(const model::PairProximity& pair) const {
  if (pair.J_i.cols() != num_dofs_ || pair.J_j.cols() != num_dofs_) {
    throw std::invalid_argument(
        "SafetyModule::Compute: Jacobians of pair (" +
        std::to_string(pair.body_i) + ", " + std::to_string(pair.body_j) +
        ") have " + std::to_string(pair.J_i.cols()) + " and " +
        std::to_string(pair.J_j.cols()) + " columns, expected " +
        std::to_string(num_dofs_));
  }
}

namespace internal {

// ---- Method "none": f = f_o. ----------------------------------------------

class PassThroughModule final : public SafetyModule {
 public:
  explicit PassThroughModule(int num_dofs)
      : SafetyModule(num_dofs), scratch_(num_dofs) {}

  void Compute(const SafetyInput& in, Eigen::VectorXd* f,
               SafetyDiagnostics* diag) override {
    CheckInputSizes(in);
    if (f->size() != num_dofs()) f->resize(num_dofs());
    *f = in.f_o;
    if (diag == nullptr) return;
    *diag = SafetyDiagnostics{};
    FillClosest(in.prox, diag);
    scratch_.noalias() = in.M * in.qdot;
    diag->T = 0.5 * in.qdot.dot(scratch_);
    diag->V_A = 0.0;
    diag->E_A = diag->T;
    diag->V_c_hat = energy_bound();
    diag->E_A_dot = in.qdot.dot(in.f_o) - in.qdot.dot(in.g);  // dT/dt
  }
  double energy_bound() const override {
    return std::numeric_limits<double>::infinity();
  }
  double ProximityCutoff() const override { return 0.0; }
  const char* name() const override { return ToString(method()); }
  Method method() const override { return Method::kNone; }

 private:
  Eigen::VectorXd scratch_;
};

void FillClosest(const model::Proximity& prox, SafetyDiagnostics* diag) {
  const model::PairProximity& c = prox.closest;
  diag->body_i = c.body_i;
  diag->body_j = c.body_j;
  diag->d_star = HasPair(c) ? c.distance
                            : std::numeric_limits<double>::infinity();
}

}  // namespace internal

std::unique_ptr<SafetyModule> MakeSafetyModule(Method method,
                                               const SafetyParams& params,
                                               int num_dofs) {
  if (num_dofs < 1) {
    throw std::invalid_argument("MakeSafetyModule: num_dofs = " +
                                std::to_string(num_dofs) + " violates >= 1");
  }
  const std::vector<std::string> errors = params.Validate(method);
  if (!errors.empty()) {
    std::string joined = std::string("MakeSafetyModule(") + ToString(method) +
                         "): invalid parameters:";
    for (const std::string& e : errors) joined += "\n  " + e;
    throw std::invalid_argument(joined);
  }
  switch (method) {
    case Method::kNone:
      return std::make_unique<internal::PassThroughModule>(num_dofs);
    case Method::kAp:
      return internal::MakeApModule(params.ap, num_dofs);
    case Method::kApPlus:
      return internal::MakeApPlusModule(params.ap_plus, num_dofs);
    case Method::kApPlusSwitch:
      return internal::MakeApPlusSwitchModule(params.ap_plus, num_dofs);
  }
  throw std::invalid_argument("MakeSafetyModule: unknown method");
}

}  // namespace apverify::analysis
