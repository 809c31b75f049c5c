#include "analysis/tuning/params_yaml.h"

#include <filesystem>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "model/number_format.h"
#include "model/robot_block.h"
#include "model/yaml_reader.h"

namespace apverify::analysis {
namespace {

using model::InputError;

// The AP+ method block of `p`, every key written, every number exact
// (shortest round trip).
YAML::Node MethodNode(const ApPlusParams& p) {
  YAML::Node m;
  m["name"] = "ap+";
  for (const ParamField<ApPlusParams>& f : ApPlusParamFields()) {
    if (f.number) m[f.key] = model::FormatNumber(p.*f.number);
    if (f.flag) m[f.key] = p.*f.flag;
  }
  return m;
}

YAML::Node LoadYamlFile(const std::string& path, const char* what) {
  // Through the strict reader (bounded, depth and aliases limited, no
  // duplicate keys), then the plain node for rewriting.
  model::YamlReader reader(path);
  reader.ThrowIfErrors();
  try {
    return YAML::Clone(reader.root());
  } catch (const YAML::Exception& e) {
    throw InputError({path + ": cannot read the " + std::string(what) + ": " + e.what()});
  }
}

// A relative file name of `base_path`'s folder made absolute (in place).
void Absolute(YAML::Node node, const std::string& base_path) {
  if (!node.IsDefined() || !node.IsScalar() || node.Scalar() == "builtin") return;
  std::filesystem::path p(node.Scalar());
  if (p.is_relative())
    node = std::filesystem::absolute(std::filesystem::path(base_path).parent_path() / p)
               .lexically_normal()
               .string();
}

// The robot: key (a file name or a block) naming the same files from anywhere.
void AbsoluteRobot(YAML::Node root, const std::string& base_path) {
  if (root["robot"].IsDefined())
    root["robot"] = model::AbsoluteRobotBlock(
        root["robot"], std::filesystem::path(base_path).parent_path().string());
}

std::string Emit(const YAML::Node& root, const std::string& comment) {
  YAML::Emitter out;
    out << root;
  std::string text;
  std::istringstream lines(comment);
  for (std::string line; std::getline(lines, line);) text += "# " + line + "\n";
  return text + out.c_str() + "\n";
}

}  // namespace

std::string ScenarioWithParamsYaml(const std::string& base_path, const ApPlusParams& p,
                                   const std::string& comment) {
  YAML::Node root = LoadYamlFile(base_path, "scenario");
  AbsoluteRobot(root, base_path);
  if (root["name"].IsDefined() && root["name"].IsScalar())
    root["name"] = root["name"].Scalar() + "_tuned";
  root["method"] = MethodNode(p);
  return Emit(root, comment);
}

std::string CertifyConfigWithParamsYaml(const std::string& config_path, const ApPlusParams& p,
                                        const std::string& comment) {
  YAML::Node root = LoadYamlFile(config_path, "certification config");
  AbsoluteRobot(root, config_path);
  for (YAML::Node list : {root["scenarios"], root["falsification"]["scenarios"]})
    if (list.IsDefined() && list.IsSequence())
      for (size_t i = 0; i < list.size(); ++i) Absolute(list[i], config_path);
  if (root["name"].IsDefined() && root["name"].IsScalar())
    root["name"] = root["name"].Scalar() + "_tuned";
  root["method"] = MethodNode(p);
  return Emit(root, comment);
}

}  // namespace apverify::analysis
