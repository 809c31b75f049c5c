#include "reports/counterexample_io.h"

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <vector>

#include "model/bounded_file.h"
#include "model/number_format.h"
#include "model/yaml_reader.h"
#include "model/file_hash.h"
#include "reports/atomic_file.h"
#include "reports/json_report.h"

namespace apverify::reports {

namespace {

nlohmann::json VectorJson(const Eigen::VectorXd& v) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

}  // namespace

nlohmann::json CounterexampleToJson(const analysis::Counterexample& c) {
  nlohmann::json j;
  j["format"] = "apverify-counterexample-1";
  j["version"] = c.version;
  j["scenario"] = {{"path", c.scenario_path},
                   {"name", c.scenario_name},
                   {"method", analysis::ToString(c.method)},
                   {"params", ParamsToJson(c.method, c.params)},
                   {"duration", c.duration},
                   {"control_rate", c.control_rate},
                   {"integrator_accuracy", c.integrator_accuracy},
                   {"integrator_type", analysis::ToString(c.integrator_type)}};
  j["optimizer"] = analysis::ToString(c.optimizer);
  j["seed"] = c.seed;
  j["budget"] = c.budget;
  j["simulation_index"] = c.simulation_index;
  j["search_space"] = {{"control_points", c.space.control_points},
                       {"interpolation", analysis::ToString(c.space.interpolation)},
                       {"effort_fraction", c.space.effort_fraction},
                       {"center_on_gravity", c.space.center_on_gravity},
                       {"search_reference", c.space.search_reference},
                       {"reference_radius", c.space.reference_radius},
                       {"search_start", c.space.search_start},
                       {"start_speed", c.space.start_speed},
                       {"lower", VectorJson(c.lower)},
                       {"upper", VectorJson(c.upper)}};
  j["x"] = VectorJson(c.x);
  nlohmann::json points = nlohmann::json::array();
  // The torques f, or the reference waypoints of the closed-loop controller.
  const char* value_key = c.space.search_reference ? "reference" : "f";
  for (size_t k = 0; k < c.torques.size(); ++k)
    points.push_back(
        {{"t", k < c.times.size() ? c.times[k] : 0.0}, {value_key, VectorJson(c.torques[k])}});
  j["control_points"] = points;
  j["start"] = {{"q", VectorJson(c.q0)}, {"qdot", VectorJson(c.qdot0)}};
  j["expected"] = {{"robustness", Number(c.expected_rho)},
                   {"energy_margin", Number(c.energy_margin)},
                   {"distance_margin", Number(c.distance_margin)},
                   {"classification", analysis::ToString(c.classification)},
                   {"broken_margin", analysis::ToString(c.broken)},
                   {"violation_time", Number(c.violation_time)}};
  j["inputs"] = {{"scenario_hash", c.scenario_hash},
                 {"robot_hash", c.robot_hash},
                 {"params_hash", c.params_hash}};
  return j;
}

namespace {

// FNV-1a of the document without its digest (nlohmann sorts the keys and
// writes every number in its shortest round-trip form: the text is
// canonical).
std::string Digest(nlohmann::json j) {
  j.erase("digest");
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx",
                static_cast<unsigned long long>(model::Fnv1a64(j.dump())));
  return hex;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> CounterexampleFiles(
    const std::string& path, const analysis::Counterexample& c, const nlohmann::json& corpus) {
  std::vector<std::pair<std::string, std::string>> files;
  analysis::Counterexample out = c;
  if (!c.effective_scenario_yaml.empty()) {
    // The run's own scenario file, beside the counterexample.
    std::string stem = path;
    if (stem.size() > 5 && stem.compare(stem.size() - 5, 5, ".json") == 0)
      stem.resize(stem.size() - 5);
    const std::string scenario = stem + ".scenario.yaml";
    files.emplace_back(scenario, c.effective_scenario_yaml);
    out.scenario_path = std::filesystem::absolute(scenario).lexically_normal().string();
    // model::HashFiles of the file as it will be written.
    uint64_t h = model::Fnv1a64(c.effective_scenario_yaml);
    h = model::Fnv1a64(std::string(1, '\xff'), h);
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
    out.scenario_hash = hex;
  }
  nlohmann::json j = CounterexampleToJson(out);
  if (!corpus.is_null()) j["corpus"] = corpus;
  j["digest"] = Digest(j);
  files.emplace_back(path, j.dump(2) + "\n");  // as WriteJson writes it
  return files;
}

void WriteCounterexample(const std::string& path, const analysis::Counterexample& c) {
  for (const auto& [file, text] : CounterexampleFiles(path, c)) WriteFileAtomically(file, text);
}

namespace {

// Limits of a counterexample file, checked before its numbers reach a
// library that asserts (Simbody's integrator accuracy) or sizes a buffer.
constexpr int kMaxJsonDepth = 16;            // the format nests 4 levels
constexpr long kMaxVectorSize = 100000;      // entries of x, lower, upper, ...
constexpr long kMaxControlPoints = 10000;    // search_space.control_points

struct TooDeep {};

// The value as a message shows it: a scalar's JSON, or the kind and size of
// a collection (never a dump of the whole of it).
std::string Short(const nlohmann::json& v) {
  if (v.is_array()) return "an array of " + std::to_string(v.size());
  if (v.is_object()) return "an object of " + std::to_string(v.size()) + " keys";
  std::string s = v.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

// Reads the recorded fields of one file, collecting every problem as
// "FILE: key K = V; RULE". Only the format's own keys are visited: nothing
// recurses over the document.
class CounterexampleReader {
 public:
  explicit CounterexampleReader(std::string path) : path_(std::move(path)) {}
  std::vector<std::string> errors;

  void Error(const std::string& key, const std::string& value, const std::string& rule) {
    errors.push_back(path_ + ": key " + key + " = " + value + "; " + rule);
  }
  // The child `name` of `node` ("" if missing, reported when required).
  const nlohmann::json* Child(const nlohmann::json& node, const std::string& key,
                              const char* name, bool required = true) {
    if (node.is_object()) {
      auto it = node.find(name);
      if (it != node.end()) return &*it;
    }
    if (required) errors.push_back(path_ + ": key " + Dot(key, name) + " is missing");
    return nullptr;
  }
  static std::string Dot(const std::string& key, const char* name) {
    return key.empty() ? std::string(name) : key + "." + name;
  }

  bool String(const nlohmann::json& node, const std::string& key, const char* name,
              std::string* out, bool required = true) {
    const nlohmann::json* v = Child(node, key, name, required);
    if (v == nullptr) return false;
    if (!v->is_string()) {
      Error(Dot(key, name), Short(*v), "must be a string");
      return false;
    }
    *out = v->get<std::string>();
    return true;
  }
  bool Bool(const nlohmann::json& node, const std::string& key, const char* name, bool* out) {
    const nlohmann::json* v = Child(node, key, name);
    if (v == nullptr) return false;
    if (!v->is_boolean()) {
      Error(Dot(key, name), Short(*v), "must be true or false");
      return false;
    }
    *out = v->get<bool>();
    return true;
  }
  // A number (JSON has no NaN or infinity; the parser refuses an overflow).
  bool Number(const nlohmann::json& node, const std::string& key, const char* name,
              double* out) {
    const nlohmann::json* v = Child(node, key, name);
    if (v == nullptr) return false;
    if (!v->is_number()) {
      Error(Dot(key, name), Short(*v), "must be a number");
      return false;
    }
    *out = v->get<double>();
    return true;
  }
  // A whole number in [lo, hi], read without a float-to-int cast.
  template <typename Int>
  bool Integer(const nlohmann::json& node, const std::string& key, const char* name, Int lo,
               Int hi, Int* out) {
    const nlohmann::json* v = Child(node, key, name);
    if (v == nullptr) return false;
    const std::string rule = "must be a whole number in [" + std::to_string(lo) + ", " +
                             std::to_string(hi) + "]";
    bool ok = false;
    // nlohmann holds a whole number >= 0 as unsigned, one < 0 as signed.
    if (v->is_number_unsigned()) {
      const auto u = v->get<std::uint64_t>();
      ok = u <= static_cast<std::uint64_t>(hi) &&
           (lo <= Int{0} || u >= static_cast<std::uint64_t>(lo));
      if (ok) *out = static_cast<Int>(u);
    } else if (v->is_number_integer()) {
      const auto i = v->get<std::int64_t>();
      ok = i < 0 && lo < Int{0} && i >= static_cast<std::int64_t>(lo);
      if (ok) *out = static_cast<Int>(i);
    }
    if (!ok) Error(Dot(key, name), Short(*v), rule);
    return ok;
  }
  // A list of at most kMaxVectorSize numbers.
  bool Vector(const nlohmann::json& node, const std::string& key, const char* name,
              Eigen::VectorXd* out, bool required = true) {
    const nlohmann::json* v = Child(node, key, name, required);
    if (v == nullptr) return false;
    const std::string k = Dot(key, name);
    if (!v->is_array() || static_cast<long>(v->size()) > kMaxVectorSize) {
      Error(k, Short(*v), "must be a list of at most " + std::to_string(kMaxVectorSize) +
                              " numbers");
      return false;
    }
    Eigen::VectorXd x(static_cast<Eigen::Index>(v->size()));
    for (size_t i = 0; i < v->size(); ++i) {
      const nlohmann::json& e = (*v)[i];
      if (!e.is_number()) {
        Error(k + "[" + std::to_string(i) + "]", Short(e), "must be a number");
        return false;
      }
      x[static_cast<Eigen::Index>(i)] = e.get<double>();
    }
    *out = std::move(x);
    return true;
  }

 private:
  std::string path_;
};

}  // namespace

analysis::Counterexample ReadCounterexample(const std::string& path) {
  std::string text;
  try {
    text = model::ReadBoundedFile(path, model::kMaxTextFileBytes);
  } catch (const model::FileError& e) {
    throw model::InputError({e.what()});
  }
  nlohmann::json j;
  try {
    // The depth is checked as the parser goes (it does not recurse; copies
    // and messages of a deep tree would): a deeper file is refused whole.
    j = nlohmann::json::parse(text, [](int depth, nlohmann::json::parse_event_t, nlohmann::json&) {
      if (depth > kMaxJsonDepth) throw TooDeep{};
      return true;
    });
  } catch (const TooDeep&) {
    throw model::InputError({path + ": nesting is deeper than " + std::to_string(kMaxJsonDepth) +
                             " levels (the limit)"});
  } catch (const std::exception& e) {
    throw model::InputError({path + ": not valid JSON: " + e.what()});
  }
  CounterexampleReader r(path);
  analysis::Counterexample c;
  if (!j.is_object()) throw model::InputError({path + ": must be a JSON object (a counterexample)"});
  r.String(j, "", "version", &c.version);
  std::string optimizer;
  if (r.String(j, "", "optimizer", &optimizer) &&
      !analysis::ParseOptimizer(optimizer, &c.optimizer))
    r.Error("optimizer", optimizer, "must be one of " + analysis::OptimizerNames());
  r.Integer<std::uint64_t>(j, "", "seed", 0, std::numeric_limits<std::uint64_t>::max(), &c.seed);
  r.Integer<long>(j, "", "budget", 0, std::numeric_limits<long>::max(), &c.budget);
  r.Integer<long>(j, "", "simulation_index", -1, std::numeric_limits<long>::max(),
                  &c.simulation_index);
  if (const nlohmann::json* sc = r.Child(j, "", "scenario")) {
    const std::string k = "scenario";
    r.String(*sc, k, "path", &c.scenario_path);
    r.String(*sc, k, "name", &c.scenario_name);
    std::string method;
    if (r.String(*sc, k, "method", &method) && !analysis::ParseMethod(method, &c.method))
      r.Error("scenario.method", method, "must be none, ap, ap+ or ap+switch");
    if (r.Number(*sc, k, "duration", &c.duration) &&
        !(c.duration > 0 && c.duration <= analysis::kMaxDurationS))
      r.Error("scenario.duration", model::FormatNumber(c.duration),
              "must be > 0 and at most " + model::FormatNumber(analysis::kMaxDurationS) + " s");
    // 0 records continuous control (replay checks that the scenario's is).
    if (r.Number(*sc, k, "control_rate", &c.control_rate) && c.control_rate != 0) {
      if (!(c.control_rate > 0 && c.control_rate <= analysis::kMaxControlRateHz))
        r.Error("scenario.control_rate", model::FormatNumber(c.control_rate),
                "must be 0 (continuous) or > 0 and at most " +
                    model::FormatNumber(analysis::kMaxControlRateHz) + " Hz");
      else if (c.duration > 0 && c.control_rate * c.duration < 1)
        r.Error("scenario.control_rate", model::FormatNumber(c.control_rate),
                "must be at least 1/duration (one control tick in the run)");
    }
    if (r.Number(*sc, k, "integrator_accuracy", &c.integrator_accuracy) &&
        !(c.integrator_accuracy > 0 && c.integrator_accuracy < 1))
      r.Error("scenario.integrator_accuracy", model::FormatNumber(c.integrator_accuracy),
              "must be > 0 and < 1 (a relative accuracy)");
    std::string type;
    if (r.String(*sc, k, "integrator_type", &type, false)) {
      c.has_integrator_type = analysis::ParseIntegratorType(type, &c.integrator_type);
      if (!c.has_integrator_type)
        r.Error("scenario.integrator_type", type,
                "must be one of " + analysis::IntegratorTypeNames());
    }
    const nlohmann::json* params = r.Child(*sc, k, "params", false);
    if (params != nullptr && r.errors.empty()) {
      try {
        c.params = ParamsFromJson(c.method, *params);
        c.has_params = true;
        for (const std::string& m : c.params.Validate(c.method))
          r.errors.push_back(path + ": key scenario.params: " + m);
      } catch (const std::invalid_argument& e) {
        r.errors.push_back(path + ": key scenario." + e.what());
      }
    }
  }
  if (const nlohmann::json* sp = r.Child(j, "", "search_space")) {
    const std::string k = "search_space";
    r.Integer<int>(*sp, k, "control_points", 1, static_cast<int>(kMaxControlPoints),
                   &c.space.control_points);
    std::string interp;
    if (r.String(*sp, k, "interpolation", &interp) &&
        !analysis::ParseInterpolation(interp, &c.space.interpolation))
      r.Error("search_space.interpolation", interp, "must be constant, linear or pchip");
    r.Number(*sp, k, "effort_fraction", &c.space.effort_fraction);
    r.Bool(*sp, k, "center_on_gravity", &c.space.center_on_gravity);
    // Absent in files written before the start and reference could be searched.
    if (sp->is_object() && sp->contains("search_reference")) {
      r.Bool(*sp, k, "search_reference", &c.space.search_reference);
      r.Number(*sp, k, "reference_radius", &c.space.reference_radius);
      r.Bool(*sp, k, "search_start", &c.space.search_start);
      r.Number(*sp, k, "start_speed", &c.space.start_speed);
    }
    // The search space's own rules (FalsifierOptions::Validate), named here.
    analysis::FalsifierOptions o;
    o.space = c.space;
    for (const analysis::OptionViolation& v : o.Validate())
      if (sp->contains(v.field)) r.Error(k + "." + v.field, v.value, v.rule);
    const bool has_lower = r.Vector(*sp, k, "lower", &c.lower);  // both read, each reported
    const bool has_upper = r.Vector(*sp, k, "upper", &c.upper);
    if (has_lower && has_upper) {
      if (c.lower.size() != c.upper.size())
        r.Error("search_space.upper", "a list of " + std::to_string(c.upper.size()),
                "must have as many entries as lower (" + std::to_string(c.lower.size()) + ")");
      else
        for (Eigen::Index i = 0; i < c.lower.size(); ++i)
          if (!(c.lower[i] <= c.upper[i]))
            r.Error("search_space.lower[" + std::to_string(i) + "]",
                    model::FormatNumber(c.lower[i]),
                    "must not be above upper (" + model::FormatNumber(c.upper[i]) + ")");
    }
  }
  r.Vector(j, "", "x", &c.x);
  if (const nlohmann::json* points = r.Child(j, "", "control_points")) {
    if (!points->is_array() || static_cast<long>(points->size()) > kMaxControlPoints) {
      r.Error("control_points", Short(*points),
              "must be a list of at most " + std::to_string(kMaxControlPoints) + " {t, f}");
    } else {
      const char* value = c.space.search_reference ? "reference" : "f";
      for (size_t i = 0; i < points->size(); ++i) {
        const std::string ki = "control_points[" + std::to_string(i) + "]";
        double t = 0;
        Eigen::VectorXd f;
        if (r.Number((*points)[i], ki, "t", &t) && !(t >= 0 && t <= analysis::kMaxDurationS))
          r.Error(ki + ".t", model::FormatNumber(t),
                  "must be >= 0 and at most " + model::FormatNumber(analysis::kMaxDurationS) +
                      " s");
        r.Vector((*points)[i], ki, value, &f);
        c.times.push_back(t);
        c.torques.push_back(std::move(f));
      }
    }
  }
  if (const nlohmann::json* st = r.Child(j, "", "start", false)) {
    r.Vector(*st, "start", "q", &c.q0);
    r.Vector(*st, "start", "qdot", &c.qdot0);
  }
  if (const nlohmann::json* ex = r.Child(j, "", "expected")) {
    // null: a number that was not finite when written.
    const auto optional = [&](const char* name, double* out) {
      const nlohmann::json* v = r.Child(*ex, "expected", name, false);
      if (v != nullptr && v->is_number()) *out = v->get<double>();
      else if (v != nullptr && !v->is_null())
        r.Error(std::string("expected.") + name, Short(*v), "must be a number or null");
    };
    optional("robustness", &c.expected_rho);
    optional("energy_margin", &c.energy_margin);
    optional("distance_margin", &c.distance_margin);
    std::string cls;
    if (r.String(*ex, "expected", "classification", &cls) &&
        !analysis::ParseViolation(cls, &c.classification))
      r.Error("expected.classification", cls,
              "must be none, guarantee, assumption, precondition, baseline, numerical or invalid");
    optional("violation_time", &c.violation_time);
    std::string margin;
    if (r.String(*ex, "expected", "broken_margin", &margin, false) &&
        !analysis::ParseMargin(margin, &c.broken))
      r.Error("expected.broken_margin", margin, "must be none, energy or distance");
  }
  // Required, each of them: a hash left out would skip its stale check.
  if (const nlohmann::json* in = r.Child(j, "", "inputs")) {
    for (auto [name, out] : {std::pair<const char*, std::string*>{"scenario_hash", &c.scenario_hash},
                             {"robot_hash", &c.robot_hash},
                             {"params_hash", &c.params_hash}})
      if (r.String(*in, "inputs", name, out) && out->empty())
        r.Error(std::string("inputs.") + name, "\"\"",
                "must be the input's hash (apverify writes it with the counterexample)");
  }
  c.digest_matches = j.contains("digest") && j["digest"].is_string() &&
                     j["digest"].get<std::string>() == Digest(j);
  std::vector<std::string>& errors = r.errors;
  if (errors.empty() && !c.space.search_reference && !c.space.search_start &&
      c.x.size() != c.space.control_points * c.lower.size())
    errors.push_back(path + ": key x has " + std::to_string(c.x.size()) +
                     " entries; the rule is control_points * dofs = " +
                     std::to_string(c.space.control_points * c.lower.size()));
  if (!errors.empty()) throw model::InputError(errors);
  return c;
}

}  // namespace apverify::reports
