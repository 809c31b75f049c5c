// The certification's stages 3-5: the comparison experiments, the
// falsification and the control-rate sweep.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "analysis/certification/engine.h"
#include "analysis/certification/run_watch.h"
#include "analysis/falsification/input_mapping.h"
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
  std::vector<ExperimentResult> results;
  for (const ExperimentSpec& spec : ExperimentSpecs()) {
    Stage("experiment " + spec.key + ": " + spec.title + " (AP and AP+)");
    ExperimentOptions opt;
    opt.params = c_.params;
    opt.duration = c_.experiment_duration;
    internal::RunWatch ap_watch(Method::kAp, c_.params, c_.tolerances, spec.key + " ap", 1,
                                *model_, hooks_.on_run_progress);
    internal::RunWatch plus_watch(Method::kApPlus, c_.params, c_.tolerances, spec.key + " ap+", 1,
                                  *model_, hooks_.on_run_progress);
    opt.on_tick = [&](Method m, const TraceRow& row) {
      (m == Method::kAp ? ap_watch : plus_watch).Observe(row);
    };
    results.push_back(RunExperiment(spec, APVERIFY_SCENARIO_DIR, opt));
    const ExperimentResult& x = results.back();
    // The experiments run AP and AP+ (eqs. 6-28): a run is evidence for the
    // config only if it runs the config's method.
    e_.runs.push_back(internal::MakeRun("experiment", spec.key + " ap", x.ap.scenario, x.ap.result,
                                        ap_watch, *model_, c_.tolerances, c_.method == Method::kAp));
    e_.runs.push_back(internal::MakeRun("experiment", spec.key + " ap+", x.ap_plus.scenario,
                                        x.ap_plus.result, plus_watch, *model_, c_.tolerances,
                                        c_.method == Method::kApPlus));
    Stage(internal::RunLine(e_.runs[e_.runs.size() - 2]));
    Stage(internal::RunLine(e_.runs.back()));
    if (hooks_.on_experiment)
      for (auto& figure : hooks_.on_experiment(x)) e_.figures.push_back(std::move(figure));
  }
  e_.experiments_table = ExperimentTableMarkdown(results);
}

