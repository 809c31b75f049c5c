#include "model/yaml_reader.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>

#include <yaml-cpp/eventhandler.h>

#include "model/bounded_file.h"

namespace apverify::model {
namespace {

std::string Join(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += (out.empty() ? "" : "\n") + l;
  return out;
}

// Thrown by the scan below to stop at the first breach of a limit.
struct LimitBreach {
  YAML::Mark mark;
  std::string message;
};

// One pass over the parser's events before any node is built: bounds the
// nesting depth and the size of the document with every alias expanded (a
// "billion laughs" file is a few lines whose expansion is huge), refuses an
// alias to a node that contains it (a cycle) and records every duplicate key
// of a mapping (yaml-cpp keeps the first silently). Nothing here recurses.
class DocumentScan : public YAML::EventHandler {
 public:
  std::vector<std::pair<YAML::Mark, std::string>> duplicates;

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    Leaf(mark, anchor, nullptr);
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    if (anchor >= sizes_.size() || sizes_[anchor] < 0)
      throw LimitBreach{mark, "an alias refers to a node that contains it (a cycle); aliases "
                              "must refer to a complete earlier node"};
    Add(mark, sizes_[anchor]);
    Key(mark, nullptr);
  }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                const std::string& value) override {
    Leaf(mark, anchor, &value);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    Open(mark, anchor, false);
  }
  void OnSequenceEnd() override { Close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    Open(mark, anchor, true);
  }
  void OnMapEnd() override { Close(); }

 private:
  struct Frame {
    YAML::anchor_t anchor{0};
    bool map{false};
    std::size_t children{0};
    double nodes{1};  // this node and everything under it, aliases expanded
    std::set<std::string> keys;
  };

  void Anchor(YAML::anchor_t anchor, double size) {
    if (anchor == 0) return;
    if (sizes_.size() <= anchor) sizes_.resize(anchor + 1, -1);
    sizes_[anchor] = size;
  }
  void Add(const YAML::Mark& mark, double n) {
    total_ += n;
    if (!stack_.empty()) stack_.back().nodes += n;
    if (total_ > kMaxYamlNodes)
      throw LimitBreach{mark, "the document has more than " +
                                  std::to_string(static_cast<long>(kMaxYamlNodes)) +
                                  " nodes with its aliases expanded (the limit)"};
  }
  // A child of the innermost collection; in a mapping every other child is a key.
  void Key(const YAML::Mark& mark, const std::string* scalar) {
    if (stack_.empty()) return;
    Frame& f = stack_.back();
    const bool is_key = f.map && f.children % 2 == 0;
    ++f.children;
    if (is_key && scalar != nullptr && !f.keys.insert(*scalar).second)
      duplicates.push_back({mark, *scalar});
  }
  void Leaf(const YAML::Mark& mark, YAML::anchor_t anchor, const std::string* scalar) {
    Add(mark, 1);
    Key(mark, scalar);
    Anchor(anchor, 1);
  }
  void Open(const YAML::Mark& mark, YAML::anchor_t anchor, bool map) {
    Key(mark, nullptr);
    if (stack_.size() >= static_cast<std::size_t>(kMaxYamlDepth))
      throw LimitBreach{mark, "nesting is deeper than " + std::to_string(kMaxYamlDepth) +
                                  " levels (the limit)"};
    if (anchor != 0) Anchor(anchor, -1);  // open: an alias to it now is a cycle
    Frame f;
    f.anchor = anchor;
    f.map = map;
    stack_.push_back(std::move(f));
    total_ += 1;
  }
  void Close() {
    if (stack_.empty()) return;
    const double nodes = stack_.back().nodes;
    const YAML::anchor_t anchor = stack_.back().anchor;
    stack_.pop_back();
    if (!stack_.empty()) stack_.back().nodes += nodes;
    Anchor(anchor, nodes);
  }

  std::vector<Frame> stack_;
  std::vector<double> sizes_;  // by anchor id: the node's expanded size; -1 while open
  double total_{0};
};

}  // namespace

bool ParseNumber(const std::string& s, double* out) {
  // YAML spells infinities and NaN as .inf / .nan; they are read so that the
  // rule "must be finite" can name them.
  std::string t = s;
  for (auto& c : t) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (t == ".inf" || t == "+.inf") { *out = INFINITY; return true; }
  if (t == "-.inf") { *out = -INFINITY; return true; }
  if (t == ".nan") { *out = NAN; return true; }
  if (s.empty() || std::isspace(static_cast<unsigned char>(s[0]))) return false;
  // strtod, not stod: stod throws on ERANGE, which strtod also sets for a
  // denormal such as 1e-320 (a number) and for an overflow (returned as
  // +-HUGE_VAL = inf, which "must be finite" then names).
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size()) return false;
  *out = v;
  return true;
}

InputError::InputError(std::vector<std::string> messages)
    : std::runtime_error(Join(messages)), messages_(std::move(messages)) {}

YamlReader::YamlReader(std::string path) : path_(std::move(path)) {
  std::string text;
  try {
    text = ReadBoundedFile(path_, kMaxTextFileBytes);
  } catch (const FileError& e) {
    std::error_code ec;
    if (!std::filesystem::exists(std::filesystem::symlink_status(path_, ec)))
      errors_.push_back(path_ + ": cannot open the file: no such file");
    else
      errors_.push_back(e.what());
    return;
  }
  Load(text);
}

YamlReader::YamlReader(std::string path, const std::string& text) : path_(std::move(path)) {
  if (text.size() > kMaxTextFileBytes) {
    errors_.push_back("'" + path_ + "': size " + std::to_string(text.size()) +
                      " bytes is over the limit of " + std::to_string(kMaxTextFileBytes) +
                      " bytes");
    return;
  }
  Load(text);
}

void YamlReader::Load(const std::string& text) {
  const auto syntax = [this](const YAML::Exception& e) {
    errors_.push_back(path_ + ":" + std::to_string(e.mark.line + 1) + ":" +
                      std::to_string(e.mark.column + 1) + ": not valid YAML: " + e.msg);
  };
  // The limits first, on the parser's events: no node is built for a file
  // that breaks them.
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    DocumentScan scan;
    parser.HandleNextDocument(scan);
    for (const auto& [mark, key] : scan.duplicates)
      errors_.push_back(Where(mark) + ": " + key +
                        "; duplicate key (a key may appear once in a mapping)");
  } catch (const LimitBreach& b) {
    errors_.push_back(Where(b.mark) + ": " + b.message);
  } catch (const YAML::Exception& e) {
    syntax(e);
  }
  if (!errors_.empty()) return;
  try {
    root_ = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    syntax(e);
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
  if (!node.IsScalar() || !ParseNumber(node.Scalar(), &v)) {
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
