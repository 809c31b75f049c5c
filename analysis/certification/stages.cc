// The certification's stages 3 and 4: the comparison experiments and the
// falsification (stage 5, the control-rate search, is rate_sweep.cc).
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "analysis/certification/engine.h"
#include "analysis/certification/run_watch.h"
#include "analysis/falsification/input_mapping.h"
#include "analysis/falsification/rate_search.h"
#include "analysis/falsification/search.h"
#include "analysis/falsification/statistics.h"
#include "analysis/simulation/simulator.h"
#include "model/file_hash.h"
#include "model/number_format.h"

#ifndef APVERIFY_SCENARIO_DIR
#error "APVERIFY_SCENARIO_DIR must name the folder of the shipped scenarios"
#endif

namespace apverify::analysis {
namespace {

namespace fs = std::filesystem;

// A file name of [A-Za-z0-9_.-] only.
std::string Sanitize(std::string name) {
  for (char& ch : name)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '_' && ch != '.' && ch != '-')
      ch = '_';
  return name;
}

FalsificationEvidence EvidenceOf(const Scenario& s, Optimizer optimizer, int run,
                                 const FalsifierOptions& fo, const FalsifierResult& res) {
  FalsificationEvidence f;
  f.scenario = s.name;
  f.source = s.source;
  f.optimizer = optimizer;
  f.run = run;
  f.seed = fo.seed;
  f.budget = fo.budget;
  f.duration = s.duration;
  f.falsified = res.falsified;
  f.simulations = res.simulations;
  f.best_rho = res.best.robustness.rho;
  f.energy_margin = res.best.robustness.energy_margin;
  f.distance_margin = res.best.robustness.distance_margin;
  f.min_distance = res.best.robustness.min_distance;
  f.classification = res.classification;
  f.uniform_samples = res.uniform_samples;
  f.uniform_violations = res.uniform_violations;
  f.violation_probability_upper = res.violation_probability_upper;
  f.numerical_failures = res.numerical_failures;
  return f;
}

}  // namespace

void Certification::RunExperiments() {
  if (!c_.experiments) return;
  const bool builtin =
      fs::weakly_canonical(c_.robot_path) == fs::weakly_canonical(model::BuiltinRobotPath());
  if (!builtin) {
    Stage("experiments skipped: they are defined on the built-in M545");
    e_.skipped.push_back("experiments: defined on the built-in M545 only, not on " +
                         c_.robot.name);
    return;
  }
  const std::string key = "experiments";
  EvidencePart part;
  if (Recall(key, &part)) {
    Stage("experiments: from the journal (their traces and figures are in the folder)");
    Add(std::move(part), true);
    return;
  }
  const auto say = [&](const std::string& line) {
    part.log.push_back(line);
    Stage(line);
  };
  std::vector<ExperimentResult> results;
  for (const ExperimentSpec& spec : ExperimentSpecs()) {
    Stage("experiment " + spec.key + ": " + spec.title + " (AP and AP+)");
    ExperimentOptions opt;
    opt.params = c_.params;
    opt.duration = c_.experiment_duration;
    const InvariantTolerances tol = TolerancesAt(e_.configured_rate);
    internal::RunWatch ap_watch(Method::kAp, c_.params, tol, spec.key + " ap", 1,
                                *model_, hooks_.on_run_progress);
    internal::RunWatch plus_watch(Method::kApPlus, c_.params, tol, spec.key + " ap+", 1,
                                  *model_, hooks_.on_run_progress);
    opt.on_tick = [&](Method m, const TraceRow& row) {
      (m == Method::kAp ? ap_watch : plus_watch).Observe(row);
    };
    results.push_back(RunExperiment(spec, APVERIFY_SCENARIO_DIR, opt));
    const ExperimentResult& x = results.back();
    // The experiments run AP and AP+ (eqs. 6-28): a run is evidence for the
    // config only if it runs the config's method.
    part.runs.push_back(internal::MakeRun("experiment", spec.key + " ap", x.ap.scenario,
                                          x.ap.result, ap_watch, *model_, tol,
                                          c_.method == Method::kAp));
    part.runs.push_back(internal::MakeRun("experiment", spec.key + " ap+", x.ap_plus.scenario,
                                          x.ap_plus.result, plus_watch, *model_, tol,
                                          c_.method == Method::kApPlus));
    say(internal::RunLine(part.runs[part.runs.size() - 2]));
    say(internal::RunLine(part.runs.back()));
    if (hooks_.on_experiment)
      for (auto& figure : hooks_.on_experiment(x)) part.figures.push_back(std::move(figure));
  }
  part.experiments_table = ExperimentTableMarkdown(results);
  Commit(key, &part);
  Add(std::move(part), false);
}

