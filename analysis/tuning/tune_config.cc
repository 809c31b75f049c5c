#include "analysis/tuning/tune_config.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "analysis/falsification/options_yaml.h"
#include "analysis/falsification/statistics.h"
#include "model/number_format.h"
#include "model/yaml_reader.h"

namespace apverify::analysis {

namespace {

using model::Dot;
using model::Index;
using model::InputError;
using model::YamlReader;

std::string Resolve(const std::string& config_path, const std::string& file) {
  std::filesystem::path p(file);
  if (p.is_relative()) p = std::filesystem::path(config_path).parent_path() / p;
  return p.lexically_normal().string();
}

class TuneParser {
 public:
  explicit TuneParser(YamlReader* reader) : r_(*reader) {}

  TuneConfig Parse() {
    TuneConfig c;
    c.path = r_.path();
    const YAML::Node& root = r_.root();
    if (!r_.CheckMap(root, "", {"name", "seed", "base", "parameters", "constraints",
                                "objectives", "prior_weight", "static", "paths", "targets",
                                "lag", "smoothing", "solver", "plot", "falsify", "tradeoff"}))
      return c;
    c.name = r_.String(root, "", "name", std::string("tune"));
    const int seed = r_.Integer(root, "", "seed", 1);
    if (seed < 0) r_.Error(root["seed"], "seed", "must be >= 0");
    c.seed = static_cast<uint64_t>(std::max(0, seed));
    Base(root, &c);
    Parameters(root, &c);
    Constraints(root, &c);
    Objectives(root, &c);
    c.problem.prior_weight = r_.Number(root, "", "prior_weight", c.problem.prior_weight);
    if (c.problem.prior_weight < 0) r_.Error(root["prior_weight"], "prior_weight", "must be >= 0");
    Static(root, &c);
    Paths(root, &c);
    Targets(root, &c);
    Lags(root, &c);
    Smoothing(root, &c);
    Solver(root, &c);
    Plot(root, &c);
    Falsify(root, &c);
    Tradeoff(root, &c);
    CrossChecks(root, &c);
    return c;
  }

 private:
  // Loads a scenario named at `at`; its problems are listed after one line here.
  bool LoadScenarioAt(const YAML::Node& at, const std::string& key, const std::string& file,
                      Scenario* out) {
    const std::string path = Resolve(r_.path(), file);
    try {
      *out = LoadScenario(path);
      return true;
    } catch (const InputError& e) {
      r_.Error(at, key,
               "the scenario " + path + " has " + std::to_string(e.messages().size()) +
                   " error(s), listed below");
      for (const auto& m : e.messages()) extra_.push_back(m);
    }
    return false;
  }

  double PositiveNumber(const YAML::Node& map, const std::string& key, const char* name,
                        double fallback) {
    const double v = r_.Number(map, key, name, fallback);
    if (std::isfinite(v) && !(v > 0)) r_.Error(map[name], Dot(key, name), "must be > 0");
    return v;
  }

  void Base(const YAML::Node& root, TuneConfig* c) {
    const YAML::Node n = r_.Child(root, "", "base", true);
    if (!n.IsDefined()) return;
    const std::string file = r_.String(root, "", "base");
    if (file.empty()) return;
    c->base_path = Resolve(r_.path(), file);
    base_ok_ = LoadScenarioAt(n, "base", file, &c->base);
    if (base_ok_) {
      c->problem.initial = c->base.params.ap_plus;
      if (c->base.method != Method::kApPlus)
        r_.Error(n, "base",
                 std::string("its method is ") + ToString(c->base.method) +
                     "; must be ap+ (its parameters are the start of the fit)");
    }
  }

