#include "analysis/certification/certify_config.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "analysis/falsification/options_yaml.h"
#include "analysis/simulation/method_block.h"
#include "model/number_format.h"
#include "model/robot_block.h"
#include "model/yaml_reader.h"

namespace apverify::analysis {
namespace {

namespace fs = std::filesystem;
using model::Dot;
using model::Index;
using model::InputError;
using model::YamlReader;

class ConfigParser {
 public:
  explicit ConfigParser(YamlReader* r) : r_(*r) {}

  CertifyConfig Parse() {
    CertifyConfig c;
    c.source = r_.path();
    c.inputs.push_back(r_.path());
    const YAML::Node& root = r_.root();
    if (!r_.CheckMap(root, "", {"name", "seed", "robot", "method", "scenarios", "experiments",
                                "falsification", "rate_sweep", "invariants", "scenario_duration",
                                "evidence_floor", "distance_bound", "precondition"}))
      return c;
    c.name = r_.String(root, "", "name");
    Seed(root, &c);
    Robot(root, &c);
    const YAML::Node m = r_.Child(root, "", "method", true);
    if (m.IsDefined())
      method_ok_ = ReadMethodBlock(r_, m, "method", IsBuiltinRobot(c.robot_path), &c.method,
                                   &c.params, &c.warnings, &c.params_source);
    c.scenarios = Scenarios(root, "", "scenarios", true, c);
    const double sd = Duration(root, "", "scenario_duration");
    if (sd > 0)
      for (Scenario& s : c.scenarios) s.duration = sd;
    Experiments(root, &c);
    Falsification(root, &c);
    RateSweep(root, &c);
    Invariants(root, &c);
    DistanceBound(root, &c);
    Precondition(root, &c);
    Floor(root, &c);
    return c;
  }

  std::vector<std::string> scenario_errors;

 private:
  void Seed(const YAML::Node& root, CertifyConfig* c) {
    const YAML::Node n = root["seed"];
    if (!n.IsDefined()) return;
    try {
      const std::string text = n.as<std::string>();
      size_t used = 0;
      const unsigned long long v = std::stoull(text, &used);
      if (used != text.size() || text.empty() || text[0] == '-') throw std::invalid_argument(text);
      c->seed = v;
    } catch (const std::exception&) {
      r_.Error(n, "seed", "must be an integer in [0, 2^64)");
    }
  }

  void Robot(const YAML::Node& root, CertifyConfig* c) {
    const YAML::Node node = root["robot"];
    const std::string name = node.IsDefined() ? YamlReader::Render(node) : "builtin";
    robot_mark_ = node.IsDefined() ? node.Mark() : root.Mark();
    if (!model::ReadRobotBlock(r_, root, &c->robot_source)) return;  // reported
    c->robot_path = c->robot_source.path;
    try {
      c->robot = model::LoadRobot(c->robot_source);
      c->inputs.insert(c->inputs.end(), c->robot.input_files.begin(), c->robot.input_files.end());
    } catch (const InputError& e) {
      r_.ErrorAt(robot_mark_, "robot", name,
                 "the robot description " + model::DescribeRobotSource(c->robot_source) +
                     " has " + std::to_string(e.messages().size()) +
                     " error(s), listed below");
      scenario_errors.insert(scenario_errors.end(), e.messages().begin(), e.messages().end());
    }
  }

  // A list of scenario files, loaded; the config's method replaces theirs.
  std::vector<Scenario> Scenarios(const YAML::Node& map, const std::string& parent,
                                  const char* name, bool required, CertifyConfig& c) {
    std::vector<Scenario> out;
    const std::string k = Dot(parent, name);
    const YAML::Node n = r_.Child(map, parent, name, required);
    if (!n.IsDefined()) return out;
    if (!n.IsSequence() || n.size() == 0) {
      r_.Error(n, k, "must be a non-empty list of scenario files");
      return out;
    }
    for (size_t i = 0; i < n.size(); ++i) {
      const std::string ki = Index(k, i);
      if (!n[i].IsScalar()) {
        r_.Error(n[i], ki, "must be a scenario file name");
        continue;
      }
      fs::path p(n[i].as<std::string>());
      if (p.is_relative()) p = fs::path(r_.path()).parent_path() / p;
      if (!fs::exists(p)) {
        r_.Error(n[i], ki, "no such file: " + p.string());
        continue;
      }
      try {
        Scenario s = LoadScenario(p.string());
        c.inputs.push_back(p.string());
        if (!c.robot_path.empty() && !model::SameRobotSource(s.robot_source, c.robot_source)) {
          r_.Error(n[i], ki,
                   "the scenario runs the robot " + model::DescribeRobotSource(s.robot_source) +
                       ", the config names " + model::DescribeRobotSource(c.robot_source) +
                       "; every scenario must run the config's robot");
          continue;
        }
        s.method = c.method;
        s.params = c.params;
        s.warnings = c.warnings;
        Integrator(n[i], ki, s);
        out.push_back(std::move(s));
      } catch (const InputError& e) {
        r_.Error(n[i], ki,
                 "the scenario has " + std::to_string(e.messages().size()) +
                     " error(s), listed below");
        scenario_errors.insert(scenario_errors.end(), e.messages().begin(), e.messages().end());
      }
    }
    return out;
  }