void Certification::RunFalsification() {
  const FalsificationPlan& fp = c_.falsification;
  size_t scenario_index = 0;
  const long total_runs = static_cast<long>(fp.scenarios.size() * fp.optimizers.size()) * fp.runs;
  long run_no = 0;
  for (const Scenario& base : fp.scenarios) {
    ++scenario_index;
    const Scenario s = SearchScenario(base, fp.search);
    for (const Optimizer optimizer : fp.optimizers) {
      for (int r = 0; r < fp.runs; ++r) {
        ++run_no;
        FalsifierOptions fo = fp.search;
        fo.optimizer = optimizer;
        // Seeded by what the run is, not by its position: adding a scenario or
        // an optimizer to the config leaves the other runs' seeds alone.
        fo.seed = DeriveSeed(c_.seed, model::Fnv1a64(s.name + "/" + ToString(optimizer)) +
                                          static_cast<uint64_t>(r));
        const std::string label = "falsify " + s.name + " " + ToString(optimizer);
        Stage("falsification " + std::to_string(run_no) + "/" + std::to_string(total_runs) +
              ": " + s.name + " with " + ToString(optimizer) + ", budget " +
              std::to_string(fo.budget) + " simulations, seed " + std::to_string(fo.seed));
        const double t0 = std::chrono::duration<double>(
                              std::chrono::steady_clock::now().time_since_epoch()).count();
        if (hooks_.on_search_progress)
          fo.on_progress = [&](long done, double best) {
            hooks_.on_search_progress(label, done, fo.budget, best);
          };
        const FalsifierResult res = Falsify(s, fo);
        FalsificationEvidence f = EvidenceOf(s, optimizer, r, fo, res);
        f.wall_time_s = std::chrono::duration<double>(
                            std::chrono::steady_clock::now().time_since_epoch()).count() - t0;
        if (res.falsified && hooks_.on_counterexample) {
          Counterexample cx = MakeCounterexample(s, fo, res);
          cx.scenario_path = fs::absolute(s.source).string();
          const std::string file = "counterexamples/" + std::to_string(scenario_index) + "_" +
                                   Sanitize(s.name) + "_" + ToString(optimizer) + "_run" +
                                   std::to_string(r) + ".json";
          if (hooks_.on_counterexample(cx, file)) {
            f.counterexample_file = file;
            f.replay_command = "apverify replay " + ShellQuote(o_.out + "/" + file);
          }
        }
        char line[200];
        std::snprintf(line, sizeof line, "  %s after %ld simulations, best rho %.4f (%s)",
                      res.falsified ? "VIOLATION" : "no violation", res.simulations, f.best_rho,
                      ToString(res.classification));
        Stage(line);
        if (!f.replay_command.empty()) Stage("  counterexample: " + f.replay_command);
        e_.falsification.push_back(f);
        if (res.best.x.size() == 0) continue;

        // The adversarial input itself, re-simulated under the invariant monitor
        // (dissipation and limiting are not part of rho).
        const InputMapping mapping(s, *s.model, fo.space);
        auto controller = mapping.MakeController(res.best.x);
        const std::string name =
            s.name + " worst input (" + ToString(optimizer) + " run " + std::to_string(r) + ")";
        internal::RunWatch watch(s.method, s.params, c_.tolerances, name, s.duration, *model_,
                                 hooks_.on_run_progress);
        SimulationOptions so;
        so.record_trace = false;
        so.controller = controller.get();
        if (res.best.q0.size() > 0) so.q0 = &res.best.q0, so.qdot0 = &res.best.qdot0;
        // It completed inside the falsifier: a busy machine must not stop it here.
        so.max_wall_s = 5 * fp.search.max_wall_s;
        so.on_tick = [&](const TraceRow& row) { watch.Observe(row); };
        so.probe_nominal = true;
        const SimulationResult sr = Simulate(s, so);
        e_.runs.push_back(
            internal::MakeRun("falsification", name, s, sr, watch, *model_, c_.tolerances, true));
        // Certify the lower of the two dense-time minima (the falsifier's and
        // the re-run's; they differ only by the integrator's round-off).
        const Robustness& rb = res.best.robustness;
        RunEvidence& last = e_.runs.back();
        if (rb.q_at_min_distance.size() == model_->num_dofs() &&
            rb.min_distance < last.min_distance) {
          last.min_distance = rb.min_distance;
          last.refined = true;
          last.exact = CertifyDistance(*model_, rb.q_at_min_distance, c_.tolerances);
        }
        Stage(internal::RunLine(e_.runs.back()));
      }
    }
  }
}

RateEvidence Certification::SearchRate(const Scenario& base, double rate, bool probe) {
  const FalsificationPlan& fp = c_.falsification;
  const RateSweepPlan& rp = c_.rate_sweep;
  Scenario s = base;
  s.control_rate = rate;
  RateEvidence re;
  re.rate = rate;
  re.probe = probe;
  const std::vector<Optimizer>& optimizers = rp.optimizers.empty() ? fp.optimizers : rp.optimizers;
  for (const Optimizer optimizer : optimizers) {
    FalsifierOptions fo = fp.search;  // the plan's full search
    fo.plant = PlantChoice::kFast;
    fo.optimizer = optimizer;
    fo.budget = rp.budget > 0 ? rp.budget : fp.search.budget;
    // The same seed at every rate: the rates are compared on the same inputs.
    fo.seed = DeriveSeed(c_.seed, model::Fnv1a64(std::string("rate_sweep/") + ToString(optimizer)));
    char label[96];
    std::snprintf(label, sizeof label, "rate %s Hz, %s", model::FormatNumber(rate).c_str(),
                  ToString(optimizer));
    Stage(std::string("control-rate search") + (probe ? " (bisection)" : "") + ": " + label +
          ", " + std::to_string(fo.budget) + " simulations");
    if (hooks_.on_search_progress)
      fo.on_progress = [&](long done, double best) {
        hooks_.on_search_progress(label, done, fo.budget, best);
      };
    const FalsifierResult res = Falsify(s, fo);
    re.simulations += res.simulations;
    if (optimizer == Optimizer::kRandom) {
      re.uniform_samples += res.uniform_samples;
      re.violation_probability_upper = res.violation_probability_upper;
    }
    if (!(res.best.robustness.rho >= re.best_rho)) re.best_rho = res.best.robustness.rho;
    if (res.falsified && !re.falsified) {
      re.falsified = true;
      re.classification = res.classification;
      if (hooks_.on_counterexample) {
        Counterexample cx = MakeCounterexample(s, fo, res);
        const std::string file = "counterexamples/rate_" + model::FormatNumber(rate) + "Hz_" +
                                 ToString(optimizer) + ".json";
        if (hooks_.on_counterexample(cx, file)) {
          re.counterexample_file = file;
          re.replay_command = "apverify replay " + ShellQuote(o_.out + "/" + file);
        }
      }
    }
    char line[200];
    std::snprintf(line, sizeof line, "  %s after %ld simulations, best rho %.4f",
                  res.falsified
                      ? ("VIOLATION (" + std::string(ToString(res.classification)) + ")").c_str()
                      : "no violation found",
                  res.simulations, res.best.robustness.rho);
    Stage(line);
    if (res.falsified) break;  // one violation decides the rate
  }
  return re;
}