int Certification::falsification_units() const {
  const FalsificationPlan& fp = c_.falsification;
  return static_cast<int>(fp.scenarios.size() * fp.optimizers.size()) * fp.runs;
}

namespace {

struct UnitId {
  size_t scenario;  ///< index in the plan
  Optimizer optimizer;
  int run;
};

UnitId Decode(const FalsificationPlan& fp, int unit) {
  const int per_scenario = static_cast<int>(fp.optimizers.size()) * fp.runs;
  return {static_cast<size_t>(unit / per_scenario),
          fp.optimizers[static_cast<size_t>((unit % per_scenario) / fp.runs)],
          unit % fp.runs};
}

}  // namespace

std::string Certification::FalsificationKey(int unit) const {
  const UnitId u = Decode(c_.falsification, unit);
  return "falsification/" + std::to_string(u.scenario) + "/" +
         c_.falsification.scenarios[u.scenario].name + "/" + ToString(u.optimizer) + "/" +
         std::to_string(u.run);
}

EvidencePart Certification::RunFalsificationUnit(int unit, bool live) const {
  const FalsificationPlan& fp = c_.falsification;
  const UnitId u = Decode(fp, unit);
  Scenario s = SearchScenario(fp.scenarios[u.scenario], fp.search);
  s.sampled_data = maxima_;
  const Optimizer optimizer = u.optimizer;
  const int r = u.run;
  EvidencePart part;
  const auto say = [&](const std::string& line) {
    part.log.push_back(line);
    if (live) Stage(line);
  };
  FalsifierOptions fo = fp.search;
  fo.optimizer = optimizer;
  // Seeded by what the run is, not by its position: adding a scenario or
  // an optimizer to the config leaves the other runs' seeds alone.
  fo.seed = DeriveSeed(c_.seed, model::Fnv1a64(s.name + "/" + ToString(optimizer)) +
                                    static_cast<uint64_t>(r));
  const std::string label = "falsify " + s.name + " " + ToString(optimizer);
  say("falsification " + std::to_string(unit + 1) + "/" + std::to_string(falsification_units()) +
      ": " + s.name + " with " + ToString(optimizer) + ", budget " + std::to_string(fo.budget) +
      " simulations, seed " + std::to_string(fo.seed));
  const double t0 =
      std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  if (live && hooks_.on_search_progress)
    fo.on_progress = [&](long done, double best) {
      hooks_.on_search_progress(label, done, fo.budget, best);
    };
  const FalsifierResult res = Falsify(s, fo);
  FalsificationEvidence f = EvidenceOf(s, optimizer, r, fo, res);
  f.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count() -
      t0;
  // A violation counts only if its replay (finer, and on the other plant)
  // reproduces it: no file is left that fails `apverify replay`.
  Counterexample cx;
  if (res.falsified) {
    cx = MakeCounterexample(s, fo, res);
    f.disagreement = ReplayDisagreement(cx, s, 5 * std::max(1.0, fp.search.max_wall_s));
  }
  if (res.falsified && f.disagreement.empty()) {
    cx.scenario_path = fs::absolute(s.source).string();
    f.counterexample_file = "counterexamples/" + std::to_string(u.scenario + 1) + "_" +
                            Sanitize(s.name) + "_" + ToString(optimizer) + "_run" +
                            std::to_string(r) + ".json";
    f.replay_command = "apverify replay " + ShellQuote(o_.out + "/" + f.counterexample_file);
    part.counterexamples.emplace_back(f.counterexample_file, std::move(cx));
  }
  char line[200];
  std::snprintf(line, sizeof line, "  %s after %ld simulations, best rho %.4f (%s)",
                res.falsified ? "VIOLATION" : "no violation", res.simulations, f.best_rho,
                ToString(res.classification));
  say(line);
  if (!f.replay_command.empty()) say("  counterexample: " + f.replay_command);
  if (!f.disagreement.empty())
    say("  not reproduced by its replay (numerical disagreement: " + f.disagreement +
        "): no counterexample written, the run unresolved");
  part.falsification.push_back(f);
  if (res.best.x.size() == 0) return part;

  // The adversarial input itself, re-simulated under the invariant monitor
  // (dissipation and limiting are not part of rho).
  const InputMapping mapping(s, *s.model, fo.space);
  auto controller = mapping.MakeController(res.best.x);
  const std::string name =
      s.name + " worst input (" + ToString(optimizer) + " run " + std::to_string(r) + ")";
  const InvariantTolerances tol = TolerancesAt(s.control_rate);
  internal::RunWatch watch(s.method, s.params, tol, name, s.duration, *model_,
                           live ? hooks_.on_run_progress : nullptr);
  SimulationOptions so;
  so.record_trace = false;
  so.controller = controller.get();
  if (res.best.q0.size() > 0) so.q0 = &res.best.q0, so.qdot0 = &res.best.qdot0;
  // It completed inside the falsifier: a busy machine must not stop it here.
  so.max_wall_s = 5 * fp.search.max_wall_s;
  so.on_tick = [&](const TraceRow& row) { watch.Observe(row); };
  so.probe_nominal = true;
  const SimulationResult sr = Simulate(s, so);
  part.runs.push_back(
      internal::MakeRun("falsification", name, s, sr, watch, *model_, tol, true));
  // Certify the lower of the two dense-time minima (the falsifier's and
  // the re-run's; they differ only by the integrator's round-off).
  const Robustness& rb = res.best.robustness;
  RunEvidence& last = part.runs.back();
  if (rb.q_at_min_distance.size() == model_->num_dofs() && rb.min_distance < last.min_distance) {
    last.min_distance = rb.min_distance;
    last.refined = true;
    last.exact = CertifyDistance(*model_, rb.q_at_min_distance, tol);
  }
  say(internal::RunLine(last));
  return part;
}