  void Parameters(const YAML::Node& root, TuneConfig* c) {
    const YAML::Node n = r_.Child(root, "", "parameters", true);
    if (!n.IsDefined()) return;
    if (!n.IsMap() || n.size() == 0) {
      r_.Error(n, "parameters",
               "must map parameter names (E_A_max, E_A_trans, d0, alpha, kappa, d_start, d_end, "
               "f_max, a_max) to {lower, upper}");
      return;
    }
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string name = it->first.Scalar();
      const std::string k = Dot("parameters", name);
      FreeParam f;
      if (!ParseTunedParam(name, &f.param)) {
        r_.Error(it->first, k,
                 "unknown parameter; must be E_A_max, E_A_trans, d0, alpha, kappa, d_start, "
                 "d_end, f_max or a_max");
        continue;
      }
      if (!r_.CheckMap(it->second, k, {"lower", "upper"})) continue;
      f.lower = r_.Number(it->second, k, "lower");
      f.upper = r_.Number(it->second, k, "upper");
      if (std::isfinite(f.lower) && !(f.lower > 0))
        r_.Error(it->second["lower"], Dot(k, "lower"), "must be > 0");
      if (std::isfinite(f.lower) && std::isfinite(f.upper) && !(f.upper > f.lower))
        r_.Error(it->second["upper"], Dot(k, "upper"),
                 "must be > lower (" + model::FormatNumber(f.lower) + ")");
      c->problem.free.push_back(f);
    }
    parameters_node_ = n;
  }

  void Constraints(const YAML::Node& root, TuneConfig* c) {
    const YAML::Node n = r_.Child(root, "", "constraints", false);
    if (!n.IsDefined()) return;
    const std::string k = "constraints";
    if (!r_.CheckMap(n, k, {"energy_margin", "energy_gap", "distance_gap"})) return;
    c->problem.energy_margin = PositiveNumber(n, k, "energy_margin", c->problem.energy_margin);
    c->problem.energy_gap = PositiveNumber(n, k, "energy_gap", c->problem.energy_gap);
    c->problem.distance_gap = PositiveNumber(n, k, "distance_gap", c->problem.distance_gap);
  }

  void Objectives(const YAML::Node& root, TuneConfig* c) {
    const YAML::Node n = r_.Child(root, "", "objectives", true);
    if (!n.IsDefined()) return;
    if (!n.IsSequence() || n.size() == 0) {
      r_.Error(n, "objectives", "must be a non-empty list of {metric, target, weight}");
      return;
    }
    for (size_t i = 0; i < n.size(); ++i) {
      const std::string k = Index("objectives", i);
      if (!r_.CheckMap(n[i], k, {"metric", "target", "weight"})) continue;
      Objective o;
      const std::string name = r_.String(n[i], k, "metric");
      if (!name.empty() && !ParseMetric(name, &o.metric)) {
        r_.Error(n[i]["metric"], Dot(k, "metric"),
                 "must be config_access, position_access, speed_budget, dynamic_reach or "
                 "tracking_lag");
        continue;
      }
      o.target = r_.Number(n[i], k, "target", o.metric == Metric::kTrackingLag ? 0.0 : 1.0);
      o.weight = PositiveNumber(n[i], k, "weight", 1.0);
      c->problem.objectives.push_back(o);
      objective_nodes_.push_back(n[i]);
      objective_index_.push_back(i);
    }
  }