  double Positive(const YAML::Node& map, const std::string& key, const char* name,
                  double fallback, bool allow_zero = false) {
    const double v = r_.Number(map, key, name, fallback);
    if (std::isfinite(v) && (allow_zero ? v < 0 : !(v > 0)))
      r_.Error(map[name], Dot(key, name), allow_zero ? "must be >= 0" : "must be > 0");
    return v;
  }
  // A duration [s] in [0, kMaxDurationS]; 0 (the fallback) keeps the scenario's.
  double Duration(const YAML::Node& map, const std::string& key, const char* name) {
    const double v = Positive(map, key, name, 0, true);
    if (v > kMaxDurationS)
      r_.Error(map[name], Dot(key, name),
               "must be at most " + model::FormatNumber(kMaxDurationS) + " s");
    return v;
  }
  static constexpr int kMaxRateRuns = 64;  // the self-check runs twice probe_runs

  int PositiveInt(const YAML::Node& map, const std::string& key, const char* name, int fallback) {
    const int v = r_.Integer(map, key, name, fallback);
    if (v < 1) r_.Error(map[name], Dot(key, name), "must be an integer >= 1");
    return v;
  }

  void Experiments(const YAML::Node& root, CertifyConfig* c) {
    const YAML::Node n = root["experiments"];
    if (!n.IsDefined()) return;
    if (!r_.CheckMap(n, "experiments", {"enabled", "duration"})) return;
    c->experiments = r_.Bool(n, "experiments", "enabled", true);
    c->experiment_duration = Duration(n, "experiments", "duration");
  }

  void Falsification(const YAML::Node& root, CertifyConfig* c) {
    const std::string k = "falsification";
    const YAML::Node n = r_.Child(root, "", "falsification", true);
    if (!n.IsDefined()) return;
    FalsificationPlan& f = c->falsification;
    // The seed derives from the config's, the optimizer is the list's.
    if (!ReadFalsifierOptions(r_, n, k, {"scenarios", "optimizers", "runs"}, {"optimizer", "seed"},
                              &f.search) &&
        !n.IsMap())
      return;
    f.scenarios = Scenarios(n, k, "scenarios", true, *c);
    const YAML::Node opt = n["optimizers"];
    if (opt.IsDefined()) {
      f.optimizers.clear();
      if (!opt.IsSequence() || opt.size() == 0) {
        r_.Error(opt, Dot(k, "optimizers"), "must be a non-empty list of optimizer names");
      } else {
        for (size_t i = 0; i < opt.size(); ++i) {
          Optimizer o{};
          if (opt[i].IsScalar() && ParseOptimizer(opt[i].Scalar(), &o))
            f.optimizers.push_back(o);
          else
            r_.Error(opt[i], Index(Dot(k, "optimizers"), i), "must be one of " + OptimizerNames());
        }
      }
    }
    f.runs = PositiveInt(n, k, "runs", f.runs);
    if (f.search.space.search_start && method_ok_ && c->method != Method::kApPlus &&
        c->method != Method::kApPlusSwitch)
      r_.Error(n["search_start"], Dot(k, "search_start"),
               std::string("needs method ap+ or ap+switch (the safe start set is E_A <= "
                           "E_A_max); the config's method is ") + ToString(c->method));
  }

