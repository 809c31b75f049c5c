// Switching a loaded scenario to another safety law (simulate --method,
// --params): the law's parameters are always explicit about their source.
#include <string>
#include <vector>

#include "analysis/simulation/method_block.h"
#include "analysis/simulation/scenario.h"
#include "model/yaml_reader.h"

namespace apverify::analysis {
namespace {

// AP+ and its basic switching law read the same parameters.
bool SameParameters(Method a, Method b) {
  const auto family = [](Method m) { return m == Method::kApPlusSwitch ? Method::kApPlus : m; };
  return family(a) == family(b);
}

// The numeric keys of a law (what another robot must set).
std::string NumericKeys(Method m) {
  std::string keys;
  const auto add = [&](const auto& fields) {
    for (const auto& f : fields)
      if (f.number) keys += std::string(keys.empty() ? "" : ", ") + f.key;
  };
  if (m == Method::kAp) add(ApParamFields());
  if (HasEnergyLaw(m)) add(ApPlusParamFields());
  return keys;
}

}  // namespace

void SwitchMethod(Scenario* s, const std::string& method_name, const std::string& params_file) {
  const bool builtin = IsBuiltinRobot(s->robot_path);
  if (!params_file.empty()) {
    model::YamlReader r(params_file);
    const YAML::Node n = r.Child(r.root(), "", "method", true);
    Method from_file = Method::kNone;
    SafetyParams params = s->params;
    std::vector<ParamWarning> warnings;
    std::string source;
    if (n.IsDefined() && ReadMethodBlock(r, n, "method", builtin, &from_file, &params,
                                         &warnings, &source)) {
      Method wanted = from_file;
      if (!method_name.empty() && (!ParseMethod(method_name, &wanted) ||
                                   !SameParameters(wanted, from_file)))
        r.Error(n["name"], "method.name",
                "must be the law --method asks for (" + method_name + ")");
      if (r.ok()) {
        s->method = wanted;
        s->params = params;
        s->warnings = warnings;
        s->params_source = source;
      }
    }
    r.ThrowIfErrors();
    return;
  }
  Method m;
  if (!ParseMethod(method_name, &m))
    throw model::InputError({"--method = " + method_name + "; must be none, ap, ap+ or ap+switch"});
  const Method before = s->method;
  s->method = m;
  if (SameParameters(m, before)) {
    s->warnings = s->params.Warnings(m);
    return;  // the scenario's own parameters, source unchanged
  }
  if (m == Method::kNone) {
    s->params_source = kNoParamsSource;
  } else if (builtin) {
    s->params = SafetyParams{};  // Table 1
    s->params_source = kTable1Source;
  } else {
    throw model::InputError(
        {s->source + ": --method = " + method_name + "; the scenario gives parameters for " +
         ToString(before) + " only, and a robot other than the built-in M545 has no default "
         "safety parameters (Table 1 is the M545's): give " + method_name + "'s " +
         NumericKeys(m) + " in a `method:` block of a file named by --params"});
  }
  const auto errors = s->params.Validate(m);
  if (!errors.empty()) throw model::InputError(errors);
  s->warnings = s->params.Warnings(m);
}

}  // namespace apverify::analysis
