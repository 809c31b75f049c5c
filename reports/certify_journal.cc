#include "reports/certify_journal.h"

#include <cstdint>
#include <initializer_list>

#include "analysis/certification/distance_bound.h"
#include "model/file_hash.h"
#include "model/yaml_reader.h"
#include "reports/json_fields.h"
#include "reports/provenance.h"

namespace apverify::reports {
namespace {

using analysis::EvidencePart;
using analysis::FalsificationEvidence;
using analysis::InvariantResult;
using analysis::RateEvidence;
using analysis::RunEvidence;

json RunToJson(const RunEvidence& r) {
  json inv = json::array();
  for (const InvariantResult& i : r.invariants)
    inv.push_back({{"id", i.id},
                   {"rule", i.rule},
                   {"verdict", analysis::ToString(i.verdict)},
                   {"worst", Exact(i.worst)},
                   {"limit", Exact(i.limit)},
                   {"time", Exact(i.time)},
                   {"ticks_checked", i.ticks_checked},
                   {"detail", i.detail}});
  const analysis::ExactDistanceCheck& x = r.exact;
  return {{"group", r.group},
          {"name", r.name},
          {"source", r.source},
          {"method", analysis::ToString(r.method)},
          {"counts", r.counts},
          {"duration", Exact(r.duration)},
          {"control_rate", Exact(r.control_rate)},
          {"integrator", analysis::ToString(r.integrator)},
          {"min_distance", Exact(r.min_distance)},
          {"max_energy", Exact(r.max_energy)},
          {"energy_bound", Exact(r.energy_bound)},
          {"refined", r.refined},
          {"collided", r.collided},
          {"saturated", r.saturated},
          {"completed", r.completed},
          {"failure", r.failure},
          {"wall_time_s", Exact(r.wall_time_s)},
          {"invariants", inv},
          {"exact",
           {{"evaluated", x.evaluated},
            {"fast", Exact(x.fast)},
            {"exact", Exact(x.exact)},
            {"body_i", x.body_i},
            {"body_j", x.body_j},
            {"verdict", analysis::ToString(x.verdict)},
            {"detail", x.detail}}},
          {"path_d", ExactNumbers(r.path_d)},
          {"path_E", ExactNumbers(r.path_E)},
          {"distance_bound",
           {{"status", analysis::ToString(r.distance_bound_status)},
            {"bound", Exact(r.distance_bound)},
            {"bound_ticks", Exact(r.distance_bound_ticks)},
            {"time", Exact(r.distance_bound_time)},
            {"sampled_min_distance", Exact(r.sampled_min_distance)},
            {"intervals", r.bound_intervals},
            {"refined_intervals", r.bound_refined_intervals},
            {"inconclusive_intervals", r.bound_inconclusive_intervals},
            {"refine_samples", r.bound_refine_samples},
            {"refine_budget", r.bound_refine_budget},
            {"inconclusive_from", Exact(r.bound_inconclusive_from)},
            {"inconclusive_to", Exact(r.bound_inconclusive_to)},
            {"reintegration_gap", Exact(r.bound_reintegration_gap)},
            {"violation_time", Exact(r.bound_violation_time)},
            {"proven_intervals", r.bound_proven_intervals},
            {"assumed_intervals", r.bound_assumed_intervals},
            {"a3_checks", r.bound_a3_checks},
            {"a3_breaches", r.bound_a3_breaches}}},
          {"periods_above_ceiling", r.periods_above_ceiling},
          {"dissipation_accumulated", Exact(r.dissipation_accumulated)}};
}

json FalsificationToJson(const FalsificationEvidence& f) {
  return {{"scenario", f.scenario},
          {"source", f.source},
          {"optimizer", analysis::ToString(f.optimizer)},
          {"run", f.run},
          {"seed", f.seed},
          {"budget", f.budget},
          {"duration", Exact(f.duration)},
          {"falsified", f.falsified},
          {"simulations", f.simulations},
          {"best_rho", Exact(f.best_rho)},
          {"energy_margin", Exact(f.energy_margin)},
          {"distance_margin", Exact(f.distance_margin)},
          {"min_distance", Exact(f.min_distance)},
          {"classification", analysis::ToString(f.classification)},
          {"uniform_samples", f.uniform_samples},
          {"uniform_violations", f.uniform_violations},
          {"violation_probability_upper", Exact(f.violation_probability_upper)},
          {"numerical_failures", f.numerical_failures},
          {"wall_time_s", Exact(f.wall_time_s)},
          {"counterexample_file", f.counterexample_file},
          {"replay_command", f.replay_command},
          {"disagreement", f.disagreement}};
}

json RateToJson(const RateEvidence& r) {
  return {{"rate", Exact(r.rate)},
          {"probe", r.probe},
          {"self_check", r.self_check},
          {"from_falsification", r.from_falsification},
          {"runs", r.runs},
          {"runs_planned", r.runs_planned},
          {"budget", r.budget},
          {"simulations", r.simulations},
          {"falsified", r.falsified},
          {"best_rho", Exact(r.best_rho)},
          {"classification", analysis::ToString(r.classification)},
          {"uniform_samples", r.uniform_samples},
          {"violation_probability_upper", Exact(r.violation_probability_upper)},
          {"counterexample_file", r.counterexample_file},
          {"replay_command", r.replay_command},
          {"disagreements", r.disagreements}};
}

// Reads the fields of one part, every error collected.
struct PartReader : JsonFieldReader {
  void Method(const json& o, const std::string& key, const std::string& path,
              analysis::Method* m) {
    const std::string s = String(o, key, path);
    if (!analysis::ParseMethod(s, m) && Has(o, key)) Bad(path, o[key], "must be a method name");
  }
  void Violation(const json& o, const std::string& key, const std::string& path,
                 analysis::Violation* v) {
    const std::string s = String(o, key, path);
    if (!analysis::ParseViolation(s, v) && Has(o, key)) Bad(path, o[key], "must be a class name");
  }
  void Optimizer(const json& o, const std::string& key, const std::string& path,
                 analysis::Optimizer* v) {
    const std::string s = String(o, key, path);
    if (!analysis::ParseOptimizer(s, v) && Has(o, key)) Bad(path, o[key], "must be an optimizer name");
  }
  void Verdict(const json& o, const std::string& key, const std::string& path,
               analysis::Verdict* v) {
    using analysis::Verdict;
    Enum(o, key, path, v,
         {Verdict::kPass, Verdict::kFail, Verdict::kNotApplicable, Verdict::kNotExercised,
          Verdict::kOutsidePremise});
  }
};

RunEvidence RunFromJson(PartReader& rd, const json& j, const std::string& p) {
  RunEvidence r;
  r.group = rd.String(j, "group", p + ".group");
  r.name = rd.String(j, "name", p + ".name");
  r.source = rd.String(j, "source", p + ".source");
  rd.Method(j, "method", p + ".method", &r.method);
  r.counts = rd.Bool(j, "counts", p + ".counts");
  r.duration = rd.Double(j, "duration", p + ".duration");
  r.control_rate = rd.Double(j, "control_rate", p + ".control_rate");
  using analysis::IntegratorType;
  rd.Enum(j, "integrator", p + ".integrator", &r.integrator,
          {IntegratorType::kRkMerson, IntegratorType::kRk3, IntegratorType::kRk2,
           IntegratorType::kVerlet, IntegratorType::kExplicitEuler, IntegratorType::kCpodes,
           IntegratorType::kEigenRkMerson, IntegratorType::kEigenRk4});
  r.min_distance = rd.Double(j, "min_distance", p + ".min_distance");
  r.max_energy = rd.Double(j, "max_energy", p + ".max_energy");
  r.energy_bound = rd.Double(j, "energy_bound", p + ".energy_bound");
  r.refined = rd.Bool(j, "refined", p + ".refined");
  r.collided = rd.Bool(j, "collided", p + ".collided");
  r.saturated = rd.Bool(j, "saturated", p + ".saturated");
  r.completed = rd.Bool(j, "completed", p + ".completed");
  r.failure = rd.String(j, "failure", p + ".failure");
  r.wall_time_s = rd.Double(j, "wall_time_s", p + ".wall_time_s");
  const json& inv = rd.Array(j, "invariants", p + ".invariants");
  for (size_t k = 0; k < inv.size(); ++k) {
    const std::string q = p + ".invariants[" + std::to_string(k) + "]";
    InvariantResult i;
    i.id = rd.String(inv[k], "id", q + ".id");
    i.rule = rd.String(inv[k], "rule", q + ".rule");
    rd.Verdict(inv[k], "verdict", q + ".verdict", &i.verdict);
    i.worst = rd.Double(inv[k], "worst", q + ".worst");
    i.limit = rd.Double(inv[k], "limit", q + ".limit");
    i.time = rd.Double(inv[k], "time", q + ".time");
    i.ticks_checked = rd.Long(inv[k], "ticks_checked", q + ".ticks_checked", 0);
    i.detail = rd.String(inv[k], "detail", q + ".detail");
    r.invariants.push_back(i);
  }
  if (const json* x = rd.Get(j, "exact", p + ".exact")) {
    analysis::ExactDistanceCheck& c = r.exact;
    c.evaluated = rd.Bool(*x, "evaluated", p + ".exact.evaluated");
    c.fast = rd.Double(*x, "fast", p + ".exact.fast");
    c.exact = rd.Double(*x, "exact", p + ".exact.exact");
    c.body_i = static_cast<int>(rd.Long(*x, "body_i", p + ".exact.body_i", -1));
    c.body_j = static_cast<int>(rd.Long(*x, "body_j", p + ".exact.body_j", -1));
    rd.Verdict(*x, "verdict", p + ".exact.verdict", &c.verdict);
    c.detail = rd.String(*x, "detail", p + ".exact.detail");
  }
  r.path_d = rd.Doubles(j, "path_d", p + ".path_d");
  r.path_E = rd.Doubles(j, "path_E", p + ".path_E");
  if (const json* b = rd.Get(j, "distance_bound", p + ".distance_bound")) {
    const std::string q = p + ".distance_bound";
    const std::string status = rd.String(*b, "status", q + ".status");
    if (!analysis::ParseDistanceBoundStatus(status, &r.distance_bound_status) &&
        PartReader::Has(*b, "status"))
      rd.Bad(q + ".status", (*b)["status"], "must be a distance-bound status");
    r.distance_bound = rd.Double(*b, "bound", q + ".bound");
    r.distance_bound_ticks = rd.Double(*b, "bound_ticks", q + ".bound_ticks");
    r.distance_bound_time = rd.Double(*b, "time", q + ".time");
    r.sampled_min_distance = rd.Double(*b, "sampled_min_distance", q + ".sampled_min_distance");
    r.bound_intervals = rd.Long(*b, "intervals", q + ".intervals", 0);
    r.bound_refined_intervals = rd.Long(*b, "refined_intervals", q + ".refined_intervals", 0);
    r.bound_inconclusive_intervals =
        rd.Long(*b, "inconclusive_intervals", q + ".inconclusive_intervals", 0);
    r.bound_refine_samples = rd.Long(*b, "refine_samples", q + ".refine_samples", 0);
    r.bound_refine_budget = rd.Long(*b, "refine_budget", q + ".refine_budget", 0);
    r.bound_inconclusive_from = rd.Double(*b, "inconclusive_from", q + ".inconclusive_from");
    r.bound_inconclusive_to = rd.Double(*b, "inconclusive_to", q + ".inconclusive_to");
    r.bound_reintegration_gap = rd.Double(*b, "reintegration_gap", q + ".reintegration_gap");
    r.bound_violation_time = rd.Double(*b, "violation_time", q + ".violation_time");
    r.bound_proven_intervals = rd.Long(*b, "proven_intervals", q + ".proven_intervals", 0);
    r.bound_assumed_intervals = rd.Long(*b, "assumed_intervals", q + ".assumed_intervals", 0);
    r.bound_a3_checks = rd.Long(*b, "a3_checks", q + ".a3_checks", 0);
    r.bound_a3_breaches = rd.Long(*b, "a3_breaches", q + ".a3_breaches", 0);
  }
  r.periods_above_ceiling = rd.Long(j, "periods_above_ceiling", p + ".periods_above_ceiling", 0);
  r.dissipation_accumulated =
      rd.Double(j, "dissipation_accumulated", p + ".dissipation_accumulated");
  return r;
}

FalsificationEvidence FalsificationFromJson(PartReader& rd, const json& j, const std::string& p) {
  FalsificationEvidence f;
  f.scenario = rd.String(j, "scenario", p + ".scenario");
  f.source = rd.String(j, "source", p + ".source");
  rd.Optimizer(j, "optimizer", p + ".optimizer", &f.optimizer);
  f.run = static_cast<int>(rd.Long(j, "run", p + ".run", 0));
  f.seed = rd.Seed(j, "seed", p + ".seed");
  f.budget = rd.Long(j, "budget", p + ".budget", 0);
  f.duration = rd.Double(j, "duration", p + ".duration");
  f.falsified = rd.Bool(j, "falsified", p + ".falsified");
  f.simulations = rd.Long(j, "simulations", p + ".simulations", 0);
  f.best_rho = rd.Double(j, "best_rho", p + ".best_rho");
  f.energy_margin = rd.Double(j, "energy_margin", p + ".energy_margin");
  f.distance_margin = rd.Double(j, "distance_margin", p + ".distance_margin");
  f.min_distance = rd.Double(j, "min_distance", p + ".min_distance");
  rd.Violation(j, "classification", p + ".classification", &f.classification);
  f.uniform_samples = rd.Long(j, "uniform_samples", p + ".uniform_samples", 0);
  f.uniform_violations = rd.Long(j, "uniform_violations", p + ".uniform_violations", 0);
  f.violation_probability_upper =
      rd.Double(j, "violation_probability_upper", p + ".violation_probability_upper");
  f.numerical_failures = rd.Long(j, "numerical_failures", p + ".numerical_failures", 0);
  f.wall_time_s = rd.Double(j, "wall_time_s", p + ".wall_time_s");
  f.counterexample_file = rd.String(j, "counterexample_file", p + ".counterexample_file");
  f.replay_command = rd.String(j, "replay_command", p + ".replay_command");
  f.disagreement = rd.String(j, "disagreement", p + ".disagreement");
  return f;
}

RateEvidence RateFromJson(PartReader& rd, const json& j, const std::string& p) {
  RateEvidence r;
  r.rate = rd.Double(j, "rate", p + ".rate");
  r.probe = rd.Bool(j, "probe", p + ".probe");
  r.self_check = rd.Bool(j, "self_check", p + ".self_check");
  r.runs = static_cast<int>(rd.Long(j, "runs", p + ".runs", 0));
  r.runs_planned = static_cast<int>(rd.Long(j, "runs_planned", p + ".runs_planned", 0));
  r.budget = rd.Long(j, "budget", p + ".budget", 0);
  r.from_falsification = rd.Bool(j, "from_falsification", p + ".from_falsification");
  r.simulations = rd.Long(j, "simulations", p + ".simulations", 0);
  r.falsified = rd.Bool(j, "falsified", p + ".falsified");
  r.best_rho = rd.Double(j, "best_rho", p + ".best_rho");
  rd.Violation(j, "classification", p + ".classification", &r.classification);
  r.uniform_samples = rd.Long(j, "uniform_samples", p + ".uniform_samples", 0);
  r.violation_probability_upper =
      rd.Double(j, "violation_probability_upper", p + ".violation_probability_upper");
  r.counterexample_file = rd.String(j, "counterexample_file", p + ".counterexample_file");
  r.replay_command = rd.String(j, "replay_command", p + ".replay_command");
  r.disagreements = rd.Strings(j, "disagreements", p + ".disagreements");
  return r;
}

}  // namespace

json EvidencePartToJson(const EvidencePart& part) {
  json runs = json::array(), fal = json::array(), rates = json::array(), figures = json::array();
  for (const auto& r : part.runs) runs.push_back(RunToJson(r));
  for (const auto& f : part.falsification) fal.push_back(FalsificationToJson(f));
  for (const auto& r : part.rates) rates.push_back(RateToJson(r));
  for (const auto& f : part.figures) figures.push_back({f.first, f.second});
  return {{"runs", runs},
          {"falsification", fal},
          {"rates", rates},
          {"figures", figures},
          {"experiments_table", part.experiments_table},
          {"skipped", part.skipped},
          {"log", part.log}};
}

EvidencePart EvidencePartFromJson(const json& j, const std::string& where) {
  if (!j.is_object()) throw model::InputError({where + ": a part must be a JSON object"});
  PartReader rd;
  rd.where = where;
  EvidencePart part;
  const json& runs = rd.Array(j, "runs", "runs");
  for (size_t k = 0; k < runs.size(); ++k)
    part.runs.push_back(RunFromJson(rd, runs[k], "runs[" + std::to_string(k) + "]"));
  const json& fal = rd.Array(j, "falsification", "falsification");
  for (size_t k = 0; k < fal.size(); ++k)
    part.falsification.push_back(
        FalsificationFromJson(rd, fal[k], "falsification[" + std::to_string(k) + "]"));
  const json& rates = rd.Array(j, "rates", "rates");
  for (size_t k = 0; k < rates.size(); ++k)
    part.rates.push_back(RateFromJson(rd, rates[k], "rates[" + std::to_string(k) + "]"));
  const json& figures = rd.Array(j, "figures", "figures");
  for (size_t k = 0; k < figures.size(); ++k) {
    const json& f = figures[k];
    if (f.is_array() && f.size() == 2 && f[0].is_string() && f[1].is_string())
      part.figures.emplace_back(f[0].get<std::string>(), f[1].get<std::string>());
    else
      rd.Bad("figures[" + std::to_string(k) + "]", f, "must be [file, caption]");
  }
  part.experiments_table = rd.String(j, "experiments_table", "experiments_table");
  part.skipped = rd.Strings(j, "skipped", "skipped");
  part.log = rd.Strings(j, "log", "log");
  if (!rd.errors.empty()) throw model::InputError(rd.errors);
  return part;
}

json CertifyJournalHeader(const analysis::CertifyConfig& c, const CertifyRunIdentity& id) {
  return {{"journal", "apverify certify"},
          {"format", 1},
          {"command", id.command},
          {"config", {{"file", c.source}, {"name", c.name}, {"hash", model::HashFiles(c.inputs)}}},
          {"robot_hash", model::HashFiles(c.robot.input_files)},
          {"seed", c.seed},
          {"options",
           {{"experiments", id.experiments}, {"rate_sweep", id.rate_sweep}, {"plots", id.plots}}},
          {"version", VersionString()}};
}

std::vector<std::string> CertifyJournalMismatches(const json& was, const json& now) {
  return HeaderMismatches(was, now, "apverify certify", {
      {"the command", "command", nullptr},
      {"the config's file", "config", "file"},
      {"the config's hash (its file, scenarios and parameters)", "config", "hash"},
      {"the robot's hash (its description and meshes)", "robot_hash", nullptr},
      {"the seed", "seed", nullptr},
      {"option --no-plots (plots)", "options", "plots"},
      {"the stage experiments", "options", "experiments"},
      {"the stage rate_sweep", "options", "rate_sweep"},
      {"the tool's version (evidence is never pieced together from two builds)", "version",
       nullptr},
  });
}

}  // namespace apverify::reports