void Certification::RunRateSweep() {
  const FalsificationPlan& fp = c_.falsification;
  const RateSweepPlan& rp = c_.rate_sweep;
  e_.required_rate = rp.required_rate;
  if (rp.rates.empty() || fp.scenarios.empty()) return;
  // Searched on the fast plant (the same model, checked against Simbody);
  // each counterexample names its scenario, which replays on Simbody.
  FalsifierOptions fast = fp.search;
  fast.plant = PlantChoice::kFast;
  const Scenario base = SearchScenario(fp.scenarios.front(), fast);
  for (double rate : rp.rates) e_.rate_sweep.push_back(SearchRate(base, rate, false));
  // The falsification stage searched the same scenario at its own rate: its
  // violation there is a violation of that rate (one story per report).
  for (const FalsificationEvidence& f : e_.falsification)
    if (f.falsified && f.scenario == base.name) {
      RateEvidence re;
      re.rate = base.control_rate;
      re.from_falsification = true;
      re.falsified = true;
      re.best_rho = f.best_rho;
      re.classification = f.classification;
      re.simulations = f.simulations;
      re.counterexample_file = f.counterexample_file;
      re.replay_command = f.replay_command;
      e_.rate_sweep.push_back(re);
      break;
    }
  const auto by_rate = [](const RateEvidence& a, const RateEvidence& b) { return a.rate < b.rate; };
  std::stable_sort(e_.rate_sweep.begin(), e_.rate_sweep.end(), by_rate);
  // Bisection between the fastest falsified rate and the next unfalsified.
  for (int probe = 0; probe < rp.max_probes; ++probe) {
    double fast = NAN, slow = NAN;  // falsified below, unfalsified above
    for (const RateEvidence& r : e_.rate_sweep)
      if (r.falsified) fast = r.rate;
    if (!std::isfinite(fast)) break;
    for (const RateEvidence& r : e_.rate_sweep)
      if (r.rate > fast && !r.falsified) {
        slow = r.rate;
        break;
      }
    if (!std::isfinite(slow) || slow / fast <= 1 + rp.resolution) break;
    const double mid = std::round(std::sqrt(fast * slow));
    if (mid <= fast || mid >= slow) break;
    e_.rate_sweep.push_back(SearchRate(base, mid, true));
    std::stable_sort(e_.rate_sweep.begin(), e_.rate_sweep.end(), by_rate);
  }
  for (const RateEvidence& r : e_.rate_sweep)
    if (r.falsified) e_.fastest_falsified_rate = r.rate;
  for (auto it = e_.rate_sweep.rbegin(); it != e_.rate_sweep.rend() && !it->falsified; ++it)
    e_.slowest_unfalsified_rate = it->rate;
}

}  // namespace apverify::analysis
