#pragma once
#include <memory>
#include <stdexcept>
#include <string>

#include "model/robot_model.h"

namespace apverify::verifier {

/// A bad command-line value; main prints it and exits 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Loads a description (the built-in M545 when `path` is empty) and builds
/// its model. @throws model::InputError listing every problem of the file.
std::unique_ptr<model::RobotModel> LoadModel(const std::string& path);

/// Rewrites one progress line on stderr when it is a terminal ("label 3/10").
void ProgressLine(const std::string& label, long done, long total, const std::string& extra = "");

}  // namespace apverify::verifier