  void Static(const YAML::Node& root, TuneConfig* c) {
    const YAML::Node n = r_.Child(root, "", "static", false);
    const std::string k = "static";
    if (n.IsDefined() && r_.CheckMap(n, k, {"samples", "voxel", "body", "point"})) {
      c->samples = r_.Integer(n, k, "samples", c->samples);
      if (c->samples < 1 || c->samples > 10000000)
        r_.Error(n["samples"], Dot(k, "samples"), "must be >= 1 and at most 10000000");
      c->voxel = PositiveNumber(n, k, "voxel", c->voxel);
      // The voxel index is p / voxel as a long: bounded so that it fits.
      if (c->voxel > 0 && !(c->voxel >= 1e-6 && c->voxel <= 1e3))
        r_.Error(n["voxel"], Dot(k, "voxel"), "must be in [1e-06, 1000] m");
      if (n["body"].IsDefined()) {
        const std::string body = r_.String(n, k, "body");
        if (base_ok_ && !body.empty()) {
          c->body = c->base.robot().FindBody(body);
          if (c->body < 0)
            r_.Error(n["body"], Dot(k, "body"), "names no body of robot " + c->base.robot().name);
        }
        c->point = r_.Vec3(n, k, "point", Eigen::Vector3d::Zero());
        return;
      }
      if (n["point"].IsDefined())
        r_.Error(n["point"], Dot(k, "point"), "needs static.body (the body the point is on)");
    }
    // Default: the base scenario's tracked point.
    if (base_ok_) {
      if (c->base.controller.type == ControllerSpec::Type::kTaskPd) {
        c->body = c->base.controller.task_pd.body;
        c->point = c->base.controller.task_pd.p_B;
      } else {
        r_.ErrorAt(root.Mark(), "static.body", "(none)",
                   "must be given: the base scenario's controller tracks no point");
      }
    }
  }

  void Paths(const YAML::Node& root, TuneConfig* c) {
    const YAML::Node n = r_.Child(root, "", "paths", false);
    if (!n.IsDefined()) return;
    if (!n.IsSequence()) {
      r_.Error(n, "paths", "must be a list of scenario files");
      return;
    }
    for (size_t i = 0; i < n.size(); ++i) {
      const std::string k = Index("paths", i);
      if (!n[i].IsScalar() || n[i].Scalar().empty()) {
        r_.Error(n[i], k, "must be a scenario file");
        continue;
      }
      const std::string file = n[i].Scalar();
      Scenario s;
      if (LoadScenarioAt(n[i], k, file, &s)) {
        c->path_files.push_back(Resolve(r_.path(), file));
        c->paths.push_back(std::move(s));
      }
    }
  }

  // {scenario, name, duration, tolerance, p}; p replaces the reference's last
  // waypoint (task_pd only).
  bool RunSpec(const YAML::Node& node, const std::string& k, bool allow_point, std::string* name,
               Scenario* s, double* tolerance) {
    if (allow_point) {
      if (!r_.CheckMap(node, k, {"scenario", "name", "duration", "tolerance", "p"})) return false;
    } else if (!r_.CheckMap(node, k, {"scenario", "name", "duration", "tolerance"})) {
      return false;
    }
    const std::string file = r_.String(node, k, "scenario");
    if (file.empty()) return false;
    *name = r_.String(node, k, "name", std::filesystem::path(file).stem().string());
    *tolerance = PositiveNumber(node, k, "tolerance", 0.05);
    const bool has_duration = node["duration"].IsDefined();
    const double duration = has_duration ? PositiveNumber(node, k, "duration", 1.0) : 0.0;
    if (duration > kMaxDurationS)
      r_.Error(node["duration"], Dot(k, "duration"),
               "must be at most " + model::FormatNumber(kMaxDurationS) + " s");
    if (!LoadScenarioAt(node["scenario"], Dot(k, "scenario"), file, s)) return false;
    if (s->controller.type != ControllerSpec::Type::kTaskPd) {
      r_.Error(node["scenario"], Dot(k, "scenario"),
               "its controller must be task_pd (a tracked point with a reference)");
      return false;
    }
    if (has_duration && duration > 0) s->duration = duration;
    if (allow_point && node["p"].IsDefined()) {
      const Eigen::Vector3d p = r_.Vec3(node, k, "p");
      if (!p.allFinite()) return false;
      const Trajectory& ref = s->controller.task_pd.reference;
      std::vector<Eigen::VectorXd> values = ref.values();
      values.back() = p;
      s->controller.task_pd.reference = Trajectory(ref.times(), values, ref.interpolation());
    }
    return true;
  }

