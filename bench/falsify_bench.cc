// Falsification throughput on the fast plant (issue 20): simulations per CPU
// second of the thread (per core) for the mutant suite's scenarios, each
// search what `apverify falsify SCENARIO --optimizer random --plant fast`
// runs (the benchmark preset, seed 1): every simulation 2.5 s at 1 kHz with
// AP+ or AP, d* refined between the ticks. Counters: sims_per_cpu_s (the
// figure of the issue), sims_per_wall_s, and ms_per_sim.
#include <time.h>

#include <string>

#include <benchmark/benchmark.h>

#include "analysis/falsification/options.h"
#include "analysis/falsification/search.h"
#include "analysis/simulation/scenario.h"

namespace apverify::analysis {
namespace {

double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// One random search of `budget` simulations per iteration.
void FalsifyFast(benchmark::State& state, const std::string& name, long budget) {
  FalsifierOptions o = PresetOptions(Preset::kBenchmark);
  o.optimizer = Optimizer::kRandom;
  o.budget = budget;
  o.seed = 1;
  o.keep_going = true;  // the whole budget, falsified or not
  o.plant = PlantChoice::kFast;
  const Scenario s =
      SearchScenario(LoadScenario(APVERIFY_SCENARIO_DIR "/mutants/" + name + ".yaml"), o);
  long sims = 0;
  const double cpu0 = ThreadCpuSeconds();
  for (auto _ : state) {
    const FalsifierResult r = Falsify(s, o);
    benchmark::DoNotOptimize(r.best.robustness.rho);
    sims += r.simulations;
  }
  const double cpu = ThreadCpuSeconds() - cpu0;
  state.counters["sims_per_cpu_s"] = sims / cpu;
  state.counters["ms_per_sim"] = 1e3 * cpu / static_cast<double>(sims);
  state.counters["sims_per_wall_s"] =
      benchmark::Counter(static_cast<double>(sims), benchmark::Counter::kIsRate);
}

#define APVERIFY_FALSIFY_BENCH(name)                                     \
  void BM_FalsifyFast_##name(benchmark::State& state) {                  \
    FalsifyFast(state, #name, 20);                                       \
  }                                                                      \
  BENCHMARK(BM_FalsifyFast_##name)->Unit(benchmark::kMillisecond)->UseRealTime();

APVERIFY_FALSIFY_BENCH(ap_plus_control)
APVERIFY_FALSIFY_BENCH(ap_plus_weak_actuators)
APVERIFY_FALSIFY_BENCH(ap_plus_no_limiting)
APVERIFY_FALSIFY_BENCH(ap_baseline)

}  // namespace
}  // namespace apverify::analysis

BENCHMARK_MAIN();
