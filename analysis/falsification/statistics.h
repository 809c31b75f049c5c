#pragma once
/// @file
/// The falsification's statistics: seeds derived from a run's identity, and
/// the Clopper-Pearson bound on a violation probability.

#include <cstdint>
#include <string>
#include <vector>

namespace apverify::analysis {

/// SplitMix64's output function of `x` (the state after one increment).
uint64_t SplitMix64(uint64_t x);
/// The seed of sample or restart `index` of a run with master seed `master`:
/// SplitMix64(SplitMix64(master) ^ index). Hashing the master first keeps
/// neighbouring masters from sharing samples (with master ^ index, master 5's
/// sample 1 would be master 4's sample 0).
uint64_t DeriveSeed(uint64_t master, uint64_t index);

/// The one-sided Clopper-Pearson upper confidence bound of a binomial
/// probability after k successes in n trials, at confidence 1 - alpha: the
/// p with P[Bin(n, p) <= k] = alpha (1 for k >= n). For k = 0 it is
/// 1 - alpha^(1/n). @throws std::invalid_argument for n < 1, k < 0, alpha
/// outside (0, 1).
double ClopperPearsonUpper(long n, long k, double alpha = 0.05);

/// The median of `v` (NaN if empty).
double Median(std::vector<double> v);

}  // namespace apverify::analysis
