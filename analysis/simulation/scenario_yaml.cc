#include "analysis/simulation/scenario_yaml.h"

#include <filesystem>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "model/number_format.h"
#include "model/robot_block.h"
#include "model/yaml_reader.h"

namespace apverify::analysis {
namespace {

template <class Params>
void WriteFields(const std::vector<ParamField<Params>>& fields, const Params& p, YAML::Node* m) {
  for (const ParamField<Params>& f : fields) {
    if (f.number) (*m)[f.key] = model::FormatNumber(p.*f.number);
    if (f.flag) (*m)[f.key] = p.*f.flag;
  }
}

YAML::Node MethodNode(Method method, const SafetyParams& p) {
  YAML::Node m;
  m["name"] = ToString(method);
  if (method == Method::kAp) WriteFields(ApParamFields(), p.ap, &m);
  if (HasEnergyLaw(method))
    WriteFields(ApPlusParamFields(), p.ap_plus, &m);
  return m;
}

}  // namespace

bool SameParams(Method method, const SafetyParams& a, const SafetyParams& b) {
  const auto same = [](const auto& fields, const auto& x, const auto& y) {
    for (const auto& f : fields) {
      if (f.number && !(x.*f.number == y.*f.number)) return false;
      if (f.flag && x.*f.flag != y.*f.flag) return false;
    }
    return true;
  };
  if (method == Method::kAp) return same(ApParamFields(), a.ap, b.ap);
  if (method == Method::kNone) return true;
  return same(ApPlusParamFields(), a.ap_plus, b.ap_plus);
}

bool DiffersFromItsFile(const Scenario& s) {
  Scenario file;
  try {
    file = LoadScenario(s.source);
  } catch (const std::exception&) {
    return false;
  }
  return file.method != s.method || !SameParams(s.method, file.params, s.params) ||
         file.duration != s.duration || file.control_rate != s.control_rate;
}

std::string EffectiveScenarioYaml(const Scenario& s, const std::string& comment) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(s.source);
  } catch (const YAML::Exception& e) {
    throw model::InputError({s.source + ": cannot read the scenario: " + e.what()});
  }
  if (root["robot"].IsDefined())
    root["robot"] = model::AbsoluteRobotBlock(
        root["robot"], std::filesystem::path(s.source).parent_path().string());
  root["method"] = MethodNode(s.method, s.params);
  root["duration"] = model::FormatNumber(s.duration);
  if (s.control_rate > 0) root["control_rate"] = model::FormatNumber(s.control_rate);
  else root["control_rate"] = "continuous";
  YAML::Emitter out;
  out << root;
  std::string text;
  std::istringstream lines(comment);
  for (std::string line; std::getline(lines, line);) text += "# " + line + "\n";
  return text + out.c_str() + "\n";
}

}  // namespace apverify::analysis
