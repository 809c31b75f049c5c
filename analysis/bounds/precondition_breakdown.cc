// The sampled-data peak's terms (bounds B1-B3 of docs/sampled_data.md) and
// its sensitivity to the parameters.
#include "analysis/bounds/precondition_breakdown.h"

#include <algorithm>
#include <cmath>

namespace apverify::analysis {
namespace {

void Add(std::vector<PreconditionTerm>* terms, std::string name, std::string quantity,
         double value) {
  if (value != 0) terms->push_back({std::move(name), std::move(quantity), value, 0});
}

}  // namespace

PreconditionBreakdown BreakDownPrecondition(const SampledDataMaxima& m, Method method,
                                            const ApPlusParams& p, double rate) {
  PreconditionBreakdown out;
  out.bound = BoundSampledData(m, method, p, rate);
  if (std::isnan(out.bound.peak)) return out;
  const double h = 1 / rate;
  const double v_q = m.v_q, v_d = m.v_d, L_J = m.jacobian_lipschitz, a_d = m.a_d, a_q = m.a_q;
  const double alpha = p.alpha, Vc = p.VcHat();
  // S7: the held Jacobians' drift within the period.
  const double drift = (a_d + L_J * v_q * h * a_q) * h;
  // B2's growth rate of sqrt(E) under any command, split into its two parts.
  const double k_P = m.free_power / std::sqrt(m.energy), k_v = alpha * v_d / std::sqrt(m.energy);
  const double k = k_P + k_v;
  const auto any_command = [&](double E0) {
    const double s = std::sqrt(std::max(0.0, E0)) + k * h / 2;
    return s * s;
  };
  // B1: per period above E_A,max under the law's held command (eqs. 16, 17).
  std::vector<PreconditionTerm> b1;
  const bool omega_scaled = !p.hold_omega_one && method == Method::kApPlus;
  if (omega_scaled) {
    Add(&b1, "B1: the held potential force, omega_A x <= 1 / (4 epsilon) (eq. 16)", "epsilon",
        h * alpha / (4 * p.epsilon));
    Add(&b1, "B1: the held potential force, the Jacobians' drift", "a_d", h * alpha * drift);
  } else {
    Add(&b1, "B1: the held potential force, omega_A held at 1", "v_d", h * alpha * v_d);
    Add(&b1, "B1: the held potential force, the Jacobians' change", "L_J",
        h * alpha * L_J * v_q * v_q * h);
  }
  Add(&b1, "B1: V_A's own change over the period", "v_d", h * alpha * v_d);
  Add(&b1, "B1: gravity held over the period", "L_g", 0.5 * m.g_lipschitz * v_q * v_q * h * h);
  if (p.enable_damping)
    Add(&b1, "B1: the held damping (eq. 17)", "a_d", h * p.kappa * drift * drift / 4);
  double rise_above = 0;
  for (const PreconditionTerm& t : b1) rise_above += t.value;
  if (!p.enable_limiting && any_command(Vc) - Vc > rise_above) {
    b1 = {{"B1 without limiting: any command above E_A,max", "P", any_command(Vc) - Vc, 0}};
    rise_above = b1.front().value;
  }
  const bool limited = p.enable_limiting && method == Method::kApPlus;
  const double E0 = method == Method::kApPlusSwitch || !limited ? p.E_A_max : p.E_A_trans;
  const double from_below = any_command(E0);
  const double from_transition =
      limited ? std::max(p.E_A_max, p.E_A_trans + p.f_max * v_q * h) + rise_above : from_below;
  std::vector<PreconditionTerm>& t = out.terms;
  if (limited && from_transition > from_below) {
    out.branch = "B3";
    Add(&t, "B3: the limited command |f_o^L| <= f_max over the period (eq. 18)", "v_q",
        std::max(0.0, p.E_A_trans + p.f_max * v_q * h - p.E_A_max));
    for (const PreconditionTerm& x : b1)  // the period that crosses E_A,max and the one after
      Add(&t, x.name + " (x2: the crossing period and the next)", x.quantity, 2 * x.value);
  } else {
    out.branch = "B2";
    Add(&t, "B2: the free power P over the period", "P",
        std::sqrt(std::max(0.0, E0)) * k_P * h + k_P * k * h * h / 4);
    Add(&t, "B2: the potential's rate alpha v_d over the period", "v_d",
        std::sqrt(std::max(0.0, E0)) * k_v * h + k_v * k * h * h / 4);
    Add(&t, "B2: the tick's start below E_A,max (E_A,trans - E_A,max)", "-", E0 - p.E_A_max);
    for (const PreconditionTerm& x : b1) t.push_back(x);
  }
  double positive = 0;
  for (const PreconditionTerm& x : t) positive += std::max(0.0, x.value);
  double largest = 0;
  for (PreconditionTerm& x : t) {
    x.share = x.value > 0 && positive > 0 ? x.value / positive : 0;
    if (x.value > largest) largest = x.value, out.dominant_quantity = x.quantity;
  }
  // The parameters that leave V_c_hat, and so the maxima, as they are.
  const std::pair<const char*, double ApPlusParams::*> params[] = {
      {"E_A_max", &ApPlusParams::E_A_max}, {"E_A_trans", &ApPlusParams::E_A_trans},
      {"f_max", &ApPlusParams::f_max},     {"kappa", &ApPlusParams::kappa},
      {"epsilon", &ApPlusParams::epsilon}};
  for (const auto& [name, field] : params) {
    if (!(p.*field > 0)) continue;
    ApPlusParams q = p;
    q.*field *= 1.1;
    const SampledDataBound b = BoundSampledData(m, method, q, rate);
    out.sensitivities.push_back(
        {name, p.*field, b.peak - out.bound.peak, b.min_rate - out.bound.min_rate});
  }
  std::stable_sort(out.sensitivities.begin(), out.sensitivities.end(),
                   [](const PreconditionSensitivity& a, const PreconditionSensitivity& b) {
                     return std::abs(a.peak_change) > std::abs(b.peak_change);
                   });
  return out;
}

}  // namespace apverify::analysis
