// The certification's stage 5: the control-rate search. The sweep's rates,
// a bisection between the fastest violated and the slowest clean rate, and
// a self-check of the slowest clean rate with fresh seeds and twice the
// runs; a violation the self-check finds moves the boundary and the search
// goes on. Each rate is SearchAtRate's runs (analysis/falsification/
// rate_search.h): every violation replayed before it counts.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <thread>

#include "analysis/certification/engine.h"
#include "analysis/falsification/rate_search.h"
#include "analysis/falsification/statistics.h"
#include "model/number_format.h"

namespace apverify::analysis {
namespace {

namespace fs = std::filesystem;

// Self-checks at most: each one that finds a violation moves the boundary
// to a rate not yet self-checked.
constexpr int kMaxSelfChecks = 3;

const char* KindName(RateProbe kind) {
  switch (kind) {
    case RateProbe::kSweep: return "sweep";
    case RateProbe::kBisection: return "bisection";
    case RateProbe::kSelfCheck: return "self_check";
  }
  return "sweep";
}

// The distinct rates of `v`, each with whether every entry there is clean.
std::vector<std::pair<double, bool>> RateStatus(const std::vector<RateEvidence>& v) {
  std::vector<std::pair<double, bool>> out;
  for (const RateEvidence& r : v) {
    auto it = std::find_if(out.begin(), out.end(), [&](const auto& p) { return p.first == r.rate; });
    if (it == out.end()) out.emplace_back(r.rate, r.clean());
    else it->second = it->second && r.clean();
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Ascending by rate, entries of one rate in the order they were added.
void SortByRate(std::vector<RateEvidence>* v) {
  std::stable_sort(v->begin(), v->end(),
                   [](const RateEvidence& a, const RateEvidence& b) { return a.rate < b.rate; });
}

}  // namespace

double FastestViolatedRate(const std::vector<RateEvidence>& v) {
  double fast = NAN;
  for (const RateEvidence& r : v)
    if (r.falsified && !(r.rate <= fast)) fast = r.rate;
  return fast;
}

double SlowestCleanRate(const std::vector<RateEvidence>& v) {
  const auto status = RateStatus(v);
  double slow = NAN;
  for (auto it = status.rbegin(); it != status.rend() && it->second; ++it) slow = it->first;
  return slow;
}

Scenario Certification::RateBase() const {
  // Searched on the fast plant (the same model, checked against Simbody);
  // each counterexample replays on both.
  FalsifierOptions fast = c_.falsification.search;
  fast.plant = PlantChoice::kFast;
  Scenario s = SearchScenario(c_.falsification.scenarios.front(), fast);
  s.sampled_data = maxima_;
  return s;
}

RateSearchOptions Certification::RateOptions(RateProbe kind) const {
  const FalsificationPlan& fp = c_.falsification;
  const RateSweepPlan& rp = c_.rate_sweep;
  RateSearchOptions o;
  o.search = fp.search;
  o.search.plant = PlantChoice::kFast;
  o.optimizers = rp.optimizers;
  o.budget = rp.budget > 0 ? rp.budget : std::max(kBenchmarkBudget, fp.search.budget);
  o.runs = kind == RateProbe::kSweep       ? rp.runs
           : kind == RateProbe::kBisection ? rp.probe_runs
                                           : 2 * rp.probe_runs;
  o.master_seed = c_.seed;
  // The same seeds at every rate (the rates compared on the same inputs);
  // the self-check's fresh ones.
  o.label = kind == RateProbe::kSelfCheck ? "rate_search/self_check" : "rate_search/run";
  o.threads = o_.threads > 0 ? o_.threads
                             : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  return o;
}

RateRun Certification::RunRateSearchRun(double rate, RateProbe kind, int run) const {
  Scenario s = RateBase();
  s.control_rate = rate;
  return RunRateRun(s, RateOptions(kind), run);
}

EvidencePart Certification::SearchRate(const Scenario& base, double rate, RateProbe kind) const {
  Scenario s = base;
  s.control_rate = rate;
  s.sampled_data = maxima_;
  EvidencePart part;
  const auto say = [&](const std::string& line) {
    part.log.push_back(line);
    Stage(line);
  };
  RateSearchOptions o = RateOptions(kind);
  const std::string at = model::FormatNumber(rate) + " Hz";
  // Progress from this process's threads only (another rank's runs report
  // when they are done).
  if (hooks_.on_search_progress && !hooks_.distribute_rate_runs)
    o.on_progress = [&](int run, long done, long budget, double best) {
      hooks_.on_search_progress("rate " + at + ", run " + std::to_string(run), done, budget, best);
    };
  if (hooks_.distribute_rate_runs)
    o.execute = [&](int n, const std::function<RateRun(int)>& one) {
      return hooks_.distribute_rate_runs(rate, kind, n, one);
    };
  Stage(std::string("control-rate search") +
        (kind == RateProbe::kBisection   ? " (bisection)"
         : kind == RateProbe::kSelfCheck ? " (self-check, fresh seeds)"
                                         : "") +
        ": rate " + at + ", up to " + std::to_string(o.runs) + " runs x " +
        std::to_string(o.budget) + " simulations");
  const RateSearchResult res = SearchAtRate(s, rate, o);

  RateEvidence re;
  re.rate = rate;
  re.probe = kind == RateProbe::kBisection;
  re.self_check = kind == RateProbe::kSelfCheck;
  re.runs = static_cast<int>(res.runs.size());
  re.runs_planned = o.runs;
  re.budget = o.budget;
  re.simulations = res.simulations;
  re.best_rho = res.best_rho;
  re.uniform_samples = res.uniform_samples;
  re.disagreements = res.disagreements();
  if (!res.falsified() && res.uniform_samples > 0)
    re.violation_probability_upper =
        ClopperPearsonUpper(res.uniform_samples, res.uniform_violations);
  for (const RateRun& r : res.runs) {
    char line[240];
    const char* start = r.options.space.search_start ? "start searched" : "scenario's start";
    if (r.reproduced)
      std::snprintf(line, sizeof line, "  run %d (%s, %s): VIOLATION (%s) after %ld simulations, "
                    "rho %.4f; its replay reproduces it", r.run, ToString(r.options.optimizer),
                    start, ToString(r.result.classification), r.result.simulations,
                    r.result.best.robustness.rho);
    else if (r.result.falsified)
      std::snprintf(line, sizeof line, "  run %d (%s, %s): a violation after %ld simulations that "
                    "its replay does not reproduce (numerical disagreement)", r.run,
                    ToString(r.options.optimizer), start, r.result.simulations);
    else
      std::snprintf(line, sizeof line, "  run %d (%s, %s): no violation found after %ld "
                    "simulations, best rho %.4f", r.run, ToString(r.options.optimizer), start,
                    r.result.simulations, r.result.best.robustness.rho);
    say(line);
    if (!r.disagreement.empty()) say("    " + r.disagreement);
  }
  if (res.falsified()) {
    const RateRun& d = res.runs[static_cast<size_t>(res.deciding_run)];
    re.falsified = true;
    re.classification = d.result.classification;
    re.counterexample_file = "counterexamples/rate_" + model::FormatNumber(rate) + "Hz_" +
                             KindName(kind) + "_run" + std::to_string(d.run) + ".json";
    re.replay_command = "apverify replay " + ShellQuote(o_.out + "/" + re.counterexample_file);
    Counterexample cx = d.counterexample;
    cx.scenario_path = fs::absolute(s.source).string();
    part.counterexamples.emplace_back(re.counterexample_file, std::move(cx));
  } else if (re.unresolved()) {
    say("  rate " + at + " unresolved: " + std::to_string(re.disagreements.size()) +
        " violation(s), none reproduced by its replay");
  }
  part.rates.push_back(re);
  return part;
}

void Certification::SearchRateUnit(const Scenario& base, double rate, RateProbe kind) {
  const std::string key = "rate/" + model::FormatNumber(rate) + "/" + KindName(kind);
  EvidencePart part;
  if (Recall(key, &part)) {
    Stage("control-rate search: " + model::FormatNumber(rate) + " Hz (" + KindName(kind) +
          ") from the journal");
    Add(std::move(part), true);
    return;
  }
  part = SearchRate(base, rate, kind);
  Commit(key, &part);
  Add(std::move(part), false);
}

void Certification::Bisect(const Scenario& base, int* probes) {
  const RateSweepPlan& rp = c_.rate_sweep;
  while (*probes < rp.max_probes) {
    const double fast = FastestViolatedRate(e_.rate_sweep);
    const double slow = SlowestCleanRate(e_.rate_sweep);
    if (!std::isfinite(fast) || !std::isfinite(slow) || slow / fast <= 1 + rp.resolution) return;
    const double mid = std::round(std::sqrt(fast * slow));
    if (mid <= fast || mid >= slow) return;
    // A rate searched before and left unresolved is not probed again.
    for (const RateEvidence& r : e_.rate_sweep)
      if (r.rate == mid) return;
    SearchRateUnit(base, mid, RateProbe::kBisection);
    ++*probes;
    SortByRate(&e_.rate_sweep);
  }
}

void Certification::RunRateSweep() {
  const FalsificationPlan& fp = c_.falsification;
  const RateSweepPlan& rp = c_.rate_sweep;
  e_.required_rate = rp.required_rate;
  if (rp.rates.empty() || fp.scenarios.empty()) return;
  const Scenario base = RateBase();
  for (double rate : rp.rates) SearchRateUnit(base, rate, RateProbe::kSweep);
  // The falsification stage searched the same scenario at its own rate: its
  // violation there (one that replays) is a violation of that rate.
  for (const FalsificationEvidence& f : e_.falsification)
    if (f.falsified && f.disagreement.empty() && f.scenario == base.name) {
      RateEvidence re;
      re.rate = base.control_rate;
      re.from_falsification = true;
      re.falsified = true;
      re.runs = re.runs_planned = 1;
      re.budget = f.budget;
      re.best_rho = f.best_rho;
      re.classification = f.classification;
      re.simulations = f.simulations;
      re.counterexample_file = f.counterexample_file;
      re.replay_command = f.replay_command;
      e_.rate_sweep.push_back(re);
      break;
    }
  SortByRate(&e_.rate_sweep);
  int probes = 0;
  std::set<double> checked;
  for (int check = 0; check < kMaxSelfChecks; ++check) {
    Bisect(base, &probes);
    const double slow = SlowestCleanRate(e_.rate_sweep);
    if (!std::isfinite(slow) || !checked.insert(slow).second) break;
    SearchRateUnit(base, slow, RateProbe::kSelfCheck);
    SortByRate(&e_.rate_sweep);
    if (SlowestCleanRate(e_.rate_sweep) == slow) break;  // the claim held
  }
  e_.fastest_falsified_rate = FastestViolatedRate(e_.rate_sweep);
  e_.slowest_unfalsified_rate = SlowestCleanRate(e_.rate_sweep);
}

}  // namespace apverify::analysis