  void RateSweep(const YAML::Node& root, CertifyConfig* c) {
    const std::string k = "rate_sweep";
    const YAML::Node n = root["rate_sweep"];
    if (!n.IsDefined()) return;
    if (!r_.CheckMap(n, k, {"rates", "optimizer", "optimizers", "budget", "runs", "probe_runs",
                            "resolution", "max_probes", "required_rate"}))
      return;
    RateSweepPlan& s = c->rate_sweep;
    s.rates = r_.Numbers(n, k, "rates");
    for (size_t i = 0; i < s.rates.size(); ++i) {
      if (!(s.rates[i] > 0 && s.rates[i] <= kMaxControlRateHz))
        r_.Error(n["rates"][i], Index(Dot(k, "rates"), i),
                 "must be > 0 and at most " + model::FormatNumber(kMaxControlRateHz) + " [Hz]");
      else if (i > 0 && !(s.rates[i] > s.rates[i - 1]))
        r_.Error(n["rates"][i], Index(Dot(k, "rates"), i), "rates must be strictly ascending");
    }
    std::vector<std::string> names;
    if (n["optimizer"].IsDefined()) names.push_back(r_.String(n, k, "optimizer"));
    if (n["optimizers"].IsDefined()) {
      if (!n["optimizers"].IsSequence()) {
        r_.Error(n["optimizers"], Dot(k, "optimizers"), "must be a list of optimizer names");
      } else {
        for (size_t i = 0; i < n["optimizers"].size(); ++i)
          names.push_back(n["optimizers"][i].IsScalar() ? n["optimizers"][i].Scalar() : "");
      }
    }
    for (const std::string& name : names) {
      Optimizer o;
      if (!ParseOptimizer(name, &o))
        r_.Error(n["optimizers"].IsDefined() ? n["optimizers"] : n["optimizer"],
                 Dot(k, "optimizers"), "'" + name + "' must be one of " + OptimizerNames());
      else
        s.optimizers.push_back(o);
    }
    if (n["budget"].IsDefined()) s.budget = PositiveInt(n, k, "budget", 1);
    for (auto [name, field] : {std::pair<const char*, int*>{"runs", &s.runs},
                               {"probe_runs", &s.probe_runs}})
      if (n[name].IsDefined()) {
        *field = PositiveInt(n, k, name, *field);
        if (*field > kMaxRateRuns)
          r_.Error(n[name], Dot(k, name),
                   "must be an integer >= 1 and <= " + std::to_string(kMaxRateRuns));
      }
    if (n["resolution"].IsDefined()) {
      s.resolution = r_.Number(n, k, "resolution");
      if (std::isfinite(s.resolution) && !(s.resolution >= 0.01 && s.resolution <= 10))
        r_.Error(n["resolution"], Dot(k, "resolution"),
                 "must be in [0.01, 10] (relative: stop when slow / fast <= 1 + resolution)");
    }
    if (n["max_probes"].IsDefined()) s.max_probes = PositiveInt(n, k, "max_probes", 4);
    if (n["required_rate"].IsDefined()) {
      s.required_rate = r_.Number(n, k, "required_rate");
      if (std::isfinite(s.required_rate) &&
          !(s.required_rate > 0 && s.required_rate <= kMaxControlRateHz))
        r_.Error(n["required_rate"], Dot(k, "required_rate"),
                 "must be > 0 and at most " + model::FormatNumber(kMaxControlRateHz) + " [Hz]");
    }
  }

  void Invariants(const YAML::Node& root, CertifyConfig* c) {
    const std::string k = "invariants";
    const YAML::Node n = root["invariants"];
    if (!n.IsDefined()) return;
    if (!r_.CheckMap(n, k, {"energy_rise_tolerance", "limited_nominal_tolerance",
                            "distance_agreement_tolerance"}))
      return;
    InvariantTolerances& t = c->tolerances;
    t.energy_rise = Capped(n, k, "energy_rise_tolerance", t.energy_rise, kMaxEnergyRiseTolerance);
    t.limited_nominal =
        Capped(n, k, "limited_nominal_tolerance", t.limited_nominal, kMaxLimitedNominalTolerance);
    t.distance_agreement = Capped(n, k, "distance_agreement_tolerance", t.distance_agreement,
                                  kMaxDistanceAgreementTolerance);
  }

  // distance_bound: the continuous-time bound of d* between the ticks and
  // its refinement (defaults: DistanceBoundOptions).
  void DistanceBound(const YAML::Node& root, CertifyConfig* c) {
    const std::string k = "distance_bound";
    const YAML::Node n = root["distance_bound"];
    if (!n.IsDefined()) return;
    if (!r_.CheckMap(n, k, {"refine_budget", "acceleration_margin"})) return;
    DistanceBoundOptions& o = c->tolerances.distance_bound;
    const double budget = r_.Number(n, k, "refine_budget", static_cast<double>(o.refine_budget));
    if (std::isfinite(budget) && !(budget >= 0 && budget <= kMaxRefineBudget &&
                                   budget == std::floor(budget)))
      r_.Error(n["refine_budget"], Dot(k, "refine_budget"),
               "must be an integer in [0, " + std::to_string(kMaxRefineBudget) +
                   "] (d* samples per run; 0: no refinement)");
    else if (std::isfinite(budget))
      o.refine_budget = static_cast<long>(budget);
    const double kappa = r_.Number(n, k, "acceleration_margin", o.acceleration_margin);
    if (std::isfinite(kappa) && !(kappa >= 1 && kappa <= kMaxAccelerationMargin))
      r_.Error(n["acceleration_margin"], Dot(k, "acceleration_margin"),
               "must be >= 1 and at most " + model::FormatNumber(kMaxAccelerationMargin) +
                   " (assumption A3 of docs/distance_bound.md)");
    else if (std::isfinite(kappa))
      o.acceleration_margin = kappa;
  }

