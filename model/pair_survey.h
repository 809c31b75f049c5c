#pragma once
/// @file
/// The collision pairs P_c of a model surveyed over random configurations:
/// pairs always in contact (adjacent parts that touch by design) and pairs
/// never within the potential's range are candidates for disable_collisions.

#include <cstdint>
#include <functional>
#include <vector>

#include "model/robot_model.h"

namespace apverify::model {

struct PairSurvey {
  int samples{0};
  /// Per collision pair (the model's order): the smallest and largest d_ij
  /// seen [m].
  std::vector<double> min_distance, max_distance;
};

/// Draws `samples` configurations uniformly within the joint limits (seeded
/// by `seed`) and records each pair's distance range (fast tier).
/// `on_sample` (may be empty) is called after each configuration.
PairSurvey SurveyPairs(const RobotModel& model, int samples, uint64_t seed,
                       const std::function<void(int done)>& on_sample = {});

}  // namespace apverify::model
