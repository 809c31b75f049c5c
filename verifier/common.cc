#include "verifier/common.h"

#include <cstdio>

#include <unistd.h>

namespace apverify::verifier {

std::unique_ptr<model::RobotModel> LoadModel(const std::string& path) {
  return std::make_unique<model::RobotModel>(
      model::LoadRobotDescription(path.empty() ? model::BuiltinRobotPath() : path));
}

void ProgressLine(const std::string& label, long done, long total, const std::string& extra) {
  static const bool tty = ::isatty(STDERR_FILENO);
  if (!tty) return;
  std::fprintf(stderr, "\r%s %ld/%ld %s\033[K", label.c_str(), done, total, extra.c_str());
  if (done >= total) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

}  // namespace apverify::verifier