  // Certification judges dissipation per period against the integrator's
  // own error (docs/certification.md): an integrator without error control
  // bounds nothing, and a loose accuracy makes the derived tolerance as
  // large as the rises S4 excludes.
  void Integrator(const YAML::Node& at, const std::string& key, const Scenario& s) {
    if (s.integrator.type == IntegratorType::kEigenRk4)
      r_.Error(at, key,
               "the scenario integrates with eigen-rk4, which has no error control: certification "
               "needs an error-controlled integrator (rk-merson, eigen-rk-merson, ...) whose error "
               "on E_A per period it can bound");
    else if (s.integrator.accuracy > kMaxCertificationAccuracy)
      r_.Error(at, key,
               "the scenario's integrator.accuracy is " + model::FormatNumber(s.integrator.accuracy) +
                   "; certification needs at most " + model::FormatNumber(kMaxCertificationAccuracy) +
                   " (the dissipation check's tolerance and the recorded states' error grow with it)");
  }

  // precondition: the verified enclosure behind the sampled-data
  // precondition (defaults: bounds::EnclosureOptions).
  void Precondition(const YAML::Node& root, CertifyConfig* c) {
    const std::string k = "precondition";
    const YAML::Node n = root["precondition"];
    if (!n.IsDefined()) return;
    if (!r_.CheckMap(n, k, {"tolerance", "max_boxes"})) return;
    bounds::EnclosureOptions& o = c->enclosure;
    const double t = r_.Number(n, k, "tolerance", o.tolerance);
    if (std::isfinite(t) && !(t > 0 && t <= 0.2))
      r_.Error(n["tolerance"], Dot(k, "tolerance"),
               "must be > 0 and at most 0.2 (the relative gap a box may leave between a bound and "
               "the largest sample)");
    else if (std::isfinite(t))
      o.tolerance = t;
    const double b = r_.Number(n, k, "max_boxes", static_cast<double>(o.max_boxes));
    if (std::isfinite(b) && !(b >= 1 && b <= 1e9 && b == std::floor(b)))
      r_.Error(n["max_boxes"], Dot(k, "max_boxes"), "must be an integer in [1, 1e9]");
    else if (std::isfinite(b))
      o.max_boxes = static_cast<long>(b);
  }

  // A tolerance >= 0 and at most `cap`.
  double Capped(const YAML::Node& n, const std::string& k, const char* name, double fallback,
                double cap) {
    const double v = Positive(n, k, name, fallback, true);
    if (v > cap)
      r_.Error(n[name], Dot(k, name),
               "must be at most " + model::FormatNumber(cap) + " (a looser check certifies nothing)");
    return v;
  }

  // evidence_floor: the least evidence a PASS needs (defaults: EvidenceFloor).
  void Floor(const YAML::Node& root, CertifyConfig* c) {
    const std::string k = "evidence_floor";
    const YAML::Node n = root["evidence_floor"];
    if (!n.IsDefined()) return;
    if (!r_.CheckMap(n, k, {"falsification_simulations", "falsification_horizon",
                            "control_points", "suite_time"}))
      return;
    const EvidenceFloor d;
    EvidenceFloor& f = c->floor;
    f.falsification_simulations =
        r_.Integer(n, k, "falsification_simulations", static_cast<int>(d.falsification_simulations));
    f.falsification_horizon = Positive(n, k, "falsification_horizon", d.falsification_horizon, true);
    f.control_points = r_.Integer(n, k, "control_points", d.control_points);
    f.suite_time = Positive(n, k, "suite_time", d.suite_time, true);
    if (f.falsification_simulations < 1)
      r_.Error(n["falsification_simulations"], Dot(k, "falsification_simulations"), "must be >= 1");
    if (f.control_points < 1)
      r_.Error(n["control_points"], Dot(k, "control_points"), "must be >= 1");
    f.lowered = f.falsification_simulations < d.falsification_simulations ||
                f.falsification_horizon < d.falsification_horizon ||
                f.control_points < d.control_points || f.suite_time < d.suite_time;
  }

  YamlReader& r_;
  YAML::Mark robot_mark_;
  bool method_ok_{false};
};

}  // namespace

CertifyConfig LoadCertifyConfig(const std::string& path) {
  YamlReader reader(path);
  reader.ThrowIfErrors();
  ConfigParser parser(&reader);
  CertifyConfig c = parser.Parse();
  if (!reader.ok() || !parser.scenario_errors.empty()) {
    std::vector<std::string> all = reader.errors();
    all.insert(all.end(), parser.scenario_errors.begin(), parser.scenario_errors.end());
    throw InputError(std::move(all));
  }
  return c;
}

}  // namespace apverify::analysis