void Certification::RunFalsification() {
  const int n = falsification_units();
  std::vector<EvidencePart> parts(static_cast<size_t>(n));
  std::vector<char> have(static_cast<size_t>(n), 0);
  std::vector<int> todo;
  for (int u = 0; u < n; ++u) {
    if (Recall(FalsificationKey(u), &parts[u]))
      have[u] = 1;
    else
      todo.push_back(u);
  }
  if (todo.size() < static_cast<size_t>(n))
    Stage("falsification: " + std::to_string(n - static_cast<int>(todo.size())) + " of " +
          std::to_string(n) + " runs from the journal");
  const auto done = [&](int u, EvidencePart part) {
    Commit(FalsificationKey(u), &part);
    parts[u] = std::move(part);
    have[u] = 2;
  };
  if (hooks_.distribute) {
    // Collective in an MPI job: called even with nothing left to do.
    hooks_.distribute(todo, [this](int u) { return RunFalsificationUnit(u, false); }, done);
  } else {
    for (int u : todo) done(u, RunFalsificationUnit(u, true));
  }
  // In the units' order, whatever order they finished in.
  for (int u = 0; u < n; ++u) {
    if (!have[u])
      throw std::runtime_error("falsification run " + FalsificationKey(u) + " did not finish");
    Add(std::move(parts[u]), have[u] == 1);
  }
}

}  // namespace apverify::analysis
