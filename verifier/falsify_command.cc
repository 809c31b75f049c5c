// apverify falsify / replay: search nominal torque schedules for a violation
// of the AP+ (or AP) guarantee, and re-check a counterexample.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <utility>


#include <nlohmann/json.hpp>

#include "analysis/falsification/falsifier.h"
#include "analysis/safety/safety_laws.h"
#include "analysis/simulation/scenario.h"
#include "reports/atomic_file.h"
#include "reports/counterexample.h"
#include "reports/json_report.h"
#include "reports/provenance.h"
#include "verifier/commands.h"
#include "verifier/common.h"

namespace apverify::verifier {
int RunFalsify(const FalsifyOptions& o) {
  analysis::FalsifierOptions fo = MakeFalsifierOptions(o.search);
  analysis::Scenario scenario = analysis::LoadScenario(o.scenario);
  ApplySearchOverrides(o.search, &scenario);
  if (scenario.control_rate == 0)
    std::fprintf(stderr,
                 "warning: %s: control_rate = 0 (continuous control) can crawl; the falsifier "
                 "runs it with max_wall_s = %.0f s per simulation\n",
                 o.scenario.c_str(), o.search.max_wall_s);
  for (const auto& w : scenario.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  CheckSearchSpace(scenario, fo.space);
  reports::MakeDirectories(o.out);

  SearchProgress progress("falsifying", o.search.budget);
  fo.on_progress = [&](long done, double best) { progress.Update(done, best); };
  const auto start = std::chrono::steady_clock::now();
  const analysis::FalsifierResult r = FalsifyOrUsageError(scenario, fo);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  nlohmann::json cex_path = nullptr;
  if (r.falsified) {
    analysis::Counterexample c = analysis::MakeCounterexample(scenario, fo, r);
    c.version = reports::VersionString();
    c.scenario_path = std::filesystem::absolute(o.scenario).string();
    const std::string path = o.out + "/counterexample.json";
    reports::WriteCounterexample(path, c);
    cex_path = path;
  }
  const analysis::Robustness& b = r.best.robustness;
  nlohmann::json j;
  j["falsified"] = r.falsified;
  j["simulations"] = r.simulations;
  j["best_robustness"] = reports::Number(b.rho);
  j["energy_margin"] = reports::Number(b.energy_margin);
  j["distance_margin"] = reports::Number(b.distance_margin);
  j["min_distance"] = reports::Number(b.min_distance);
  j["max_energy"] = reports::Number(b.max_energy);
  j["energy_bound"] = reports::Number(b.energy_bound);
  j["best_index"] = r.best_index;
  j["first_violation_simulations"] = r.first_violation_simulations;
  j["violations"] = r.violations;
  j["restarts"] = r.restart_seeds.size();
  j["max_saturation_ratio"] = r.best.max_saturation_ratio;
  j["actuator_scale"] = scenario.actuator_scale;
  j["classification"] = r.classification;
  j["counterexample"] = cex_path;
  j["search"] = SearchOptionsToJson(o.search);
  // The protocol's keys at the top level too.
  j["seed"] = o.search.seed;
  j["optimizer"] = o.search.optimizer;
  j["budget"] = o.search.budget;
  j["threads"] = o.search.threads;
  j["control_points"] = o.search.control_points;
  j["interpolation"] = o.search.interpolation;
  j["effort_fraction"] = o.search.effort_fraction;
  j["keep_going"] = o.search.keep_going;
  j["init_samples"] = o.search.init_samples;
  j["restart_after"] = o.search.restart_after;
  j["initial_step"] = o.search.initial_step;
  j["duration"] = scenario.duration;
  j["numerical_failures"] = r.numerical_failures;
  j["rejected_starts"] = r.rejected_starts;
  j["uniform_samples"] = r.uniform_samples;
  j["uniform_violations"] = r.uniform_violations;
  j["clopper_pearson_upper_95"] = reports::Number(r.violation_probability_upper);
  j["wall_time_s"] = wall;
  j["scenario"] = o.scenario;
  j["method"] = analysis::ToString(scenario.method);
  j["provenance"] = reports::ProvenanceToJson(reports::CurrentProvenance());
  reports::WriteJson(o.out + "/result.json", j);
  if (progress.tty()) std::fprintf(stderr, "\n");
  if (o.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("%s with %s, optimizer %s, seed %llu: %s after %ld simulations (%.1f s)\n",
                scenario.name.c_str(), analysis::ToString(scenario.method),
                o.search.optimizer.c_str(), static_cast<unsigned long long>(o.search.seed),
                r.falsified ? "FALSIFIED" : "no violation found", r.simulations, wall);
    std::printf("  best rho = %.4f (energy margin %.4f, distance margin %.4f), %s\n", b.rho,
                b.energy_margin, b.distance_margin, r.classification.c_str());
    if (r.falsified)
      std::printf("  first violation at simulation %ld; %ld violating simulation(s)%s\n",
                  r.first_violation_simulations, r.violations,
                  o.search.keep_going ? "" : " (stopped at the first)");
    if (o.search.search_start)
      std::printf("  %ld proposed start(s) outside the safe start set, not simulated\n",
                  r.rejected_starts);
    if (!std::isnan(r.violation_probability_upper))
      std::printf("  violation probability <= %.4g (Clopper-Pearson 95%%, %ld uniform samples)\n",
                  r.violation_probability_upper, r.uniform_samples);
    std::printf("  wrote %s/result.json%s\n", o.out.c_str(),
                r.falsified ? (" and " + o.out + "/counterexample.json").c_str() : "");
  }
  return r.falsified ? kFailed : kOk;
}

int RunReplay(const ReplayOptions& o) {
  const analysis::Counterexample c = reports::ReadCounterexample(o.file);
  analysis::Scenario scenario = analysis::LoadScenario(c.scenario_path);
  if (!analysis::ParseMethod(c.method, &scenario.method))
    throw UsageError(o.file + ": key scenario.method = " + c.method +
                     "; must be none, ap, ap+ or ap+switch");
  if (!(c.duration > 0))
    throw UsageError(o.file + ": key scenario.duration = " + std::to_string(c.duration) +
                     "; must be > 0");
  scenario.duration = c.duration;
  scenario.control_rate = c.control_rate;
  scenario.integrator.accuracy = c.integrator_accuracy / 10;  // 10x tighter
  // RK4 has no error control: its step is what tightens.
  if (scenario.integrator.type == analysis::IntegratorType::kEigenRk4)
    scenario.integrator.max_step =
        (scenario.integrator.max_step > 0 ? scenario.integrator.max_step : 1e-3) / 10;

  // The run is replayed with the parameters the counterexample was found with
  // (a certification may have set them over the scenario file's); a scenario
  // file whose parameters changed since is named.
  bool params_match = true;
  {
    std::ifstream in(o.file);
    std::stringstream text;
    text << in.rdbuf();
    const nlohmann::json raw = nlohmann::json::parse(text.str(), nullptr, false);
    if (raw.is_object() && raw.contains("scenario") && raw["scenario"].is_object() &&
        raw["scenario"].contains("params")) {
      const nlohmann::json& recorded = raw["scenario"]["params"];
      params_match = recorded == reports::ParamsToJson(scenario.method, scenario.params);
      try {
        scenario.params = reports::ParamsFromJson(scenario.method, recorded);
      } catch (const std::invalid_argument& e) {
        throw UsageError(o.file + ": key scenario." + e.what());
      }
      if (!params_match)
        std::fprintf(stderr,
                     "note: %s: replaying with its own scenario.params; those of %s differ\n",
                     o.file.c_str(), c.scenario_path.c_str());
    }
  }

  const model::RobotModel& model = *scenario.model;
  std::unique_ptr<analysis::InputMapping> mapping_ptr;
  try {
    mapping_ptr = std::make_unique<analysis::InputMapping>(scenario, model, c.space);
  } catch (const std::invalid_argument& e) {
    throw UsageError(o.file + ": key search_space: " + e.what());
  }
  const analysis::InputMapping& mapping = *mapping_ptr;
  if (c.x.size() != mapping.dim())
    throw UsageError(o.file + ": key x has " + std::to_string(c.x.size()) +
                     " entries; the rule is control_points * coordinates" +
                     (mapping.searches_start() ? " + 2 * dofs + 1 start dims" : "") + " = " +
                     std::to_string(mapping.dim()));
  bool within = mapping.WithinBounds(c.torques, 1e-9) && c.times.size() == mapping.times().size();
  for (size_t k = 0; within && k < c.times.size(); ++k)  // the scenario's reference times
    within = std::abs(c.times[k] - mapping.times()[k]) <= 1e-9 * (1 + std::abs(c.times[k]));
  for (double xi : c.x) within = within && xi >= 0 && xi <= 1;
  const auto points = mapping.ControlPoints(c.x);
  const double scale = mapping.searches_reference() ? 1.0 : model.effort_limits().maxCoeff();
  for (size_t k = 0; within && k < points.size(); ++k)
    within = (points[k] - c.torques[k]).cwiseAbs().maxCoeff() <= 1e-6 * (1 + scale);
  // The start: the one x maps to, recorded, and inside the safe start set by
  // its own numbers (d* > d_end, E_A = T + V_A <= E_A,max: eqs. 10, 14),
  // computed here apart from the mapping.
  Eigen::VectorXd q0, qdot0;
  std::string why;
  auto data = model.MakeData();
  const double outside = mapping.StartState(c.x, model, data.get(), &q0, &qdot0, &why);
  bool start_safe = outside == 0;
  if (start_safe && mapping.searches_start()) {
    const analysis::ApPlusParams& p = scenario.params.ap_plus;
    model::Proximity prox = model.MakeProximity();
    model.SetState(q0, qdot0, data.get());
    model.CalcProximity(data.get(), 0.0, geometry::Backend::kFast, &prox);
    Eigen::MatrixXd M;
    model.CalcMassMatrix(*data, &M);
    const double d = prox.closest.distance;
    const double E_A = 0.5 * qdot0.dot(M * qdot0) + analysis::ApPlusPotential(d, p.d0, p.alpha);
    start_safe = d > p.d_end && E_A <= p.E_A_max * (1 + 1e-9);
    if (!start_safe)
      why = "d* = " + std::to_string(d) + " m, E_A = " + std::to_string(E_A) + " J";
  }
  // A searched start must be recorded; a fixed one, if recorded, must match.
  bool start_matches = !mapping.searches_start();
  if (c.q0.size() > 0)
    start_matches = c.q0.size() == q0.size() && c.qdot0.size() == qdot0.size() &&
                    (c.q0 - q0).cwiseAbs().maxCoeff() <= 1e-9 * (1 + q0.cwiseAbs().maxCoeff()) &&
                    (c.qdot0 - qdot0).cwiseAbs().maxCoeff() <=
                        1e-9 * (1 + qdot0.cwiseAbs().maxCoeff());
  within = within && start_safe && start_matches;
  if (!start_safe)
    std::fprintf(stderr, "%s: the start lies outside the safe start set: %s\n", o.file.c_str(),
                 why.c_str());
  if (!start_matches)
    std::fprintf(stderr, "%s: key start differs from the start its x maps to\n", o.file.c_str());

  analysis::Evaluation ev;
  if (start_safe) ev = analysis::EvaluateInput(scenario, mapping, c.x, &model, o.max_wall_s);
  const analysis::Robustness& b = ev.robustness;
  double exact = NAN;
  if (b.q_at_min_distance.size() == model.num_dofs()) {
    auto data = model.MakeData();
    model::Proximity prox = model.MakeProximity();
    model.SetState(b.q_at_min_distance, Eigen::VectorXd::Zero(model.num_dofs()), data.get());
    model.CalcProximity(data.get(), scenario.params.ap_plus.d0, geometry::Backend::kExact,
                        &prox);
    exact = prox.closest.distance;
  }
  const bool sign_agrees = (b.rho <= 0) == (c.expected_rho <= 0);
  const bool close = std::abs(b.rho - c.expected_rho) <= o.tolerance;
  const bool reproduced = within && sign_agrees && close;
  nlohmann::json j;
  j["reproduced"] = reproduced;
  j["robustness"] = reports::Number(b.rho);
  j["expected_robustness"] = reports::Number(c.expected_rho);
  j["tolerance"] = o.tolerance;
  j["energy_margin"] = reports::Number(b.energy_margin);
  j["distance_margin"] = reports::Number(b.distance_margin);
  j["min_distance"] = reports::Number(b.min_distance);
  j["exact_min_distance"] = reports::Number(exact);
  j["inputs_within_bounds"] = within;
  j["start_in_safe_set"] = start_safe;
  j["start_matches"] = start_matches;
  j["params_match"] = params_match;
  j["classification"] = ev.classification;
  j["expected_classification"] = c.classification;
  j["integrator_accuracy"] = scenario.integrator.accuracy;
  // The scenario's own plant (the reference), whichever the search ran on.
  j["plant"] = analysis::ToString(scenario.integrator.type);
  j["searched_plant"] = c.integrator_type;
  j["counterexample"] = o.file;
  if (o.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("%s: %s (rho %.5f, expected %.5f, tolerance %.3g; %s)\n", o.file.c_str(),
                reproduced ? "reproduced" : "NOT reproduced", b.rho, c.expected_rho, o.tolerance,
                ev.classification.c_str());
    std::printf("  inputs within bounds: %s; exact d* at the critical sample = %.6f m\n",
                within ? "yes" : "NO", exact);
    std::printf("  re-simulated on %s at accuracy %.3g (found on %s)\n",
                analysis::ToString(scenario.integrator.type), scenario.integrator.accuracy,
                c.integrator_type.empty() ? "an unrecorded plant" : c.integrator_type.c_str());
  }
  return reproduced ? kOk : kFailed;
}

}  // namespace apverify::verifier
