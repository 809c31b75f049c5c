#include "analysis/simulation/method_block.h"

namespace apverify::analysis {
namespace {

using model::Dot;
using model::YamlReader;

// Maps "ApPlusParams.d_start = 0.2 violates 0 < d_end < d_start (...)" onto
// the method's node: at the field's own node if the file sets it, else at
// the method (the value is then the default).
void ParamRule(YamlReader& r, const YAML::Node& n, const std::string& k, const std::string& m) {
  const size_t dot = m.find('.'), eq = m.find(" = "), vio = m.find(" violates ");
  if (dot == std::string::npos || eq == std::string::npos || vio == std::string::npos ||
      !(dot < eq && eq < vio)) {
    r.Error(n, k, m);
    return;
  }
  const std::string field = m.substr(dot + 1, eq - dot - 1);
  const std::string value = m.substr(eq + 3, vio - eq - 3);
  const std::string rule = m.substr(vio + 1);
  const YAML::Node at = n[field];
  if (at.IsDefined())
    r.Error(at, Dot(k, field), rule);
  else
    r.ErrorAt(n.Mark(), Dot(k, field), value + " (default)", rule);
}

}  // namespace

bool ReadMethodBlock(YamlReader& r, const YAML::Node& n, const std::string& k, Method* method,
                     SafetyParams* params, std::vector<std::string>* warnings) {
  const size_t start = r.errors().size();
  if (!n.IsMap()) {
    r.Error(n, k, "must be a mapping of keys to values");
    return false;
  }
  const std::string name = r.String(n, k, "name");
  if (name.empty()) return false;
  if (!ParseMethod(name, method)) {
    r.Error(n["name"], Dot(k, "name"), "must be none, ap, ap+ or ap+switch");
    return false;
  }
  switch (*method) {
    case Method::kNone:
      r.CheckMap(n, k, {"name"});
      break;
    case Method::kAp: {
      r.CheckMap(n, k, {"name", "d0", "alpha", "kappa", "enable_damping"});
      ApParams& p = params->ap;
      p.d0 = r.Number(n, k, "d0", p.d0);
      p.alpha = r.Number(n, k, "alpha", p.alpha);
      p.kappa = r.Number(n, k, "kappa", p.kappa);
      p.enable_damping = r.Bool(n, k, "enable_damping", p.enable_damping);
      break;
    }
    case Method::kApPlus:
    case Method::kApPlusSwitch: {
      r.CheckMap(n, k, {"name", "d0", "d_start", "d_end", "alpha", "kappa", "epsilon",
                        "E_A_trans", "E_A_max", "a_max", "f_max", "gamma", "enable_damping",
                        "hold_omega_one", "enable_limiting"});
      ApPlusParams& p = params->ap_plus;
      p.d0 = r.Number(n, k, "d0", p.d0);
      p.d_start = r.Number(n, k, "d_start", p.d_start);
      p.d_end = r.Number(n, k, "d_end", p.d_end);
      p.alpha = r.Number(n, k, "alpha", p.alpha);
      p.kappa = r.Number(n, k, "kappa", p.kappa);
      p.epsilon = r.Number(n, k, "epsilon", p.epsilon);
      p.E_A_trans = r.Number(n, k, "E_A_trans", p.E_A_trans);
      p.E_A_max = r.Number(n, k, "E_A_max", p.E_A_max);
      p.a_max = r.Number(n, k, "a_max", p.a_max);
      p.f_max = r.Number(n, k, "f_max", p.f_max);
      p.gamma = r.Number(n, k, "gamma", p.gamma);
      p.enable_damping = r.Bool(n, k, "enable_damping", p.enable_damping);
      p.hold_omega_one = r.Bool(n, k, "hold_omega_one", p.hold_omega_one);
      p.enable_limiting = r.Bool(n, k, "enable_limiting", p.enable_limiting);
      break;
    }
  }
  // Values already reported (not numbers, not finite) would be reported twice.
  if (r.errors().size() != start) return false;
  for (const std::string& m : params->Validate(*method)) ParamRule(r, n, k, m);
  *warnings = params->Warnings(*method);
  return r.errors().size() == start;
}

}  // namespace apverify::analysis
