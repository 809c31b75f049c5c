#include "analysis/simulation/method_block.h"

namespace apverify::analysis {
namespace {

using model::Dot;
using model::YamlReader;

// Reads the fields of the table from the mapping `n` (keys `k`.field).
template <typename Params>
void ReadFields(YamlReader& r, const YAML::Node& n, const std::string& k,
                const std::vector<ParamField<Params>>& fields, Params* p) {
  for (const ParamField<Params>& f : fields) {
    if (f.number) p->*f.number = r.Number(n, k, f.key, p->*f.number);
    if (f.flag) p->*f.flag = r.Bool(n, k, f.key, p->*f.flag);
  }
}

// Checks that `n` holds only "name" and the table's keys.
template <typename Params>
void CheckKeys(YamlReader& r, const YAML::Node& n, const std::string& k,
               const std::vector<ParamField<Params>>& fields) {
  std::vector<std::string> keys{"name"};
  for (const ParamField<Params>& f : fields) keys.push_back(f.key);
  r.CheckMap(n, k, keys);
}

// Records a parameter rule at the field's own node if the file sets it, else
// at the method (the value is then the default).
void Report(YamlReader& r, const YAML::Node& n, const std::string& k, const ParamViolation& v) {
  const YAML::Node at = n[v.field];
  if (at.IsDefined())
    r.Error(at, Dot(k, v.field), "violates " + v.rule);
  else
    r.ErrorAt(n.Mark(), Dot(k, v.field), model::FormatNumber(v.value) + " (default)",
              "violates " + v.rule);
}

}  // namespace

bool ReadMethodBlock(YamlReader& r, const YAML::Node& n, const std::string& k, Method* method,
                     SafetyParams* params, std::vector<ParamWarning>* warnings) {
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
  std::vector<ParamViolation> violations;
  switch (*method) {
    case Method::kNone:
      r.CheckMap(n, k, {"name"});
      break;
    case Method::kAp:
      CheckKeys(r, n, k, ApParamFields());
      ReadFields(r, n, k, ApParamFields(), &params->ap);
      violations = params->ap.Violations();
      break;
    case Method::kApPlus:
    case Method::kApPlusSwitch:
      CheckKeys(r, n, k, ApPlusParamFields());
      ReadFields(r, n, k, ApPlusParamFields(), &params->ap_plus);
      violations = params->ap_plus.Violations();
      break;
  }
  // Values already reported (not numbers, not finite) would be reported twice.
  if (r.errors().size() != start) return false;
  for (const ParamViolation& v : violations) Report(r, n, k, v);
  *warnings = params->Warnings(*method);
  return r.errors().size() == start;
}

}  // namespace apverify::analysis
