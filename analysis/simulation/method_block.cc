#include "analysis/simulation/method_block.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "model/bounded_file.h"
#include "model/description.h"

namespace apverify::analysis {
namespace {

using model::Dot;
using model::YamlReader;

// Reads the fields of the table from the mapping `n` (keys `k`.field); a
// number missing where there are no defaults is an error naming it.
// The numbers the block leaves to Table 1 go to *defaulted.
template <typename Params>
void ReadFields(YamlReader& r, const YAML::Node& n, const std::string& k, bool table1,
                const std::vector<ParamField<Params>>& fields, Params* p,
                std::vector<std::string>* defaulted) {
  std::string missing;
  for (const ParamField<Params>& f : fields) {
    if (f.number && !n[f.key].IsDefined()) {
      if (table1) {
        defaulted->push_back(f.key);
      } else {
        missing += std::string(missing.empty() ? "" : ", ") + f.key;
        continue;
      }
    }
    if (f.number) p->*f.number = r.Number(n, k, f.key, p->*f.number);
    if (f.flag) p->*f.flag = r.Bool(n, k, f.key, p->*f.flag);
  }
  if (!missing.empty())
    r.ErrorAt(n.Mark(), k, "(missing " + missing + ")",
              "a robot other than the built-in M545 has no default safety parameters (Table 1 "
              "is the M545's): set " + missing);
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

// How many numeric fields the table has.
template <typename Params>
size_t NumberCount(const std::vector<ParamField<Params>>& fields) {
  size_t count = 0;
  for (const ParamField<Params>& f : fields) count += f.number != nullptr;
  return count;
}

}  // namespace

std::string DescribeParamsSource(const std::string& where, const std::vector<std::string>& defaulted,
                                 size_t numbers) {
  if (numbers == 0) return kNoParamsSource;
  if (defaulted.size() == numbers) return kTable1Source;
  std::string s = where;
  if (defaulted.empty()) return s;
  s += "; Table 1 for ";
  for (size_t i = 0; i < defaulted.size(); ++i) s += (i ? ", " : "") + defaulted[i];
  return s;
}

bool IsBuiltinRobot(const std::string& robot_path) {
  std::error_code ec;
  if (std::filesystem::equivalent(robot_path, model::BuiltinRobotPath(), ec)) return true;
  // A byte-identical copy of the built-in description is the built-in M545;
  // any edit makes it another robot, whose parameters must be explicit.
  // Read bounded (a regular file under the size cap): a FIFO or /dev/zero
  // named as the robot is refused by the description loader, not read here.
  const auto slurp = [](const std::string& path, std::string* out) {
    try {
      *out = model::ReadBoundedFile(path);
      return true;
    } catch (const std::exception&) {
      return false;
    }
  };
  std::string a, b;
  return slurp(robot_path, &a) && slurp(model::BuiltinRobotPath(), &b) && a == b;
}

bool ReadMethodBlock(YamlReader& r, const YAML::Node& n, const std::string& k, bool table1,
                     Method* method, SafetyParams* params, std::vector<ParamWarning>* warnings,
                     std::string* source) {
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
  std::vector<std::string> defaulted;
  size_t numbers = 0;
  switch (*method) {
    case Method::kNone:
      r.CheckMap(n, k, {"name"});
      break;
    case Method::kAp:
      CheckKeys(r, n, k, ApParamFields());
      ReadFields(r, n, k, table1, ApParamFields(), &params->ap, &defaulted);
      violations = params->ap.Violations();
      numbers = NumberCount(ApParamFields());
      break;
    case Method::kApPlus:
    case Method::kApPlusSwitch:
      CheckKeys(r, n, k, ApPlusParamFields());
      ReadFields(r, n, k, table1, ApPlusParamFields(), &params->ap_plus, &defaulted);
      violations = params->ap_plus.Violations();
      numbers = NumberCount(ApPlusParamFields());
      break;
  }
  *source = DescribeParamsSource(
      r.path() + ":" + std::to_string(n.Mark().line + 1) + " (" + k + ")", defaulted, numbers);
  // Values already reported (not numbers, not finite) would be reported twice.
  if (r.errors().size() != start) return false;
  for (const ParamViolation& v : violations) Report(r, n, k, v);
  *warnings = params->Warnings(*method);
  return r.errors().size() == start;
}

}  // namespace apverify::analysis
