#include "analysis/safety/safety_params.h"

#include <cmath>
#include <iomanip>
#include <sstream>

namespace apverify::analysis {
namespace {

std::string Num(double value) {
  std::ostringstream out;
  out << std::setprecision(12) << value;
  return out.str();
}

// Appends "<prefix>.<field> = <value> violates <rule>" to *messages.
void Add(std::vector<std::string>* messages, const char* prefix,
         const char* field, double value, const std::string& rule) {
  messages->push_back(std::string(prefix) + "." + field + " = " + Num(value) +
                      " violates " + rule);
}

// Checks finiteness of a field; returns true if finite (so that the ordering
// rules are only evaluated on finite numbers and messages do not pile up).
bool CheckFinite(std::vector<std::string>* messages, const char* prefix,
                 const char* field, double value) {
  if (std::isfinite(value)) return true;
  Add(messages, prefix, field, value, std::string(field) + " finite");
  return false;
}

void CheckPositive(std::vector<std::string>* messages, const char* prefix,
                   const char* field, double value) {
  if (!CheckFinite(messages, prefix, field, value)) return;
  if (!(value > 0.0)) {
    Add(messages, prefix, field, value, std::string(field) + " > 0");
  }
}

}  // namespace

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

std::vector<std::string> ApParams::Validate() const {
  std::vector<std::string> messages;
  const char* p = "ApParams";
  CheckPositive(&messages, p, "d0", d0);        // eq. (7): d0 > 0
  CheckPositive(&messages, p, "alpha", alpha);  // eq. (7): alpha > 0
  CheckPositive(&messages, p, "kappa", kappa);  // eq. (9): kappa > 0
  return messages;
}

std::vector<std::string> ApPlusParams::Validate() const {
  std::vector<std::string> messages;
  const char* p = "ApPlusParams";
  CheckPositive(&messages, p, "d0", d0);            // eq. (14)
  CheckPositive(&messages, p, "alpha", alpha);      // eq. (14)
  CheckPositive(&messages, p, "kappa", kappa);      // eq. (17)
  CheckPositive(&messages, p, "epsilon", epsilon);  // eq. (16)
  CheckPositive(&messages, p, "a_max", a_max);      // eq. (26)
  CheckPositive(&messages, p, "f_max", f_max);      // eq. (18)
  if (CheckFinite(&messages, p, "gamma", gamma) && !(gamma > 1.0)) {
    Add(&messages, p, "gamma", gamma, "gamma > 1");  // eq. (21)
  }
  // eq. (23): 0 < d_end < d_start.
  const bool d_end_ok = CheckFinite(&messages, p, "d_end", d_end);
  const bool d_start_ok = CheckFinite(&messages, p, "d_start", d_start);
  if (d_end_ok && !(d_end > 0.0)) {
    Add(&messages, p, "d_end", d_end, "0 < d_end < d_start");
  }
  if (d_end_ok && d_start_ok && !(d_end < d_start)) {
    Add(&messages, p, "d_start", d_start,
        "0 < d_end < d_start (d_end = " + Num(d_end) + ")");
  }
  // eq. (19): 0 < E_A_trans < E_A_max.
  const bool trans_ok = CheckFinite(&messages, p, "E_A_trans", E_A_trans);
  const bool max_ok = CheckFinite(&messages, p, "E_A_max", E_A_max);
  if (trans_ok && !(E_A_trans > 0.0)) {
    Add(&messages, p, "E_A_trans", E_A_trans, "0 < E_A_trans < E_A_max");
  }
  if (trans_ok && max_ok && !(E_A_trans < E_A_max)) {
    Add(&messages, p, "E_A_max", E_A_max,
        "0 < E_A_trans < E_A_max (E_A_trans = " + Num(E_A_trans) + ")");
  }
  return messages;
}

std::vector<std::string> ApPlusParams::Warnings() const {
  std::vector<std::string> warnings;
  // Sec. 3.1: the guarantee needs E_A_max < V_c_hat = alpha d0 (eqs. 11, 14).
  if (std::isfinite(E_A_max) && std::isfinite(VcHat()) && E_A_max >= VcHat()) {
    warnings.push_back(
        "UNSAFE: ApPlusParams.E_A_max = " + Num(E_A_max) +
        " >= V_c_hat = alpha * d0 = " + Num(VcHat()) +
        ": the energy bound no longer excludes collisions (sec. 3.1 needs "
        "E_A_max < V_c_hat)");
  }
  if (!enable_damping) {
    warnings.push_back(
        "UNSAFE: ApPlusParams.enable_damping = false: f_D (eq. 17) is off, "
        "E_A no longer decreases strictly above E_A_max");
  }
  if (hold_omega_one) {
    warnings.push_back(
        "ABLATION: ApPlusParams.hold_omega_one = true: omega_A (eq. 16) held "
        "at 1, the potential force is never suppressed");
  }
  if (!enable_limiting) {
    warnings.push_back(
        "UNSAFE: ApPlusParams.enable_limiting = false: limiting stages 1 and 2 "
        "(eqs. 23-28) are off, f_o^L = f_o - g keeps pumping energy above "
        "E_A_max");
  }
  return warnings;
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

std::vector<std::string> SafetyParams::Warnings(Method method) const {
  switch (method) {
    case Method::kNone:
    case Method::kAp: return {};
    case Method::kApPlus: return ap_plus.Warnings();
    case Method::kApPlusSwitch: {
      // The switching law (13) has no omega_A and no limiting: keep only the
      // warnings about what it uses.
      std::vector<std::string> all = ap_plus.Warnings();
      std::vector<std::string> used;
      for (std::string& w : all) {
        if (w.find("hold_omega_one") == std::string::npos &&
            w.find("enable_limiting") == std::string::npos) {
          used.push_back(std::move(w));
        }
      }
      return used;
    }
  }
  return {};
}

}  // namespace apverify::analysis
