#pragma once
// Internal to apverify_model: the URDF path of LoadRobot (model/robot_source.h
// documents what it does).
#include "model/description.h"
#include "model/robot_source.h"

namespace apverify::model::internal {

/// @throws InputError listing every problem.
RobotDescription ImportUrdf(const RobotSource& source);

}  // namespace apverify::model::internal