  void Targets(const YAML::Node& root, TuneConfig* c) {
    const YAML::Node n = r_.Child(root, "", "targets", false);
    if (!n.IsDefined()) return;
    if (!n.IsSequence()) {
      r_.Error(n, "targets", "must be a list of {scenario, p, duration, tolerance, name}");
      return;
    }
    for (size_t i = 0; i < n.size(); ++i) {
      ReachTarget t;
      if (RunSpec(n[i], Index("targets", i), true, &t.name, &t.scenario, &t.tolerance))
        c->targets.push_back(std::move(t));
    }
  }

  void Lags(const YAML::Node& root, TuneConfig* c) {
    const YAML::Node n = r_.Child(root, "", "lag", false);
    if (!n.IsDefined()) return;
    if (!n.IsSequence()) {
      r_.Error(n, "lag", "must be a list of {scenario, duration, tolerance, name}");
      return;
    }
    for (size_t i = 0; i < n.size(); ++i) {
      LagCase l;
      if (RunSpec(n[i], Index("lag", i), false, &l.name, &l.scenario, &l.tolerance))
        c->lags.push_back(std::move(l));
    }
  }

  void Smoothing(const YAML::Node& root, TuneConfig* c) {
    const YAML::Node n = r_.Child(root, "", "smoothing", false);
    if (!n.IsDefined()) return;
    const std::string k = "smoothing";
    if (!r_.CheckMap(n, k, {"distance", "energy", "error"})) return;
    c->widths.distance = PositiveNumber(n, k, "distance", c->widths.distance);
    c->widths.energy = PositiveNumber(n, k, "energy", c->widths.energy);
    c->widths.error = PositiveNumber(n, k, "error", c->widths.error);
  }

  void Solver(const YAML::Node& root, TuneConfig* c) {
    const YAML::Node n = r_.Child(root, "", "solver", false);
    if (!n.IsDefined()) return;
    const std::string k = "solver";
    if (!r_.CheckMap(n, k, {"max_iterations", "fd_step", "static_fd_step",
                            "function_tolerance", "max_wall_s", "threads", "plant"}))
      return;
    TuningProblem& p = c->problem;
    p.max_iterations = r_.Integer(n, k, "max_iterations", p.max_iterations);
    if (p.max_iterations < 1 || p.max_iterations > 1000000)
      r_.Error(n["max_iterations"], Dot(k, "max_iterations"), "must be >= 1 and at most 1000000");
    p.fd_step = PositiveNumber(n, k, "fd_step", p.fd_step);
    if (p.fd_step >= 0.5)
      r_.Error(n["fd_step"], Dot(k, "fd_step"), "must be < 0.5 (of the parameter's interval)");
    p.static_fd_step = PositiveNumber(n, k, "static_fd_step", p.static_fd_step);
    if (p.static_fd_step >= 0.5)
      r_.Error(n["static_fd_step"], Dot(k, "static_fd_step"),
               "must be < 0.5 (of the parameter's interval)");
    p.function_tolerance = PositiveNumber(n, k, "function_tolerance", p.function_tolerance);
    c->threads = r_.Integer(n, k, "threads", c->threads);
    if (c->threads < 1 || c->threads > 256)
      r_.Error(n["threads"], Dot(k, "threads"), "must be >= 1 and at most 256");
    const std::string plant = r_.String(n, k, "plant", PlantName(c->plant));
    IntegratorType type{};
    if (plant == "scenario")
      c->plant.reset();
    else if (ParseIntegratorType(plant, &type) && IsFastPlant(type))
      c->plant = type;
    else
      r_.Error(n["plant"], Dot(k, "plant"),
               "must be eigen-rk-merson, eigen-rk4 (the fast plant) or scenario (each "
               "scenario's own integrator)");
    c->max_wall_s = PositiveNumber(n, k, "max_wall_s", c->max_wall_s);
  }

