#pragma once
// Internal to the searches (random_search.cc, nlopt_search.cc): the uniform
// samples and the rule that picks the run to report.
#include <algorithm>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

#include "analysis/falsification/input_mapping.h"
#include "analysis/falsification/robustness.h"
#include "analysis/falsification/search.h"
#include "analysis/falsification/statistics.h"

namespace apverify::analysis::internal {

// A uniform decision vector from one seed.
inline Eigen::VectorXd UniformSample(int dim, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::VectorXd x(dim);
  for (int i = 0; i < dim; ++i) x[i] = u(rng);
  return x;
}

// The run to report: valid runs before invalid ones (that left a joint
// range), violations first, among them the most severe class first (a real
// counterexample before a saturated one before ...), then the smaller rho.
inline bool Better(const Evaluation& a, const Evaluation& b) {
  const bool ia = a.classification == Violation::kInvalid;
  const bool ib = b.classification == Violation::kInvalid;
  if (ia != ib) return ib;
  const bool va = a.violates(), vb = b.violates();
  if (va != vb) return va;
  const int sa = Severity(a.classification), sb = Severity(b.classification);
  if (va && vb && sa != sb) return sa < sb;
  return a.robustness.rho < b.robustness.rho;
}

// How many proposed starts outside the safe start set a run may meet before
// the set is taken to be out of the search's reach.
inline long MaxRejections(long budget) { return 1000 * std::max(budget, 10L); }

// The uniform samples of a run, in order: candidate j is
// UniformSample(dim, DeriveSeed(seed, j)); with a searched start those
// outside the safe start set are skipped and counted.
class UniformStream {
 public:
  UniformStream(const InputMapping& mapping, const model::RobotModel& model, uint64_t seed,
                long budget)
      : mapping_(mapping), model_(model), data_(model.MakeData()), seed_(seed),
        max_rejections_(MaxRejections(budget)) {}
  Eigen::VectorXd Next() {
    for (;;) {
      Eigen::VectorXd x = UniformSample(mapping_.dim(), DeriveSeed(seed_, next_++));
      if (!mapping_.searches_start() ||
          mapping_.StartState(x, model_, data_.get(), &q0_, &qdot0_) == 0)
        return x;
      if (++rejected_ > max_rejections_)
        throw std::invalid_argument(
            "search_start: no start inside the safe start set (d* > d_end, V_A < E_A_max "
            "within the joint limits) in " + std::to_string(rejected_) + " uniform draws");
    }
  }
  long rejected() const { return rejected_; }

 private:
  const InputMapping& mapping_;
  const model::RobotModel& model_;
  std::unique_ptr<model::ModelData> data_;
  uint64_t seed_, next_{0};
  long rejected_{0}, max_rejections_;
  Eigen::VectorXd q0_, qdot0_;
};

// A uniform sample the bound cannot count as a success: it did not complete
// or left a joint range, without a violation before that.
inline bool Inconclusive(const Evaluation& e) {
  return !e.violates() && (!e.completed || e.classification == Violation::kInvalid);
}

FalsifierResult RandomSearch(const Scenario& scenario, const InputMapping& mapping,
                             const FalsifierOptions& o);
FalsifierResult NloptSearch(const Scenario& scenario, const InputMapping& mapping,
                            const FalsifierOptions& o);

}  // namespace apverify::analysis::internal
