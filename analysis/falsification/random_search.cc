// Uniform random search: the samples drawn serially from the run's seed,
// simulated on any number of threads, reduced in index order.
#include <atomic>
#include <mutex>
#include <thread>
#include <vector>

#include "analysis/falsification/search_internal.h"

namespace apverify::analysis::internal {

FalsifierResult RandomSearch(const Scenario& scenario, const InputMapping& mapping,
                             const FalsifierOptions& o) {
  const long n = o.budget;
  const int threads = std::max(1, o.threads);
  std::vector<Evaluation> results(n);
  std::vector<char> done(n, 0);
  // The samples are drawn serially (cheap: a start check at most), so that
  // sample i is the same with any number of threads.
  std::vector<Eigen::VectorXd> samples(n);
  std::vector<long> rejected_before(n);
  const model::RobotModel& model = *scenario.model;
  {
    UniformStream stream(mapping, model, o.seed, n);
    for (long i = 0; i < n; ++i) {
      samples[i] = stream.Next();
      rejected_before[i] = stream.rejected();
    }
  }
  std::atomic<long> next{0};
  // Without keep_going: the lowest violating index so far; samples above it
  // are not needed.
  std::atomic<long> stop_at{n};
  std::mutex progress_mutex;
  long finished = 0;
  double best_rho = INFINITY;
  auto worker = [&]() {
    for (;;) {
      const long i = next.fetch_add(1);
      if (i >= n || i > stop_at.load()) return;
      results[i] = EvaluateInput(scenario, mapping, samples[i], o.max_wall_s, o.refine_steps);
      done[i] = 1;
      if (results[i].violates() && !o.keep_going) {
        long cur = stop_at.load();
        while (i < cur && !stop_at.compare_exchange_weak(cur, i)) {
        }
      }
      if (o.on_progress || o.on_simulation) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        ++finished;
        best_rho = std::min(best_rho, results[i].robustness.rho);
        if (o.on_progress) o.on_progress(finished, best_rho);
        if (o.on_simulation) o.on_simulation(results[i]);
      }
    }
  };
  if (threads == 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
  }
  // Reduce in index order (up to the first violation unless keep_going):
  // independent of the thread count.
  FalsifierResult out;
  const long last = std::min(n - 1, stop_at.load());
  for (long i = 0; i <= last; ++i) {
    if (!done[i]) throw std::logic_error("RandomSearch: sample " + std::to_string(i) + " missing");
    ++out.simulations;
    if (!results[i].completed) ++out.numerical_failures;
    if (results[i].left_joint_range) ++out.invalid_runs;
    if (results[i].saturated) ++out.saturated_runs;
    if (Inconclusive(results[i])) ++out.uniform_incomplete;
    if (out.best_index < 0 || Better(results[i], out.best)) {
      out.best = results[i];
      out.best_index = i;
    }
    if (results[i].violates()) {
      ++out.violations;
      if (out.first_violation_simulations < 0) out.first_violation_simulations = i + 1;
    }
  }
  out.uniform_samples = out.simulations;
  out.uniform_violations = out.violations;
  out.rejected_starts = rejected_before[last];
  out.falsified = out.violations > 0;
  out.classification = out.falsified ? out.best.classification : Violation::kNone;
  // Stopping at the first violation biases the count; the bound is only
  // reported for an unbiased sample.
  if (out.uniform_samples > 0 && (o.keep_going || !out.falsified))
    out.violation_probability_upper = ClopperPearsonUpper(
        out.uniform_samples, out.uniform_violations + out.uniform_incomplete);
  return out;
}

}  // namespace apverify::analysis::internal
