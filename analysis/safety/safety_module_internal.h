#pragma once
/// @file
/// Internal to the safety modules: constructors of the concrete modules and
/// small shared helpers. Not part of the public API.

#include <memory>

#include "analysis/safety/safety_module.h"

namespace apverify::analysis::internal {

/// True if the pair refers to actual bodies (P_c non-empty).
inline bool HasPair(const model::PairProximity& pair) {
  return pair.body_i >= 0 && pair.body_j >= 0;
}

/// Sets diag->d_star (+inf without a pair), body_i and body_j from
/// prox.closest.
void FillClosest(const model::Proximity& prox, SafetyDiagnostics* diag);

std::unique_ptr<SafetyModule> MakeApModule(const ApParams& params,
                                           int num_dofs);
std::unique_ptr<SafetyModule> MakeApPlusModule(const ApPlusParams& params,
                                               int num_dofs);
std::unique_ptr<SafetyModule> MakeApPlusSwitchModule(
    const ApPlusParams& params, int num_dofs);

}  // namespace apverify::analysis::internal
