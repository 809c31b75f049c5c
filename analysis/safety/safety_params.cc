#include "analysis/safety/safety_params.h"

#include <cmath>

#include "model/number_format.h"

namespace apverify::analysis {
namespace {

// Records a violation of `rule` by `field` = `value`.
void Add(std::vector<ParamViolation>* out, const char* field, double value,
         const std::string& rule) {
  out->push_back({field, value, rule});
}

// Checks finiteness of a field; returns true if finite (so that the ordering
// rules are only evaluated on finite numbers and messages do not pile up).
bool CheckFinite(std::vector<ParamViolation>* out, const char* field, double value) {
  if (std::isfinite(value)) return true;
  Add(out, field, value, std::string(field) + " finite");
  return false;
}

void CheckPositive(std::vector<ParamViolation>* out, const char* field, double value) {
  if (!CheckFinite(out, field, value)) return;
  if (!(value > 0.0)) Add(out, field, value, std::string(field) + " > 0");
}

std::vector<std::string> Messages(const std::vector<ParamViolation>& v, const char* type) {
  std::vector<std::string> out;
  for (const ParamViolation& x : v) out.push_back(x.Message(type));
  return out;
}

ParamWarning Warn(ParamWarning::Kind kind, const char* field, const std::string& text) {
  return {kind, field,
          std::string(kind == ParamWarning::Kind::kUnsafe ? "UNSAFE: " : "ABLATION: ") + text};
}

}  // namespace

std::string ParamViolation::Message(const char* type) const {
  return std::string(type) + "." + field + " = " + model::FormatNumber(value) + " violates " + rule;
}

const char* ToString(Method method) {
  switch (method) {
    case Method::kNone: return "none";
    case Method::kAp: return "ap";
    case Method::kApPlus: return "ap+";
    case Method::kApPlusSwitch: return "ap+switch";
  }
  return "unknown";
}

bool ParseMethod(const std::string& text, Method* method) {
  for (Method m : {Method::kNone, Method::kAp, Method::kApPlus,
                   Method::kApPlusSwitch}) {
    if (text == ToString(m)) {
      *method = m;
      return true;
    }
  }
  return false;
}

std::vector<ParamViolation> ApParams::Violations() const {
  std::vector<ParamViolation> v;
  CheckPositive(&v, "d0", d0);        // eq. (7): d0 > 0
  CheckPositive(&v, "alpha", alpha);  // eq. (7): alpha > 0
  CheckPositive(&v, "kappa", kappa);  // eq. (9): kappa > 0
  return v;
}

std::vector<std::string> ApParams::Validate() const { return Messages(Violations(), "ApParams"); }

std::vector<ParamViolation> ApPlusParams::Violations() const {
  std::vector<ParamViolation> v;
  CheckPositive(&v, "d0", d0);            // eq. (14)
  CheckPositive(&v, "alpha", alpha);      // eq. (14)
  CheckPositive(&v, "kappa", kappa);      // eq. (17)
  CheckPositive(&v, "epsilon", epsilon);  // eq. (16)
  CheckPositive(&v, "a_max", a_max);      // eq. (26)
  CheckPositive(&v, "f_max", f_max);      // eq. (18)
  if (CheckFinite(&v, "gamma", gamma) && !(gamma > 1.0)) Add(&v, "gamma", gamma, "gamma > 1");  // eq. (21)
  // eq. (23): 0 < d_end < d_start.
  const bool d_end_ok = CheckFinite(&v, "d_end", d_end);
  const bool d_start_ok = CheckFinite(&v, "d_start", d_start);
  if (d_end_ok && !(d_end > 0.0)) Add(&v, "d_end", d_end, "0 < d_end < d_start");
  if (d_end_ok && d_start_ok && !(d_end < d_start))
    Add(&v, "d_start", d_start, "0 < d_end < d_start (d_end = " + model::FormatNumber(d_end) + ")");
  // eq. (19): 0 < E_A_trans < E_A_max.
  const bool trans_ok = CheckFinite(&v, "E_A_trans", E_A_trans);
  const bool max_ok = CheckFinite(&v, "E_A_max", E_A_max);
  if (trans_ok && !(E_A_trans > 0.0)) Add(&v, "E_A_trans", E_A_trans, "0 < E_A_trans < E_A_max");
  if (trans_ok && max_ok && !(E_A_trans < E_A_max))
    Add(&v, "E_A_max", E_A_max,
        "0 < E_A_trans < E_A_max (E_A_trans = " + model::FormatNumber(E_A_trans) + ")");
  return v;
}

std::vector<std::string> ApPlusParams::Validate() const {
  return Messages(Violations(), "ApPlusParams");
}

std::vector<ParamWarning> ApPlusParams::Warnings() const {
  using Kind = ParamWarning::Kind;
  std::vector<ParamWarning> w;
  // Sec. 3.1: the guarantee needs E_A_max < V_c_hat = alpha d0 (eqs. 11, 14).
  if (std::isfinite(E_A_max) && std::isfinite(VcHat()) && E_A_max >= VcHat())
    w.push_back(Warn(Kind::kUnsafe, "E_A_max",
                     "ApPlusParams.E_A_max = " + model::FormatNumber(E_A_max) +
                         " >= V_c_hat = alpha * d0 = " + model::FormatNumber(VcHat()) +
                         ": the energy bound no longer excludes collisions (sec. 3.1 needs "
                         "E_A_max < V_c_hat)"));
  if (!enable_damping)
    w.push_back(Warn(Kind::kUnsafe, "enable_damping",
                     "ApPlusParams.enable_damping = false: f_D (eq. 17) is off, E_A no longer "
                     "decreases strictly above E_A_max"));
  if (hold_omega_one)
    w.push_back(Warn(Kind::kAblation, "hold_omega_one",
                     "ApPlusParams.hold_omega_one = true: omega_A (eq. 16) held at 1, the "
                     "potential force is never suppressed"));
  if (!enable_limiting)
    w.push_back(Warn(Kind::kUnsafe, "enable_limiting",
                     "ApPlusParams.enable_limiting = false: limiting stages 1 and 2 (eqs. "
                     "23-28) are off, f_o^L = f_o - g keeps pumping energy above E_A_max"));
  return w;
}

std::vector<std::string> SafetyParams::Validate(Method method) const {
  switch (method) {
    case Method::kNone: return {};
    case Method::kAp: return ap.Validate();
    case Method::kApPlus:
    case Method::kApPlusSwitch: return ap_plus.Validate();
  }
  return {};
}

std::vector<ParamWarning> SafetyParams::Warnings(Method method) const {
  switch (method) {
    case Method::kNone:
    case Method::kAp: return {};
    case Method::kApPlus: return ap_plus.Warnings();
    case Method::kApPlusSwitch: {
      // The switching law (13) has no omega_A and no limiting: keep only the
      // warnings about what it uses.
      std::vector<ParamWarning> used;
      for (ParamWarning& w : ap_plus.Warnings())
        if (w.field != "hold_omega_one" && w.field != "enable_limiting") used.push_back(std::move(w));
      return used;
    }
  }
  return {};
}

const std::vector<ParamField<ApParams>>& ApParamFields() {
  static const std::vector<ParamField<ApParams>> fields{
      {"d0", &ApParams::d0, nullptr},
      {"alpha", &ApParams::alpha, nullptr},
      {"kappa", &ApParams::kappa, nullptr},
      {"enable_damping", nullptr, &ApParams::enable_damping},
  };
  return fields;
}

const std::vector<ParamField<ApPlusParams>>& ApPlusParamFields() {
  using P = ApPlusParams;
  static const std::vector<ParamField<P>> fields{
      {"d0", &P::d0, nullptr},
      {"d_start", &P::d_start, nullptr},
      {"d_end", &P::d_end, nullptr},
      {"alpha", &P::alpha, nullptr},
      {"kappa", &P::kappa, nullptr},
      {"epsilon", &P::epsilon, nullptr},
      {"E_A_trans", &P::E_A_trans, nullptr},
      {"E_A_max", &P::E_A_max, nullptr},
      {"a_max", &P::a_max, nullptr},
      {"f_max", &P::f_max, nullptr},
      {"gamma", &P::gamma, nullptr},
      {"enable_damping", nullptr, &P::enable_damping},
      {"hold_omega_one", nullptr, &P::hold_omega_one},
      {"enable_limiting", nullptr, &P::enable_limiting},
  };
  return fields;
}

std::vector<std::string> WarningTexts(const std::vector<ParamWarning>& warnings) {
  std::vector<std::string> out;
  for (const ParamWarning& w : warnings) out.push_back(w.text);
  return out;
}

bool AnyUnsafe(const std::vector<ParamWarning>& warnings) {
  for (const ParamWarning& w : warnings)
    if (w.kind == ParamWarning::Kind::kUnsafe) return true;
  return false;
}

}  // namespace apverify::analysis
