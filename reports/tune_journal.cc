#include "reports/tune_journal.h"

#include "analysis/falsification/counterexample.h"
#include "model/file_hash.h"
#include "model/yaml_reader.h"
#include "reports/json_fields.h"
#include "reports/provenance.h"

namespace apverify::reports {
namespace {

using analysis::FalsifierResult;
using analysis::TradeoffPoint;

json Vector(const Eigen::VectorXd& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(Exact(v[i]));
  return a;
}

// The tuning's fields, read with every error collected.
struct TuneReader : JsonFieldReader {
  Eigen::VectorXd Vector(const json& o, const std::string& key, const std::string& path) {
    const std::vector<double> v = Doubles(o, key, path);
    return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
  }
  void Violation(const json& o, const std::string& key, const std::string& path,
                 analysis::Violation* v) {
    const std::string s = String(o, key, path);
    if (!analysis::ParseViolation(s, v) && Has(o, key)) Bad(path, o[key], "must be a class name");
  }
};

json ParamsJson(const analysis::ApPlusParams& p) {
  return {{"d0", Exact(p.d0)},           {"d_start", Exact(p.d_start)},
          {"d_end", Exact(p.d_end)},     {"alpha", Exact(p.alpha)},
          {"kappa", Exact(p.kappa)},     {"epsilon", Exact(p.epsilon)},
          {"E_A_trans", Exact(p.E_A_trans)}, {"E_A_max", Exact(p.E_A_max)},
          {"a_max", Exact(p.a_max)},     {"f_max", Exact(p.f_max)},
          {"gamma", Exact(p.gamma)},     {"enable_damping", p.enable_damping},
          {"hold_omega_one", p.hold_omega_one}, {"enable_limiting", p.enable_limiting}};
}

analysis::ApPlusParams ParamsFrom(TuneReader& rd, const json& j, const std::string& p) {
  analysis::ApPlusParams a;
  double* fields[] = {&a.d0,      &a.d_start, &a.d_end, &a.alpha, &a.kappa, &a.epsilon,
                      &a.E_A_trans, &a.E_A_max, &a.a_max, &a.f_max, &a.gamma};
  const char* names[] = {"d0",        "d_start", "d_end", "alpha", "kappa", "epsilon",
                         "E_A_trans", "E_A_max", "a_max", "f_max", "gamma"};
  for (size_t i = 0; i < 11; ++i) *fields[i] = rd.Double(j, names[i], p + "." + names[i]);
  a.enable_damping = rd.Bool(j, "enable_damping", p + ".enable_damping");
  a.hold_omega_one = rd.Bool(j, "hold_omega_one", p + ".hold_omega_one");
  a.enable_limiting = rd.Bool(j, "enable_limiting", p + ".enable_limiting");
  return a;
}

json FitJson(const analysis::TuneResult& f) {
  json jac = json::array();
  for (Eigen::Index r = 0; r < f.jacobian.rows(); ++r) {
    json row = json::array();
    for (Eigen::Index c = 0; c < f.jacobian.cols(); ++c) row.push_back(Exact(f.jacobian(r, c)));
    jac.push_back(row);
  }
  return {{"initial", ParamsJson(f.initial)},
          {"start", ParamsJson(f.start)},
          {"fitted", ParamsJson(f.fitted)},
          {"initial_cost", Exact(f.initial_cost)},
          {"final_cost", Exact(f.final_cost)},
          {"start_fractions", ExactNumbers(f.start_fractions)},
          {"fitted_fractions", ExactNumbers(f.fitted_fractions)},
          {"usable", f.usable},
          {"converged", f.converged},
          {"iterations", f.iterations},
          {"evaluations", f.evaluations},
          {"termination", f.termination},
          {"brief_report", f.brief_report},
          {"full_report", f.full_report},
          {"jacobian_cols", f.jacobian.cols()},
          {"jacobian", jac},
          {"residuals", Vector(f.residuals)},
          {"fraction_scale", ExactNumbers(f.fraction_scale)}};
}

analysis::TuneResult FitFrom(TuneReader& rd, const json& j, const std::string& p) {
  analysis::TuneResult f;
  if (const json* x = rd.Get(j, "initial", p + ".initial")) f.initial = ParamsFrom(rd, *x, p + ".initial");
  if (const json* x = rd.Get(j, "start", p + ".start")) f.start = ParamsFrom(rd, *x, p + ".start");
  if (const json* x = rd.Get(j, "fitted", p + ".fitted")) f.fitted = ParamsFrom(rd, *x, p + ".fitted");
  f.initial_cost = rd.Double(j, "initial_cost", p + ".initial_cost");
  f.final_cost = rd.Double(j, "final_cost", p + ".final_cost");
  f.start_fractions = rd.Doubles(j, "start_fractions", p + ".start_fractions");
  f.fitted_fractions = rd.Doubles(j, "fitted_fractions", p + ".fitted_fractions");
  f.usable = rd.Bool(j, "usable", p + ".usable");
  f.converged = rd.Bool(j, "converged", p + ".converged");
  f.iterations = static_cast<int>(rd.Long(j, "iterations", p + ".iterations", 0));
  f.evaluations = rd.Long(j, "evaluations", p + ".evaluations", 0);
  f.termination = rd.String(j, "termination", p + ".termination");
  f.brief_report = rd.String(j, "brief_report", p + ".brief_report");
  f.full_report = rd.String(j, "full_report", p + ".full_report");
  const long cols = rd.Long(j, "jacobian_cols", p + ".jacobian_cols", 0);
  const json& jac = rd.Array(j, "jacobian", p + ".jacobian");
  f.jacobian.resize(static_cast<Eigen::Index>(jac.size()), cols);
  for (size_t r = 0; r < jac.size(); ++r) {
    json holder = {{"row", jac[r]}};
    const std::vector<double> row = rd.Doubles(holder, "row", p + ".jacobian[" + std::to_string(r) + "]");
    if (static_cast<long>(row.size()) != cols) {
      rd.Bad(p + ".jacobian[" + std::to_string(r) + "]", jac[r],
             "must hold jacobian_cols = " + std::to_string(cols) + " numbers");
      continue;
    }
    for (long c = 0; c < cols; ++c) f.jacobian(static_cast<Eigen::Index>(r), c) = row[c];
  }
  f.residuals = rd.Vector(j, "residuals", p + ".residuals");
  f.fraction_scale = rd.Doubles(j, "fraction_scale", p + ".fraction_scale");
  return f;
}

json MetricsJson(const analysis::ReachabilityMetrics& m) {
  json hard = json::array(), smooth = json::array();
  for (int i = 0; i < analysis::kNumMetrics; ++i) {
    hard.push_back(Exact(m.hard[i]));
    smooth.push_back(Exact(m.smooth[i]));
  }
  return {{"hard", hard}, {"smooth", smooth}, {"min_speed_scale", Exact(m.min_speed_scale)},
          {"simulations", m.simulations}, {"failed_simulations", m.failed_simulations}};
}

analysis::ReachabilityMetrics MetricsFrom(TuneReader& rd, const json& j, const std::string& p) {
  analysis::ReachabilityMetrics m;
  const std::vector<double> hard = rd.Doubles(j, "hard", p + ".hard");
  const std::vector<double> smooth = rd.Doubles(j, "smooth", p + ".smooth");
  if (hard.size() != analysis::kNumMetrics || smooth.size() != analysis::kNumMetrics)
    rd.Bad(p + ".hard", j.value("hard", json()),
           "hard and smooth must hold " + std::to_string(analysis::kNumMetrics) + " numbers");
  for (size_t i = 0; i < hard.size() && i < analysis::kNumMetrics; ++i) m.hard[i] = hard[i];
  for (size_t i = 0; i < smooth.size() && i < analysis::kNumMetrics; ++i) m.smooth[i] = smooth[i];
  m.min_speed_scale = rd.Double(j, "min_speed_scale", p + ".min_speed_scale");
  m.simulations = static_cast<int>(rd.Long(j, "simulations", p + ".simulations", 0));
  m.failed_simulations =
      static_cast<int>(rd.Long(j, "failed_simulations", p + ".failed_simulations", 0));
  return m;
}

FalsifierResult FalsifierFrom(TuneReader& rd, const json& j, const std::string& p) {
  FalsifierResult r;
  r.falsified = rd.Bool(j, "falsified", p + ".falsified");
  r.simulations = rd.Long(j, "simulations", p + ".simulations", 0);
  r.best_index = rd.Long(j, "best_index", p + ".best_index", -1);
  r.first_violation_simulations =
      rd.Long(j, "first_violation_simulations", p + ".first_violation_simulations", -1);
  r.violations = rd.Long(j, "violations", p + ".violations", 0);
  rd.Violation(j, "classification", p + ".classification", &r.classification);
  r.numerical_failures = rd.Long(j, "numerical_failures", p + ".numerical_failures", 0);
  r.invalid_runs = rd.Long(j, "invalid_runs", p + ".invalid_runs", 0);
  r.saturated_runs = rd.Long(j, "saturated_runs", p + ".saturated_runs", 0);
  r.rejected_starts = rd.Long(j, "rejected_starts", p + ".rejected_starts", 0);
  r.uniform_samples = rd.Long(j, "uniform_samples", p + ".uniform_samples", 0);
  r.uniform_violations = rd.Long(j, "uniform_violations", p + ".uniform_violations", 0);
  r.uniform_incomplete = rd.Long(j, "uniform_incomplete", p + ".uniform_incomplete", 0);
  r.violation_probability_upper =
      rd.Double(j, "violation_probability_upper", p + ".violation_probability_upper");
  const json& seeds = rd.Array(j, "restart_seeds", p + ".restart_seeds");
  for (size_t i = 0; i < seeds.size(); ++i) {
    json holder = {{"s", seeds[i]}};
    r.restart_seeds.push_back(rd.Seed(holder, "s", p + ".restart_seeds[" + std::to_string(i) + "]"));
  }
  const json* b = rd.Get(j, "best", p + ".best");
  if (b == nullptr) return r;
  const std::string q = p + ".best";
  analysis::Evaluation& e = r.best;
  e.x = rd.Vector(*b, "x", q + ".x");
  e.completed = rd.Bool(*b, "completed", q + ".completed");
  e.saturated = rd.Bool(*b, "saturated", q + ".saturated");
  e.max_saturation_ratio = rd.Double(*b, "max_saturation_ratio", q + ".max_saturation_ratio");
  e.q0 = rd.Vector(*b, "q0", q + ".q0");
  e.qdot0 = rd.Vector(*b, "qdot0", q + ".qdot0");
  e.failure = rd.String(*b, "failure", q + ".failure");
  rd.Violation(*b, "classification", q + ".classification", &e.classification);
  e.left_joint_range = rd.Bool(*b, "left_joint_range", q + ".left_joint_range");
  e.max_range_excursion = rd.Double(*b, "max_range_excursion", q + ".max_range_excursion");
  e.start_in_safe_set = rd.Bool(*b, "start_in_safe_set", q + ".start_in_safe_set");
  e.first_saturation_time = rd.Double(*b, "first_saturation_time", q + ".first_saturation_time");
  const json* rb = rd.Get(*b, "robustness", q + ".robustness");
  if (rb == nullptr) return r;
  analysis::Robustness& o = e.robustness;
  const std::string t = q + ".robustness";
  o.rho = rd.Double(*rb, "rho", t + ".rho");
  o.energy_margin = rd.Double(*rb, "energy_margin", t + ".energy_margin");
  o.distance_margin = rd.Double(*rb, "distance_margin", t + ".distance_margin");
  o.min_distance = rd.Double(*rb, "min_distance", t + ".min_distance");
  o.min_distance_ticks = rd.Double(*rb, "min_distance_ticks", t + ".min_distance_ticks");
  o.time_of_min = rd.Double(*rb, "time_of_min", t + ".time_of_min");
  o.q_at_min_distance = rd.Vector(*rb, "q_at_min_distance", t + ".q_at_min_distance");
  o.max_energy = rd.Double(*rb, "max_energy", t + ".max_energy");
  o.energy_bound = rd.Double(*rb, "energy_bound", t + ".energy_bound");
  o.refinements = static_cast<int>(rd.Long(*rb, "refinements", t + ".refinements", 0));
  using analysis::Margin;
  rd.Enum(*rb, "broken", t + ".broken", &o.broken,
          {Margin::kNone, Margin::kEnergy, Margin::kDistance});
  o.violation_time = rd.Double(*rb, "violation_time", t + ".violation_time");
  o.non_finite_ticks = rd.Long(*rb, "non_finite_ticks", t + ".non_finite_ticks", 0);
  return r;
}

}  // namespace

json FalsifierResultToJson(const FalsifierResult& r) {
  const analysis::Evaluation& e = r.best;
  const analysis::Robustness& o = e.robustness;
  return {{"falsified", r.falsified},
          {"simulations", r.simulations},
          {"best_index", r.best_index},
          {"first_violation_simulations", r.first_violation_simulations},
          {"violations", r.violations},
          {"classification", analysis::ToString(r.classification)},
          {"numerical_failures", r.numerical_failures},
          {"invalid_runs", r.invalid_runs},
          {"saturated_runs", r.saturated_runs},
          {"rejected_starts", r.rejected_starts},
          {"uniform_samples", r.uniform_samples},
          {"uniform_violations", r.uniform_violations},
          {"uniform_incomplete", r.uniform_incomplete},
          {"violation_probability_upper", Exact(r.violation_probability_upper)},
          {"restart_seeds", r.restart_seeds},
          {"best",
           {{"x", Vector(e.x)},
            {"completed", e.completed},
            {"saturated", e.saturated},
            {"max_saturation_ratio", Exact(e.max_saturation_ratio)},
            {"q0", Vector(e.q0)},
            {"qdot0", Vector(e.qdot0)},
            {"failure", e.failure},
            {"classification", analysis::ToString(e.classification)},
            {"left_joint_range", e.left_joint_range},
            {"max_range_excursion", Exact(e.max_range_excursion)},
            {"start_in_safe_set", e.start_in_safe_set},
            {"first_saturation_time", Exact(e.first_saturation_time)},
            {"robustness",
             {{"rho", Exact(o.rho)},
              {"energy_margin", Exact(o.energy_margin)},
              {"distance_margin", Exact(o.distance_margin)},
              {"min_distance", Exact(o.min_distance)},
              {"min_distance_ticks", Exact(o.min_distance_ticks)},
              {"time_of_min", Exact(o.time_of_min)},
              {"q_at_min_distance", Vector(o.q_at_min_distance)},
              {"max_energy", Exact(o.max_energy)},
              {"energy_bound", Exact(o.energy_bound)},
              {"refinements", o.refinements},
              {"broken", analysis::ToString(o.broken)},
              {"violation_time", Exact(o.violation_time)},
              {"non_finite_ticks", o.non_finite_ticks}}}}}};
}

FalsifierResult FalsifierResultFromJson(const json& j, const std::string& where) {
  TuneReader rd;
  rd.where = where;
  FalsifierResult r = FalsifierFrom(rd, j, "falsification");
  if (!rd.errors.empty()) throw model::InputError(rd.errors);
  return r;
}

json TuneMainToJson(const analysis::TuneRunResult& r) {
  json sweep = json::array();
  for (const auto& s : r.sweep)
    sweep.push_back({{"value", Exact(s.value)}, {"feasible", s.feasible},
                     {"metric", Exact(s.metric)}, {"smooth", Exact(s.smooth)}});
  return {{"before", MetricsJson(r.before)},
          {"fit", FitJson(r.fit)},
          {"fit_simulations", r.fit_simulations},
          {"fit_cache_hits", r.fit_cache_hits},
          {"fit_s", Exact(r.fit_s)},
          {"after", MetricsJson(r.after)},
          {"sweep", sweep},
          {"falsification", FalsifierResultToJson(r.falsification)},
          {"falsify_s", Exact(r.falsify_s)},
          {"simulations", r.simulations},
          {"cache_hits", r.cache_hits},
          {"simulation_cpu_s", Exact(r.simulation_cpu_s)}};
}

void TuneMainFromJson(const json& j, const std::string& where, analysis::TuneRunResult* r) {
  TuneReader rd;
  rd.where = where;
  if (!j.is_object()) throw model::InputError({where + ": the main stage must be a JSON object"});
  if (const json* x = rd.Get(j, "before", "before")) r->before = MetricsFrom(rd, *x, "before");
  if (const json* x = rd.Get(j, "fit", "fit")) r->fit = FitFrom(rd, *x, "fit");
  r->fit_simulations = rd.Long(j, "fit_simulations", "fit_simulations", 0);
  r->fit_cache_hits = rd.Long(j, "fit_cache_hits", "fit_cache_hits", 0);
  r->fit_s = rd.Double(j, "fit_s", "fit_s");
  if (const json* x = rd.Get(j, "after", "after")) r->after = MetricsFrom(rd, *x, "after");
  const json& sweep = rd.Array(j, "sweep", "sweep");
  r->sweep.clear();
  for (size_t i = 0; i < sweep.size(); ++i) {
    const std::string p = "sweep[" + std::to_string(i) + "]";
    analysis::SweepPoint s;
    s.value = rd.Double(sweep[i], "value", p + ".value");
    s.feasible = rd.Bool(sweep[i], "feasible", p + ".feasible");
    s.metric = rd.Double(sweep[i], "metric", p + ".metric");
    s.smooth = rd.Double(sweep[i], "smooth", p + ".smooth");
    r->sweep.push_back(s);
  }
  if (const json* x = rd.Get(j, "falsification", "falsification"))
    r->falsification = FalsifierFrom(rd, *x, "falsification");
  r->falsify_s = rd.Double(j, "falsify_s", "falsify_s");
  r->simulations = rd.Long(j, "simulations", "simulations", 0);
  r->cache_hits = rd.Long(j, "cache_hits", "cache_hits", 0);
  r->simulation_cpu_s = rd.Double(j, "simulation_cpu_s", "simulation_cpu_s");
  if (!rd.errors.empty()) throw model::InputError(rd.errors);
}

json TradeoffPointToJson(const TradeoffPoint& p) {
  json rates = json::array();
  for (const auto& r : p.rates)
    rates.push_back({{"rate", Exact(r.rate)}, {"falsified", r.falsified},
                     {"unresolved", r.unresolved}, {"best_rho", Exact(r.best_rho)},
                     {"simulations", r.simulations}, {"runs", r.runs},
                     {"runs_planned", r.runs_planned}, {"budget", r.budget}});
  return {{"margin", Exact(p.margin.margin)},
          {"chosen", p.chosen()},
          {"fit", FitJson(p.fit)},
          {"metrics", MetricsJson(p.metrics)},
          {"falsification", FalsifierResultToJson(p.falsification)},
          {"rates", rates},
          {"slowest_unfalsified_rate", Exact(p.slowest_unfalsified_rate)},
          {"fastest_violated_rate", Exact(p.fastest_violated_rate)},
          {"precondition_peak", Exact(p.precondition_peak)},
          {"wall_s", Exact(p.wall_s)}};
}

TradeoffPoint TradeoffPointFromJson(const json& j, const std::string& where) {
  TuneReader rd;
  rd.where = where;
  TradeoffPoint p;
  if (!j.is_object()) throw model::InputError({where + ": a trade-off point must be a JSON object"});
  p.margin.margin = rd.Double(j, "margin", "margin");
  p.margin.source = rd.Bool(j, "chosen", "chosen") ? analysis::MarginSource::kChosen
                                                   : analysis::MarginSource::kConfig;
  if (const json* x = rd.Get(j, "fit", "fit")) p.fit = FitFrom(rd, *x, "fit");
  if (const json* x = rd.Get(j, "metrics", "metrics")) p.metrics = MetricsFrom(rd, *x, "metrics");
  if (const json* x = rd.Get(j, "falsification", "falsification"))
    p.falsification = FalsifierFrom(rd, *x, "falsification");
  const json& rates = rd.Array(j, "rates", "rates");
  for (size_t i = 0; i < rates.size(); ++i) {
    const std::string q = "rates[" + std::to_string(i) + "]";
    analysis::TradeoffRate r;
    r.rate = rd.Double(rates[i], "rate", q + ".rate");
    r.falsified = rd.Bool(rates[i], "falsified", q + ".falsified");
    r.best_rho = rd.Double(rates[i], "best_rho", q + ".best_rho");
    r.simulations = rd.Long(rates[i], "simulations", q + ".simulations", 0);
    r.unresolved = rd.Bool(rates[i], "unresolved", q + ".unresolved");
    r.runs = static_cast<int>(rd.Long(rates[i], "runs", q + ".runs", 0));
    r.runs_planned = static_cast<int>(rd.Long(rates[i], "runs_planned", q + ".runs_planned", 0));
    r.budget = rd.Long(rates[i], "budget", q + ".budget", 0);
    p.rates.push_back(r);
  }
  p.slowest_unfalsified_rate = rd.Double(j, "slowest_unfalsified_rate", "slowest_unfalsified_rate");
  p.fastest_violated_rate = rd.Double(j, "fastest_violated_rate", "fastest_violated_rate");
  p.precondition_peak = rd.Double(j, "precondition_peak", "precondition_peak");
  p.wall_s = rd.Double(j, "wall_s", "wall_s");
  if (!rd.errors.empty()) throw model::InputError(rd.errors);
  return p;
}

json TuneJournalHeader(const analysis::TuneConfig& c, bool plots, bool certify,
                       const std::string& certify_template) {
  std::vector<std::string> files = {c.path, c.base_path, c.falsify.scenario_path};
  for (const auto& f : c.path_files) files.push_back(f);
  if (!certify_template.empty()) files.push_back(certify_template);
  return {{"journal", "apverify tune"},
          {"format", 1},
          {"config", {{"file", c.path}, {"hash", model::HashFiles(files)}}},
          {"robot_hash", analysis::HashInputs(c.base).robot},
          {"seed", c.seed},
          {"options", {{"plots", plots}, {"certify", certify},
                       {"certify_config", certify_template}}},
          {"version", VersionString()}};
}

std::vector<std::string> TuneJournalMismatches(const json& was, const json& now) {
  return HeaderMismatches(was, now, "apverify tune", {
      {"the config's file", "config", "file"},
      {"the config's hash (its file, base scenario, paths, falsification scenario, "
       "certification template)",
       "config", "hash"},
      {"the robot's hash (its description and meshes)", "robot_hash", nullptr},
      {"the seed", "seed", nullptr},
      {"option --no-plots (plots)", "options", "plots"},
      {"option --no-certify (certify)", "options", "certify"},
      {"option --certify-config", "options", "certify_config"},
      {"the tool's version (results are never pieced together from two builds)", "version",
       nullptr},
  });
}

}  // namespace apverify::reports
