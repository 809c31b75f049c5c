#pragma once
// The regression tests of hostile inputs (issue 15): a loader must refuse
// each with model::InputError, quickly, and its message must name the file
// and the key or the limit.
#include <chrono>
#include <string>

#include <gtest/gtest.h>

#include "model/yaml_reader.h"
#include "tests/support/sanitizers.h"

namespace apverify::test {

/// How long a rejection may take [s]: a second, ten under the sanitizers.
/// A hang or a blow-up fails here.
constexpr double kRejectWithinS = 1 * kWallTimeScale;

/// Runs `fn`, which must throw model::InputError within kRejectWithinS;
/// returns the message ("" and a failure otherwise).
template <typename Fn>
std::string InputErrorOf(Fn&& fn) {
  const auto start = std::chrono::steady_clock::now();
  std::string message;
  try {
    fn();
    ADD_FAILURE() << "no InputError thrown";
  } catch (const model::InputError& e) {
    message = e.what();
  }
  const double s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(s, kRejectWithinS) << "the rejection took " << s << " s: " << message;
  return message;
}

}  // namespace apverify::test
