// Does the rate boundary certify prints survive the benchmark's own search?
// (issue 34). Runs a certification's falsification and control-rate search
// stages on CONFIG (default: the built-in M545's), then a campaign of the
// falsification benchmark's preset (5 runs x 300 simulations, master seed
// 1000: seeds certify does not use) on the rate search's scenario at the
// slowest clean rate and at 1.2 times it. Prints each rate's falsified runs
// and exits 1 if any run found a violation, 0 if none did.
//
//   rate_boundary_bench [CONFIG] [--runs R] [--budget N] [--seed S]
//
// Not a CI test: about two minutes on the M545 with 2 cores.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "analysis/certification/certify_config.h"
#include "analysis/certification/engine.h"
#include "analysis/falsification/campaign.h"
#include "analysis/falsification/sampled_data_gate.h"
#include "model/yaml_reader.h"

#ifndef APVERIFY_SCENARIO_DIR
#error "APVERIFY_SCENARIO_DIR must name the folder of the shipped scenarios"
#endif

using namespace apverify;
using analysis::Scenario;

namespace {

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

int main(int argc, char** argv) {
  std::string config = std::string(APVERIFY_SCENARIO_DIR) + "/certify/m545_ap_plus.yaml";
  int runs = 5;
  long budget = 300;
  uint64_t seed = 1000;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--runs" && i + 1 < argc) runs = std::atoi(argv[++i]);
    else if (a == "--budget" && i + 1 < argc) budget = std::atol(argv[++i]);
    else if (a == "--seed" && i + 1 < argc) seed = std::strtoull(argv[++i], nullptr, 10);
    else if (a.rfind("--", 0) != 0) config = a;
    else {
      std::fprintf(stderr, "usage: rate_boundary_bench [CONFIG] [--runs R] [--budget N] [--seed S]\n");
      return 2;
    }
  }
  try {
    const analysis::CertifyConfig c = analysis::LoadCertifyConfig(config);
    analysis::CertificationOptions co;
    co.out = "/tmp/rate_boundary_bench";
    analysis::CertificationHooks hooks;
    hooks.on_stage = [](const std::string& line) { std::fprintf(stderr, "certify: %s\n", line.c_str()); };
    const double t0 = Now();
    analysis::Certification cert(c, co, hooks);
    cert.RunFalsification();
    cert.RunRateSweep();
    const analysis::Evidence& e = cert.evidence();
    const double t_search = Now() - t0;
    const double slow = e.slowest_unfalsified_rate;
    std::printf("config %s\ncertify's rate search (%.1f s): fastest violated %g Hz, slowest clean %g Hz\n",
                config.c_str(), t_search, e.fastest_falsified_rate, slow);
    if (!std::isfinite(slow)) {
      std::printf("no clean rate: nothing to check\n");
      return 0;
    }
    analysis::FalsifierOptions fast = c.falsification.search;
    fast.plant = analysis::PlantChoice::kFast;
    const Scenario base = analysis::SearchScenario(c.falsification.scenarios.front(), fast);
    std::vector<Scenario> at;
    for (double rate : {slow, std::round(1.2 * slow)}) {
      Scenario s = base;
      s.control_rate = rate;
      analysis::AttachSampledData(&s, c.enclosure);
      at.push_back(s);
    }
    analysis::CampaignOptions o;
    o.runs = runs;
    o.search = analysis::PresetOptions(analysis::Preset::kBenchmark);
    o.search.budget = budget;
    o.search.seed = seed;
    o.search.plant = analysis::PlantChoice::kFast;
    analysis::CheckCampaignOptions(o);
    // (scenario, run) tasks on every core, each a function of its identity.
    const int n = static_cast<int>(at.size()) * runs;
    std::vector<analysis::CampaignRun> done(static_cast<size_t>(n));
    std::mutex lock;
    int next = 0;
    const auto worker = [&] {
      for (;;) {
        int t;
        {
          std::lock_guard<std::mutex> g(lock);
          t = next++;
        }
        if (t >= n) return;
        done[static_cast<size_t>(t)] =
            analysis::RunCampaignTask(at[static_cast<size_t>(t / runs)], t / runs, t % runs, o);
      }
    };
    const double t1 = Now();
    std::vector<std::thread> pool;
    const int threads = std::max(1u, std::thread::hardware_concurrency());
    for (int k = 0; k < threads; ++k) pool.emplace_back(worker);
    for (std::thread& th : pool) th.join();
    const analysis::CampaignResult r = analysis::SummarizeCampaign(at.size(), o, done);
    long falsified = 0;
    for (size_t i = 0; i < at.size(); ++i) {
      const analysis::CampaignSummary& x = r.summaries[i];
      std::printf("campaign at %g Hz (benchmark preset, %d runs x %ld simulations, seed %llu): "
                  "%ld of %ld runs falsified, best rho %.4f\n",
                  at[i].control_rate, runs, budget, static_cast<unsigned long long>(seed),
                  x.falsified_runs, x.runs, x.best_rho);
      falsified += x.falsified_runs;
    }
    std::printf("campaign time %.1f s on %d threads\n", Now() - t1, threads);
    return falsified == 0 ? 0 : 1;
  } catch (const model::InputError& e) {
    for (const std::string& m : e.messages()) std::fprintf(stderr, "error: %s\n", m.c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}
