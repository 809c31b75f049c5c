#pragma once
// Strict reading of YAML input files: every problem is collected with its
// file:line:column, the dotted key, the offending value and the rule it
// breaks, so that a user sees all of them at once. Internal to the project
// (it exposes yaml-cpp); public APIs take and return plain structs.
#include <cstddef>
#include <initializer_list>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

namespace apverify::model {

/// Largest YAML or JSON file read [bytes] (16 MiB; the shipped files are a few kB).
constexpr std::size_t kMaxTextFileBytes = std::size_t{16} << 20;
/// Deepest nesting of collections in a YAML document (the formats need 6).
constexpr int kMaxYamlDepth = 64;
/// Most nodes of a YAML document with its aliases expanded.
constexpr double kMaxYamlNodes = 2e6;

/// Parses a number as the YAML readers do: decimal or exponent notation (a
/// denormal such as 1e-320 included), or YAML's .inf, -.inf and .nan (which
/// the readers then name as not finite). False if `text` is not a number.
bool ParseNumber(const std::string& text, double* out);

/// Input that breaks one or more rules. what() holds every message, one a line.
class InputError : public std::runtime_error {
 public:
  explicit InputError(std::vector<std::string> messages);
  const std::vector<std::string>& messages() const { return messages_; }

 private:
  std::vector<std::string> messages_;
};

/// Collects the problems found while reading one file.
class YamlReader {
 public:
  /// Parses `path`. A file that cannot be opened or parsed, that is not a
  /// regular file or is over kMaxTextFileBytes, whose nesting is deeper than
  /// kMaxYamlDepth, whose aliases expand past kMaxYamlNodes or that repeats
  /// a key of a mapping is reported as an error (ok() is false and root() is
  /// null); nothing is read from a FIFO or a device.
  explicit YamlReader(std::string path);
  /// Parses text held in memory; `path` only names it in messages.
  YamlReader(std::string path, const std::string& text);

  const YAML::Node& root() const { return root_; }
  const std::string& path() const { return path_; }
  bool ok() const { return errors_.empty(); }
  const std::vector<std::string>& errors() const { return errors_; }
  /// Throws InputError with every message collected, if there is any.
  void ThrowIfErrors() const;

  /// Records "file:line:col: key = value; rule" at `at`.
  void Error(const YAML::Node& at, const std::string& key, const std::string& rule);
  /// Records an error that has no node (at the parent's position).
  void ErrorAt(const YAML::Mark& mark, const std::string& key, const std::string& value,
               const std::string& rule);

  /// Reports keys of `map` not in `allowed`. Returns false if `map` is not a map.
  bool CheckMap(const YAML::Node& map, const std::string& key,
                std::initializer_list<const char*> allowed);
  bool CheckMap(const YAML::Node& map, const std::string& key,
                const std::vector<std::string>& allowed);
  /// The child `name` of `map`; reports it when missing and required.
  YAML::Node Child(const YAML::Node& map, const std::string& key, const char* name,
                   bool required);

  /// Readers: each reports wrong types and non-finite numbers and returns the
  /// fallback then. `key` is the dotted key of the child, for messages.
  double Number(const YAML::Node& map, const std::string& key, const char* name,
                std::optional<double> fallback = std::nullopt);
  int Integer(const YAML::Node& map, const std::string& key, const char* name,
              std::optional<int> fallback = std::nullopt);
  bool Bool(const YAML::Node& map, const std::string& key, const char* name,
            std::optional<bool> fallback = std::nullopt);
  std::string String(const YAML::Node& map, const std::string& key, const char* name,
                     std::optional<std::string> fallback = std::nullopt);
  Eigen::Vector3d Vec3(const YAML::Node& map, const std::string& key, const char* name,
                       std::optional<Eigen::Vector3d> fallback = std::nullopt);
  /// A list of numbers of any length (or exactly `size` if size >= 0).
  std::vector<double> Numbers(const YAML::Node& map, const std::string& key, const char* name,
                              int size = -1, bool required = true);

  /// Reads a scalar node as a finite number; reports and returns NaN if not.
  double AsNumber(const YAML::Node& node, const std::string& key);
  Eigen::Vector3d AsVec3(const YAML::Node& node, const std::string& key);

  /// The scalar text of a node, or a short rendering of a collection.
  static std::string Render(const YAML::Node& node);

 private:
  void Load(const std::string& text);
  std::string Where(const YAML::Mark& mark) const;
  std::string path_;
  YAML::Node root_;
  std::vector<std::string> errors_;
};

/// "key[i]" and "key.child" helpers for dotted keys.
inline std::string Index(const std::string& key, size_t i) {
  return key + "[" + std::to_string(i) + "]";
}
inline std::string Dot(const std::string& key, const std::string& child) {
  return key.empty() ? child : key + "." + child;
}

}  // namespace apverify::model
