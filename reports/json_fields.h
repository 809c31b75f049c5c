#pragma once
/// @file
/// The journals' JSON fields (reports/campaign_journal.cc,
/// reports/certify_journal.cc): numbers written exactly (shortest round
/// trip, non-finite ones as "inf", "-inf", "nan") and read back with every
/// bad field collected as "WHERE: key K = V; RULE".

#include <cmath>
#include <cstdint>
#include <initializer_list>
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
  static bool Has(const json& o, const std::string& key) {
    return o.is_object() && o.contains(key);
  }
  /// An enum by its ToString spelling (found by argument-dependent lookup).
  template <class E>
  void Enum(const json& o, const std::string& key, const std::string& path, E* out,
            std::initializer_list<E> values) {
    const std::string s = String(o, key, path);
    for (E v : values)
      if (s == ToString(v)) {
        *out = v;
        return;
      }
    if (Has(o, key)) Bad(path, o[key], "must name one of its kind's values");
  }
  std::vector<double> Doubles(const json& o, const std::string& key, const std::string& path) {
    std::vector<double> v;
    const json* a = Get(o, key, path);
    if (a == nullptr) return v;
    if (!a->is_array()) {
      Bad(path, *a, "must be a list of numbers");
      return v;
    }
    json holder = json::object();
    for (size_t i = 0; i < a->size(); ++i) {
      holder["x"] = (*a)[i];
      v.push_back(Double(holder, "x", path + "[" + std::to_string(i) + "]"));
    }
    return v;
  }
  std::vector<std::string> Strings(const json& o, const std::string& key,
                                   const std::string& path) {
    std::vector<std::string> v;
    const json* a = Get(o, key, path);
    if (a == nullptr) return v;
    if (!a->is_array()) {
      Bad(path, *a, "must be a list of strings");
      return v;
    }
    for (size_t i = 0; i < a->size(); ++i) {
      if ((*a)[i].is_string())
        v.push_back((*a)[i].get<std::string>());
      else
        Bad(path + "[" + std::to_string(i) + "]", (*a)[i], "must be a string");
    }
    return v;
  }
  const json& Array(const json& o, const std::string& key, const std::string& path) {
    static const json kEmpty = json::array();
    const json* a = Get(o, key, path);
    if (a != nullptr && a->is_array()) return *a;
    if (a != nullptr) Bad(path, *a, "must be a list");
    return kEmpty;
  }
  uint64_t Seed(const json& o, const std::string& key, const std::string& path) {
    const json* s = Get(o, key, path);
    if (s == nullptr) return 0;
    if (s->is_number_unsigned() || (s->is_number_integer() && s->get<long long>() >= 0))
      return s->get<uint64_t>();
    Bad(path, *s, "must be an integer >= 0");
    return 0;
  }
};


// Exact numbers as a JSON list.
inline json ExactNumbers(const std::vector<double>& v) {
  json a = json::array();
  for (double x : v) a.push_back(Exact(x));
  return a;
}

/// One key a journal's header is compared on: what the message calls it,
/// the key and (for a nested one) its sub-key.
struct HeaderKey {
  const char* what;
  const char* key;
  const char* sub;
};

/// One line per key whose value differs between a journal's header and
/// this run's ("WHAT: the journal's X, now Y"); a header that is not of
/// format 1 is one line naming `kind`.
inline std::vector<std::string> HeaderMismatches(const json& was, const json& now,
                                                 const std::string& kind,
                                                 std::initializer_list<HeaderKey> keys) {
  std::vector<std::string> out;
  if (!was.is_object() || was.value("format", 0) != 1) {
    out.push_back("the header is not an " + kind + " journal of format 1");
    return out;
  }
  const auto text = [](const json& o, const HeaderKey& k) -> std::string {
    if (!o.contains(k.key)) return "(absent)";
    const json& top = o[k.key];
    const json v = k.sub ? (top.is_object() && top.contains(k.sub) ? top[k.sub] : json()) : top;
    return v.is_string() ? v.get<std::string>() : v.dump();
  };
  for (const HeaderKey& k : keys) {
    const std::string x = text(was, k), y = text(now, k);
    if (x != y) out.push_back(std::string(k.what) + ": the journal's " + x + ", now " + y);
  }
  return out;
}

}  // namespace apverify::reports
