#pragma once
/// @file
/// What `apverify model show | pairs` and `apverify distance` print: a
/// robot's summary, its collision pairs (with a survey's ranges), and d* at
/// a configuration; each as text and as JSON.

#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "geometry/collision_world.h"
#include "model/pair_survey.h"
#include "model/robot_model.h"

namespace apverify::reports {

nlohmann::json ModelJson(const model::RobotModel& model);
std::string ModelText(const model::RobotModel& model);

/// The pairs of `model` with the survey's ranges (survey.samples 0: the
/// list only); "always in contact" and "never within d0" flag candidates for
/// disable_collisions.
nlohmann::json PairsJson(const model::RobotModel& model, const model::PairSurvey& survey,
                         uint64_t seed, double d0);
std::string PairsText(const model::RobotModel& model, const model::PairSurvey& survey,
                      uint64_t seed, double d0);

/// A distance query at q (every pair within d0 listed).
nlohmann::json DistanceJson(const model::RobotModel& model, const Eigen::VectorXd& q,
                            const geometry::QueryResult& r, bool exact, double d0);
std::string DistanceText(const model::RobotModel& model, const geometry::QueryResult& r,
                         bool exact, double d0);

}  // namespace apverify::reports