  void Plot(const YAML::Node& root, TuneConfig* c) {
    if (!c->problem.free.empty()) c->plot_param = c->problem.free.front().param;
    const YAML::Node n = r_.Child(root, "", "plot", false);
    if (!n.IsDefined()) return;
    const std::string k = "plot";
    if (!r_.CheckMap(n, k, {"param", "points"})) return;
    if (n["param"].IsDefined()) {
      const std::string name = r_.String(n, k, "param");
      if (!ParseTunedParam(name, &c->plot_param) || !FindFree(c->problem, c->plot_param))
        r_.Error(n["param"], Dot(k, "param"), "must be one of the tuned parameters");
    }
    c->plot_points = r_.Integer(n, k, "points", c->plot_points);
    if (c->plot_points < 2 || c->plot_points > 100000)
      r_.Error(n["points"], Dot(k, "points"), "must be >= 2 and at most 100000");
  }

  void Falsify(const YAML::Node& root, TuneConfig* c) {
    const YAML::Node n = r_.Child(root, "", "falsify", true);
    if (!n.IsDefined()) return;
    const std::string k = "falsify";
    TuneFalsifySpec& f = c->falsify;
    f.options.budget = 30;
    // The seed derives from the config's; the threads are the solver's.
    ReadFalsifierOptions(r_, n, k, {"scenario"}, {"seed", "threads"}, &f.options);
    if (!n.IsMap()) return;
    const std::string file = r_.String(n, k, "scenario");
    if (!file.empty() && LoadScenarioAt(n["scenario"], Dot(k, "scenario"), file, &f.scenario))
      f.scenario_path = Resolve(r_.path(), file);
    f.options.seed = DeriveSeed(c->seed, 1);
    f.options.threads = c->threads;  // random search gives the same result with any count
  }

  // {margins: [J, strictly descending], falsify_budget, rates: [Hz, strictly ascending]}.
  void Tradeoff(const YAML::Node& root, TuneConfig* c) {
    const YAML::Node n = r_.Child(root, "", "tradeoff", false);
    const std::string k = "tradeoff";
    if (!n.IsDefined() || !r_.CheckMap(n, k, {"margins", "falsify_budget", "rates", "rate_runs"}))
      return;
    TradeoffSpec& t = c->tradeoff;
    const auto list = [&](const char* name, bool required, bool descending) {
      std::vector<double> v = r_.Numbers(n, k, name, -1, required);
      const std::string key = Dot(k, name);
      if (required && n[name].IsDefined() && n[name].IsSequence() && v.empty())
        r_.Error(n[name], key, "must list at least one margin [J]");
      for (size_t i = 0; i < v.size(); ++i) {
        const YAML::Node& at = n[name][i];
        if (std::isfinite(v[i]) && !(v[i] > 0)) r_.Error(at, Index(key, i), "must be > 0");
        if (i > 0 && std::isfinite(v[i]) && std::isfinite(v[i - 1]) &&
            !(descending ? v[i] < v[i - 1] : v[i] > v[i - 1]))
          r_.Error(at, Index(key, i),
                   std::string(name) + " must be strictly " +
                       (descending ? "descending (from large to small)" : "ascending"));
      }
      return v;
    };
    t.margins = list("margins", true, true);
    if (n["margins"].IsDefined()) margin_nodes_ = n["margins"];  // a missing key is a zombie
    t.falsify_budget = r_.Integer(n, k, "falsify_budget", static_cast<int>(t.falsify_budget));
    if (t.falsify_budget < 1) r_.Error(n["falsify_budget"], Dot(k, "falsify_budget"), "must be >= 1");
    if (n["rates"].IsDefined()) t.rates = list("rates", false, false);
    t.rate_runs = r_.Integer(n, k, "rate_runs", t.rate_runs);
    if (!(t.rate_runs >= 1 && t.rate_runs <= 64))
      r_.Error(n["rate_runs"], Dot(k, "rate_runs"), "must be an integer >= 1 and <= 64");
  }

