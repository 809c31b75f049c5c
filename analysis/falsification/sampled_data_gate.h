#pragma once
/// @file
/// The sampled-data precondition where runs are classified (falsify,
/// campaign, replay, certify alike): a scenario carries its model's maxima
/// at its V_c_hat (the verified enclosure, analysis/bounds), and a violation
/// at a rate where the bound fails is class `precondition`
/// (robustness.h: Classify).

#include <string>

#include "analysis/bounds/enclosure_cache.h"
#include "analysis/simulation/scenario.h"

namespace apverify::analysis {

/// Attaches the maxima of the scenario's model at its parameters' V_c_hat
/// (EncloseModelCached with `options`, from `cache_dir`; the enclosure's
/// samples where it bounds nothing within its budget). Nothing for a method
/// without an energy law.
void AttachSampledData(Scenario* scenario, const bounds::EnclosureOptions& options = {},
                       const std::string& cache_dir = bounds::DefaultCacheDir());

/// Whether the sampled-data precondition holds at the scenario's control
/// rate: true without attached maxima, under continuous control or without
/// an energy law; *why (optional) the bound's sentence where it fails.
bool SampledDataHolds(const Scenario& scenario, std::string* why = nullptr);

}  // namespace apverify::analysis
