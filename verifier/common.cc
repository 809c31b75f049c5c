#include "verifier/common.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include <unistd.h>

#include "model/yaml_reader.h"

namespace apverify::verifier {

model::RobotSource SourceOf(const RobotFlags& flags) {
  model::RobotSource s;
  s.path = flags.robot.empty() ? model::BuiltinRobotPath() : flags.robot;
  s.srdf = flags.srdf;
  s.group_state = flags.group_state;
  for (const std::string& f : flags.freeze) {
    const size_t eq = f.find('=');
    double v = 0;
    if (eq == std::string::npos || eq == 0 || !model::ParseNumber(f.substr(eq + 1), &v) ||
        !std::isfinite(v))
      throw UsageError("--freeze = " + f + "; must be JOINT=VALUE with a finite number VALUE");
    s.frozen_joints[f.substr(0, eq)] = v;
  }
  return s;
}

std::unique_ptr<model::RobotModel> LoadModel(const RobotFlags& flags) {
  return std::make_unique<model::RobotModel>(model::LoadRobot(SourceOf(flags)));
}

void ApplySearchFlags(const SearchFlags& f, analysis::FalsifierOptions* o) {
  std::string errors;
  const auto error = [&](const std::string& flag, const std::string& value,
                         const std::string& rule) {
    errors += std::string(errors.empty() ? "" : "\nerror: ") + flag + " = " + value + "; " + rule;
  };
  if (!analysis::ParseOptimizer(f.optimizer, &o->optimizer))
    error("--optimizer", f.optimizer, "must be one of " + analysis::OptimizerNames());
  if (!analysis::ParseInterpolation(f.interpolation, &o->space.interpolation))
    error("--interpolation", f.interpolation, "must be constant, linear or pchip");
  if (!analysis::ParsePlantChoice(f.plant, &o->plant))
    error("--plant", f.plant, "must be scenario or fast");
  for (const analysis::OptionViolation& v : o->Validate()) {
    std::string flag = "--" + v.field;
    for (char& ch : flag)
      if (ch == '_') ch = '-';
    error(flag, v.value, v.rule);
  }
  if (!errors.empty()) throw UsageError(errors);
}

void Log(const std::string& line) {
  std::fprintf(stderr, "%s\n", line.c_str());
  std::fflush(stderr);
}

void ProgressLine(const std::string& label, long done, long total, const std::string& extra) {
  static const bool tty = ::isatty(STDERR_FILENO);
  if (!tty) return;
  std::fprintf(stderr, "\r%s %ld/%ld %s\033[K", label.c_str(), done, total, extra.c_str());
  if (done >= total) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

SearchProgress::SearchProgress(std::string label, long total, std::string context,
                               long every_sims, double every_s, bool line_at_end)
    : label_(std::move(label)),
      context_(std::move(context)),
      total_(total),
      every_sims_(every_sims),
      every_s_(every_s),
      line_at_end_(line_at_end),
      tty_(::isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()) {}

void SearchProgress::Update(long done, double best_rho) {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double left = done > 0 ? elapsed * static_cast<double>(total_ - done) / done : NAN;
  char extra[256];
  std::snprintf(extra, sizeof extra, " simulations%s%s, best rho = %.4f, %.0f s, at most %.0f s left",
                context_.empty() ? "" : " of ", context_.c_str(), best_rho, elapsed, left);
  if (tty_) {
    ProgressLine(label_, done, total_, extra);
  } else if (done - last_done_ >= every_sims_ || elapsed - last_elapsed_ >= every_s_ ||
             (line_at_end_ && done >= total_)) {
    std::fprintf(stderr, "%s %ld/%ld%s\n", label_.c_str(), done, total_, extra);
    std::fflush(stderr);
    last_done_ = done;
    last_elapsed_ = elapsed;
  }
}

}  // namespace apverify::verifier
