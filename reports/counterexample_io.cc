#include "reports/counterexample_io.h"

#include <fstream>
#include <sstream>
#include <vector>

#include "model/yaml_reader.h"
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
                   {"classification", analysis::ToString(c.classification)}};
  return j;
}

void WriteCounterexample(const std::string& path, const analysis::Counterexample& c) {
  WriteJson(path, CounterexampleToJson(c));
}

analysis::Counterexample ReadCounterexample(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw model::InputError({path + ": cannot be opened"});
  std::stringstream ss;
  ss << in.rdbuf();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(ss.str());
  } catch (const std::exception& e) {
    throw model::InputError({path + ": not valid JSON: " + e.what()});
  }
  std::vector<std::string> errors;
  analysis::Counterexample c;
  // Reads j[a][b]... as T, recording a message naming the key on failure.
  auto get = [&](const nlohmann::json& node, const std::string& key, auto* out) {
    if (!node.is_object() || !node.contains(key)) {
      errors.push_back(path + ": key " + key + " is missing");
      return false;
    }
    try {
      node.at(key).get_to(*out);
      return true;
    } catch (const std::exception&) {
      errors.push_back(path + ": key " + key + " = " + node.at(key).dump() +
                       " has the wrong type");
      return false;
    }
  };
  auto vec = [&](const nlohmann::json& node, const std::string& key, Eigen::VectorXd* out) {
    std::vector<double> v;
    if (!get(node, key, &v)) return false;
    *out = Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<long>(v.size()));
    return true;
  };
  get(j, "version", &c.version);
  std::string optimizer;
  if (get(j, "optimizer", &optimizer) && !analysis::ParseOptimizer(optimizer, &c.optimizer))
    errors.push_back(path + ": key optimizer = " + optimizer + " must be one of " +
                     analysis::OptimizerNames());
  get(j, "seed", &c.seed);
  get(j, "budget", &c.budget);
  get(j, "simulation_index", &c.simulation_index);
  nlohmann::json sc, sp, ex;
  if (get(j, "scenario", &sc)) {
    get(sc, "path", &c.scenario_path);
    get(sc, "name", &c.scenario_name);
    std::string method;
    if (get(sc, "method", &method) && !analysis::ParseMethod(method, &c.method))
      errors.push_back(path + ": key scenario.method = " + method +
                       " must be none, ap, ap+ or ap+switch");
    get(sc, "duration", &c.duration);
    get(sc, "control_rate", &c.control_rate);
    get(sc, "integrator_accuracy", &c.integrator_accuracy);
    std::string type;
    if (sc.is_object() && sc.contains("integrator_type") && get(sc, "integrator_type", &type)) {
      c.has_integrator_type = analysis::ParseIntegratorType(type, &c.integrator_type);
      if (!c.has_integrator_type)
        errors.push_back(path + ": key scenario.integrator_type = " + type + " must be one of " +
                         analysis::IntegratorTypeNames());
    }
    if (sc.is_object() && sc.contains("params") && errors.empty()) {
      try {
        c.params = ParamsFromJson(c.method, sc["params"]);
        c.has_params = true;
      } catch (const std::invalid_argument& e) {
        errors.push_back(path + ": key scenario." + e.what());
      }
    }
  }
  if (get(j, "search_space", &sp)) {
    get(sp, "control_points", &c.space.control_points);
    std::string interp;
    if (get(sp, "interpolation", &interp) &&
        !analysis::ParseInterpolation(interp, &c.space.interpolation))
      errors.push_back(path + ": key search_space.interpolation = " + interp +
                       " must be constant, linear or pchip");
    get(sp, "effort_fraction", &c.space.effort_fraction);
    get(sp, "center_on_gravity", &c.space.center_on_gravity);
    // Absent in files written before the start and reference could be searched.
    if (sp.is_object() && sp.contains("search_reference")) {
      get(sp, "search_reference", &c.space.search_reference);
      get(sp, "reference_radius", &c.space.reference_radius);
      get(sp, "search_start", &c.space.search_start);
      get(sp, "start_speed", &c.space.start_speed);
    }
    vec(sp, "lower", &c.lower);
    vec(sp, "upper", &c.upper);
  }
  vec(j, "x", &c.x);
  nlohmann::json points;
  if (get(j, "control_points", &points)) {
    if (!points.is_array()) {
      errors.push_back(path + ": key control_points must be an array");
    } else {
      for (const auto& p : points) {
        double t = 0;
        Eigen::VectorXd f;
        get(p, "t", &t);
        vec(p, c.space.search_reference ? "reference" : "f", &f);
        c.times.push_back(t);
        c.torques.push_back(f);
      }
    }
  }
  if (j.contains("start")) {
    nlohmann::json st;
    if (get(j, "start", &st)) {
      vec(st, "q", &c.q0);
      vec(st, "qdot", &c.qdot0);
    }
  }
  if (get(j, "expected", &ex)) {
    if (ex.is_object() && ex.contains("robustness") && ex["robustness"].is_number())
      c.expected_rho = ex["robustness"].get<double>();
    if (ex.is_object() && ex.contains("energy_margin") && ex["energy_margin"].is_number())
      c.energy_margin = ex["energy_margin"].get<double>();
    if (ex.is_object() && ex.contains("distance_margin") && ex["distance_margin"].is_number())
      c.distance_margin = ex["distance_margin"].get<double>();
    std::string cls;
    if (get(ex, "classification", &cls) && !analysis::ParseViolation(cls, &c.classification))
      errors.push_back(path + ": key expected.classification = " + cls +
                       " must be none, guarantee, assumption or numerical");
  }
  if (errors.empty() && !c.space.search_reference && !c.space.search_start &&
      c.x.size() != c.space.control_points * c.lower.size())
    errors.push_back(path + ": key x has " + std::to_string(c.x.size()) +
                     " entries; the rule is control_points * dofs = " +
                     std::to_string(c.space.control_points * c.lower.size()));
  if (!errors.empty()) throw model::InputError(errors);
  return c;
}

}  // namespace apverify::reports
