#pragma once
/// @file
/// The journals' JSON fields (reports/campaign_journal.cc,
/// reports/certify_journal.cc): numbers written exactly (shortest round
/// trip, non-finite ones as "inf", "-inf", "nan") and read back with every
/// bad field collected as "WHERE: key K = V; RULE".

#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace apverify::reports {

using nlohmann::json;

// A number exactly: finite as itself, else "nan", "inf" or "-inf".
inline json Exact(double x) {
  if (std::isfinite(x)) return x;
  if (std::isnan(x)) return "nan";
  return x > 0 ? "inf" : "-inf";
}

// Reads one record's fields, collecting "WHERE: key K = V; RULE".
struct JsonFieldReader {
  std::string where;
  std::vector<std::string> errors;

  const json* Get(const json& obj, const std::string& key, const std::string& path) {
    if (!obj.is_object() || !obj.contains(key)) {
      errors.push_back(where + ": key " + path + " missing");
      return nullptr;
    }
    return &obj.at(key);
  }
  void Bad(const std::string& path, const json& v, const std::string& rule) {
    std::string s = v.dump();
    if (s.size() > 60) s = s.substr(0, 57) + "...";
    errors.push_back(where + ": key " + path + " = " + s + "; " + rule);
  }
  double Double(const json& obj, const std::string& key, const std::string& path) {
    const json* v = Get(obj, key, path);
    if (v == nullptr) return NAN;
    if (v->is_number()) return v->get<double>();
    if (v->is_string()) {
      const std::string s = v->get<std::string>();
      if (s == "nan") return NAN;
      if (s == "inf") return INFINITY;
      if (s == "-inf") return -INFINITY;
    }
    Bad(path, *v, "must be a number, \"inf\", \"-inf\" or \"nan\"");
    return NAN;
  }
  long Long(const json& obj, const std::string& key, const std::string& path, long min) {
    const json* v = Get(obj, key, path);
    if (v == nullptr) return 0;
    if (v->is_number_integer() && v->get<long long>() >= min) return v->get<long>();
    Bad(path, *v, "must be an integer >= " + std::to_string(min));
    return 0;
  }
  bool Bool(const json& obj, const std::string& key, const std::string& path) {
    const json* v = Get(obj, key, path);
    if (v != nullptr && v->is_boolean()) return v->get<bool>();
    if (v != nullptr) Bad(path, *v, "must be true or false");
    return false;
  }
  std::string String(const json& obj, const std::string& key, const std::string& path) {
    const json* v = Get(obj, key, path);
    if (v != nullptr && v->is_string()) return v->get<std::string>();
    if (v != nullptr) Bad(path, *v, "must be a string");
    return "";
  }
};


}  // namespace apverify::reports