  // Rules across sections: every objective has its data, the start is feasible.
  void CrossChecks(const YAML::Node& root, TuneConfig* c) {
    for (size_t i = 0; i < c->problem.objectives.size(); ++i) {
      const Metric m = c->problem.objectives[i].metric;
      const YAML::Node& at = objective_nodes_[i]["metric"];
      const std::string key = Dot(Index("objectives", objective_index_[i]), "metric");
      if (m == Metric::kSpeedBudget && c->paths.empty())
        r_.Error(at, key, "needs paths (scenario files of reference paths)");
      if (m == Metric::kDynamicReach && c->targets.empty())
        r_.Error(at, key, "needs targets");
      if (m == Metric::kTrackingLag && c->lags.empty()) r_.Error(at, key, "needs lag cases");
    }
    if (!r_.ok() || !base_ok_) return;
    for (const std::string& m : ValidateProblem(c->problem))
      r_.ErrorAt(root.Mark(), "parameters", "(problem)", m);
    if (!r_.ok()) return;
    const ApPlusParams start =
        ProjectFeasible(c->problem, FreeValues(c->problem, c->problem.initial));
    for (const std::string& m : CheckFeasible(c->problem, start))
      r_.ErrorAt(parameters_node_.Mark(), "parameters", "(bounds)",
                 "no parameters within the bounds meet the preconditions: " + m);
    // Each margin of the trade-off leaves a feasible start too.
    for (size_t i = 0; i < c->tradeoff.margins.size(); ++i) {
      TuningProblem p = c->problem;
      p.energy_margin = c->tradeoff.margins[i];
      const std::vector<std::string> bad =
          CheckFeasible(p, ProjectFeasible(p, FreeValues(p, p.initial)));
      if (!bad.empty())
        r_.Error(margin_nodes_[i], Index("tradeoff.margins", i),
                 "no parameters within the bounds meet the preconditions with this margin: " +
                     bad.front());
    }
  }

 public:
  std::vector<std::string> extra_;

 private:
  YamlReader& r_;
  bool base_ok_{false};
  YAML::Node parameters_node_;
  YAML::Node margin_nodes_;
  std::vector<YAML::Node> objective_nodes_;
  std::vector<size_t> objective_index_;  // each objective's index in the file's list
};

TuneConfig ParseWith(YamlReader& reader) {
  reader.ThrowIfErrors();
  TuneParser parser(&reader);
  TuneConfig c = parser.Parse();
  if (!reader.ok() || !parser.extra_.empty()) {
    std::vector<std::string> all = reader.errors();
    all.insert(all.end(), parser.extra_.begin(), parser.extra_.end());
    throw InputError(std::move(all));
  }
  return c;
}

}  // namespace

TuneConfig LoadTuneConfig(const std::string& path) {
  YamlReader reader(path);
  return ParseWith(reader);
}

TuneConfig ParseTuneConfig(const std::string& path, const std::string& text) {
  YamlReader reader(path, text);
  return ParseWith(reader);
}

std::string PlantName(const std::optional<IntegratorType>& plant) {
  return plant ? ToString(*plant) : "scenario";
}

ReachabilitySetup BuildReachabilitySetup(const TuneConfig& c) {
  ReachabilitySetup s;
  s.widths = c.widths;
  s.max_wall_s = c.max_wall_s;
  s.threads = c.threads;
  const std::optional<IntegratorType>& plant = c.plant;
  const model::RobotModel& model = *c.base.model;
  s.statics = SampleConfigurations(model, c.body, c.point, c.samples, c.voxel, DeriveSeed(c.seed, 0));
  for (const Scenario& p : c.paths)
    s.paths.push_back(SampleReferencePath(OnPlant(p, plant), c.max_wall_s));
  s.targets = c.targets;
  for (ReachTarget& t : s.targets) t.scenario = OnPlant(t.scenario, plant);
  s.lags = c.lags;
  for (LagCase& l : s.lags) l.scenario = OnPlant(l.scenario, plant);
  return s;
}

}  // namespace apverify::analysis
