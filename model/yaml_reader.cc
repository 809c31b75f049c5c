#include "model/yaml_reader.h"

#include <cmath>
#include <fstream>
#include <sstream>

namespace apverify::model {
namespace {

std::string Join(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += (out.empty() ? "" : "\n") + l;
  return out;
}

bool ParseDouble(const std::string& s, double* out) {
  // YAML spells infinities and NaN as .inf / .nan; they are read so that the
  // rule "must be finite" can name them.
  std::string t = s;
  for (auto& c : t) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (t == ".inf" || t == "+.inf") { *out = INFINITY; return true; }
  if (t == "-.inf") { *out = -INFINITY; return true; }
  if (t == ".nan") { *out = NAN; return true; }
  try {
    size_t used = 0;
    *out = std::stod(s, &used);
    return used == s.size();
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace

InputError::InputError(std::vector<std::string> messages)
    : std::runtime_error(Join(messages)), messages_(std::move(messages)) {}

YamlReader::YamlReader(std::string path) : path_(std::move(path)) {
  std::ifstream in(path_);
  if (!in) {
    errors_.push_back(path_ + ": cannot open the file");
    return;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    root_ = YAML::Load(ss.str());
  } catch (const YAML::Exception& e) {
    errors_.push_back(path_ + ":" + std::to_string(e.mark.line + 1) + ":" +
                      std::to_string(e.mark.column + 1) + ": not valid YAML: " + e.msg);
  }
}

YamlReader::YamlReader(std::string path, const std::string& text) : path_(std::move(path)) {
  try {
    root_ = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    errors_.push_back(path_ + ":" + std::to_string(e.mark.line + 1) + ":" +
                      std::to_string(e.mark.column + 1) + ": not valid YAML: " + e.msg);
  }
}

void YamlReader::ThrowIfErrors() const {
  if (!errors_.empty()) throw InputError(errors_);
}

std::string YamlReader::Where(const YAML::Mark& mark) const {
  if (mark.is_null()) return path_;
  return path_ + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

void YamlReader::Error(const YAML::Node& at, const std::string& key, const std::string& rule) {
  ErrorAt(at.IsDefined() ? at.Mark() : YAML::Mark::null_mark(), key, Render(at), rule);
}

void YamlReader::ErrorAt(const YAML::Mark& mark, const std::string& key,
                         const std::string& value, const std::string& rule) {
  errors_.push_back(Where(mark) + ": " + key + " = " + value + "; " + rule);
}

std::string YamlReader::Render(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "(missing)";
  if (node.IsScalar()) return node.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << node;
  std::string s = e.c_str();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

bool YamlReader::CheckMap(const YAML::Node& map, const std::string& key,
                          std::initializer_list<const char*> allowed) {
  return CheckMap(map, key, std::vector<std::string>(allowed.begin(), allowed.end()));
}

bool YamlReader::CheckMap(const YAML::Node& map, const std::string& key,
                          const std::vector<std::string>& allowed) {
  if (!map.IsMap()) {
    Error(map, key.empty() ? "(document)" : key, "must be a mapping of keys to values");
    return false;
  }
  for (const auto& kv : map) {
    const std::string name = kv.first.Scalar();
    bool known = false;
    for (const std::string& a : allowed) known = known || name == a;
    if (!known) {
      std::string list;
      for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
      ErrorAt(kv.first.Mark(), Dot(key, name), Render(kv.second),
              "unknown key (allowed: " + list + ")");
    }
  }
  return true;
}

YAML::Node YamlReader::Child(const YAML::Node& map, const std::string& key, const char* name,
                             bool required) {
  if (!map.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  YAML::Node child = map[name];
  if (!child.IsDefined() && required)
    ErrorAt(map.Mark(), Dot(key, name), "(missing)", "required key is missing");
  return child;
}

double YamlReader::AsNumber(const YAML::Node& node, const std::string& key) {
  double v = NAN;
  if (!node.IsScalar() || !ParseDouble(node.Scalar(), &v)) {
    Error(node, key, "must be a number");
    return NAN;
  }
  if (!std::isfinite(v)) {
    Error(node, key, "must be a finite number");
    return NAN;
  }
  return v;
}

double YamlReader::Number(const YAML::Node& map, const std::string& key, const char* name,
                          std::optional<double> fallback) {
  YAML::Node n = Child(map, key, name, !fallback.has_value());
  if (!n.IsDefined()) return fallback.value_or(NAN);
  return AsNumber(n, Dot(key, name));
}

int YamlReader::Integer(const YAML::Node& map, const std::string& key, const char* name,
                        std::optional<int> fallback) {
  YAML::Node n = Child(map, key, name, !fallback.has_value());
  if (!n.IsDefined()) return fallback.value_or(0);
  double v = AsNumber(n, Dot(key, name));
  if (std::isnan(v)) return fallback.value_or(0);
  if (v != std::floor(v) || std::abs(v) > 2e9) {
    Error(n, Dot(key, name), "must be a whole number");
    return fallback.value_or(0);
  }
  return static_cast<int>(v);
}

bool YamlReader::Bool(const YAML::Node& map, const std::string& key, const char* name,
                      std::optional<bool> fallback) {
  YAML::Node n = Child(map, key, name, !fallback.has_value());
  if (!n.IsDefined()) return fallback.value_or(false);
  const std::string s = n.IsScalar() ? n.Scalar() : "";
  if (s == "true") return true;
  if (s == "false") return false;
  Error(n, Dot(key, name), "must be true or false");
  return fallback.value_or(false);
}

std::string YamlReader::String(const YAML::Node& map, const std::string& key, const char* name,
                               std::optional<std::string> fallback) {
  YAML::Node n = Child(map, key, name, !fallback.has_value());
  if (!n.IsDefined()) return fallback.value_or("");
  if (!n.IsScalar() || n.Scalar().empty()) {
    Error(n, Dot(key, name), "must be a non-empty string");
    return fallback.value_or("");
  }
  return n.Scalar();
}

Eigen::Vector3d YamlReader::AsVec3(const YAML::Node& node, const std::string& key) {
  Eigen::Vector3d v = Eigen::Vector3d::Constant(NAN);
  if (!node.IsSequence() || node.size() != 3) {
    Error(node, key, "must be a list of 3 numbers");
    return v;
  }
  for (int i = 0; i < 3; ++i) v[i] = AsNumber(node[i], Index(key, i));
  return v;
}

Eigen::Vector3d YamlReader::Vec3(const YAML::Node& map, const std::string& key, const char* name,
                                 std::optional<Eigen::Vector3d> fallback) {
  YAML::Node n = Child(map, key, name, !fallback.has_value());
  if (!n.IsDefined()) return fallback.value_or(Eigen::Vector3d::Constant(NAN));
  return AsVec3(n, Dot(key, name));
}

std::vector<double> YamlReader::Numbers(const YAML::Node& map, const std::string& key,
                                        const char* name, int size, bool required) {
  YAML::Node n = Child(map, key, name, required);
  std::vector<double> out;
  if (!n.IsDefined()) return out;
  const std::string k = Dot(key, name);
  if (!n.IsSequence() || (size >= 0 && static_cast<int>(n.size()) != size)) {
    Error(n, k, size >= 0 ? "must be a list of " + std::to_string(size) + " numbers"
                          : "must be a list of numbers");
    return out;
  }
  for (size_t i = 0; i < n.size(); ++i) out.push_back(AsNumber(n[i], Index(k, i)));
  return out;
}

}  // namespace apverify::model
