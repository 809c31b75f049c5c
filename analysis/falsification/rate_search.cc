// The search at one control rate: independent runs on a few threads, the
// first whose violation replays decides (rate_search.h).
#include "analysis/falsification/rate_search.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <thread>

#include "analysis/falsification/replay.h"
#include "analysis/falsification/statistics.h"
#include "model/file_hash.h"
#include "model/number_format.h"

namespace apverify::analysis {

namespace {

// The runs on up to o.threads threads in index order; once a run's violation
// replays, the runs after it are not started (those in flight finish and are
// not counted). Every run before the deciding one completes.
std::vector<RateRun> RunHere(const Scenario& s, const RateSearchOptions& o) {
  const int n = o.runs;
  std::vector<RateRun> runs(static_cast<size_t>(n));
  std::atomic<int> next{0};
  std::atomic<int> cut{n};  // the smallest run index whose violation replayed
  std::mutex lock;
  RateSearchOptions locked = o;  // progress under a lock: the caller's hook sees one thread
  if (o.on_progress)
    locked.on_progress = [&o, &lock](int run, long done, long budget, double best) {
      std::lock_guard<std::mutex> g(lock);
      o.on_progress(run, done, budget, best);
    };
  const auto worker = [&] {
    for (;;) {
      const int i = next.fetch_add(1);
      if (i >= n || i > cut.load()) return;
      RateRun& r = runs[static_cast<size_t>(i)];
      r = RunRateRun(s, locked, i);
      if (r.reproduced) {
        int c = cut.load();
        while (i < c && !cut.compare_exchange_weak(c, i)) {
        }
      }
    }
  };
  const int threads = std::clamp(o.threads, 1, n);
  if (threads == 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
    for (std::thread& t : pool) t.join();
  }
  return runs;
}

}  // namespace

FalsifierOptions RateRunOptions(const RateSearchOptions& o, int run) {
  FalsifierOptions fo = o.search;
  if (run % 2 == 0) {
    // The benchmark's own search: its space, from the scenario's start.
    const SearchSpace plan = fo.space;
    ApplyPreset(Preset::kBenchmark, &fo);
    fo.space.search_start = false;
    fo.space.search_reference = plan.search_reference;
    fo.space.reference_radius = plan.reference_radius;
  } else {
    // The plan's space (the start searched where it searches it) with the
    // preset's Nelder-Mead settings.
    const SearchSpace plan = fo.space;
    ApplyPreset(Preset::kBenchmark, &fo);
    fo.space = plan;
    fo.preset.clear();
  }
  fo.optimizer = o.optimizers.empty()
                     ? Optimizer::kNelderMead
                     : o.optimizers[static_cast<size_t>(run) % o.optimizers.size()];
  fo.budget = o.budget;
  fo.keep_going = false;
  fo.threads = 1;
  fo.seed = DeriveSeed(o.master_seed, model::Fnv1a64(o.label) + static_cast<uint64_t>(run));
  fo.on_progress = nullptr;
  fo.on_simulation = nullptr;
  return fo;
}

std::string ReplayDisagreement(const Counterexample& c, const Scenario& s, double max_wall_s) {
  ReplayOptions ro;
  ro.max_wall_s = max_wall_s;
  const ReplayResult r = ReplayAgainst(c, s, s.source, ro);
  if (r.reproduced) return "";
  std::string t = "searched rho " + model::FormatSignificant(c.expected_rho, 4) + " on " +
                  ToString(s.integrator.type) + "; replayed rho " +
                  model::FormatSignificant(r.evaluation.robustness.rho, 4) + " on " +
                  ToString(r.scenario.integrator.type) + " (10x finer) and " +
                  model::FormatSignificant(r.independent.robustness.rho, 4) + " on " +
                  r.independent_plant + " (tolerance " +
                  model::FormatSignificant(r.rho_tolerance, 2) + ")";
  std::vector<std::string> why = r.stale;
  why.insert(why.end(), r.reasons.begin(), r.reasons.end());
  for (size_t k = 0; k < why.size() && k < 2; ++k) t += (k == 0 ? ": " : "; ") + why[k];
  return t;
}

std::vector<std::string> RateSearchResult::disagreements() const {
  std::vector<std::string> out;
  for (const RateRun& r : runs)
    if (!r.disagreement.empty())
      out.push_back("run " + std::to_string(r.run) + " (seed " + std::to_string(r.options.seed) +
                    "): " + r.disagreement);
  return out;
}

std::string RateSearchResult::Effort() const {
  long budget = 0;
  for (const RateRun& r : runs) budget = std::max(budget, r.options.budget);
  return std::to_string(runs.size()) + (runs.size() == 1 ? " run" : " runs") + " x " +
         std::to_string(budget) + " simulations";
}

RateRun RunRateRun(const Scenario& s, const RateSearchOptions& o, int i) {
  RateRun r;
  r.run = i;
  r.options = RateRunOptions(o, i);
  if (o.on_progress)
    r.options.on_progress = [&o, i, budget = r.options.budget](long done, double best) {
      o.on_progress(i, done, budget, best);
    };
  r.result = Falsify(s, r.options);
  r.options.on_progress = nullptr;
  if (!r.result.falsified) return r;
  r.counterexample = MakeCounterexample(s, r.options, r.result);
  r.disagreement =
      o.replay_check
          ? o.replay_check(r.counterexample, s)
          : ReplayDisagreement(r.counterexample, s, 5 * std::max(1.0, o.search.max_wall_s));
  r.reproduced = r.disagreement.empty();
  return r;
}

RateSearchResult SearchAtRate(const Scenario& scenario, double rate,
                              const RateSearchOptions& o) {
  if (!(rate > 0)) throw std::invalid_argument("SearchAtRate: the rate must be > 0");
  if (o.runs < 1) throw std::invalid_argument("SearchAtRate: runs must be >= 1");
  Scenario s = scenario;
  s.control_rate = rate;
  const int n = o.runs;
  std::vector<RateRun> runs;
  if (o.execute) {
    // Every run, computed elsewhere; what a run is follows from its index.
    runs = o.execute(n, [&](int i) { return RunRateRun(s, o, i); });
    if (runs.size() != static_cast<size_t>(n))
      throw std::runtime_error("the rate search's runs came back " +
                               std::to_string(runs.size()) + " of " + std::to_string(n));
    for (int i = 0; i < n; ++i) {
      RateRun& r = runs[static_cast<size_t>(i)];
      r.run = i;
      r.options = RateRunOptions(o, i);
      if (r.result.falsified && r.counterexample.x.size() == 0)
        r.counterexample = MakeCounterexample(s, r.options, r.result);
    }
  } else {
    runs = RunHere(s, o);
  }
  int cut = n;
  for (int i = 0; i < n && cut == n; ++i)
    if (runs[static_cast<size_t>(i)].reproduced) cut = i;
  RateSearchResult out;
  out.rate = rate;
  out.deciding_run = cut < n ? cut : -1;
  for (int i = 0; i <= std::min(cut, n - 1); ++i) {
    RateRun& r = runs[static_cast<size_t>(i)];
    out.simulations += r.result.simulations;
    if (!(r.result.best.robustness.rho >= out.best_rho)) out.best_rho = r.result.best.robustness.rho;
    out.uniform_samples += r.result.uniform_samples;
    out.uniform_violations += r.result.uniform_violations;
    out.runs.push_back(std::move(r));
  }
  return out;
}

}  // namespace apverify::analysis
