#include "verifier/common.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include <unistd.h>

namespace apverify::verifier {

std::unique_ptr<model::RobotModel> LoadModel(const std::string& path) {
  return std::make_unique<model::RobotModel>(
      model::LoadRobotDescription(path.empty() ? model::BuiltinRobotPath() : path));
}

analysis::FalsifierOptions MakeFalsifierOptions(const SearchCliOptions& o) {
  auto rule = [](const std::string& flag, const std::string& value, const std::string& must) {
    throw UsageError(flag + " = " + value + "; must be " + must);
  };
  const auto& names = analysis::FalsifierOptimizers();
  if (std::find(names.begin(), names.end(), o.optimizer) == names.end())
    rule("--optimizer", o.optimizer,
         "crs2, isres, direct-l, mlsl, bobyqa, sbplx, neldermead or random");
  if (o.budget < 1) rule("--budget", std::to_string(o.budget), ">= 1");
  if (o.threads < 1) rule("--threads", std::to_string(o.threads), ">= 1");
  if (o.control_points < 1) rule("--control-points", std::to_string(o.control_points), ">= 1");
  if (!(o.effort_fraction > 0 && o.effort_fraction <= 1))
    rule("--effort-fraction", std::to_string(o.effort_fraction), "> 0 and <= 1");
  if (o.init_samples < 0) rule("--init-samples", std::to_string(o.init_samples), ">= 0");
  if (o.restart_after < 0) rule("--restart-after", std::to_string(o.restart_after), ">= 0");
  if (!(o.initial_step >= 0 && o.initial_step <= 1))
    rule("--initial-step", std::to_string(o.initial_step), "in [0, 1]");
  if (!(o.box_margin >= 0 && o.box_margin <= 1))
    rule("--box-margin", std::to_string(o.box_margin), "in [0, 1]");
  if (!(o.saturation_weight >= 0 && std::isfinite(o.saturation_weight)))
    rule("--saturation-weight", std::to_string(o.saturation_weight), "a number >= 0");
  if (o.coarse_restarts < 0) rule("--coarse-restarts", std::to_string(o.coarse_restarts), ">= 0");
  if (!(o.start_speed > 0 && o.start_speed <= 1))
    rule("--start-speed", std::to_string(o.start_speed), "> 0 and <= 1");
  if (!(o.reference_radius > 0 && std::isfinite(o.reference_radius)))
    rule("--reference-radius", std::to_string(o.reference_radius), "a number > 0");
  if (o.plant != "scenario" && o.plant != "fast") rule("--plant", o.plant, "scenario or fast");
  if (!(o.max_wall_s >= 0)) rule("--max-wall", std::to_string(o.max_wall_s), ">= 0");
  analysis::FalsifierOptions fo;
  fo.optimizer = o.optimizer;
  fo.budget = o.budget;
  fo.seed = o.seed;
  fo.threads = o.threads;
  fo.space.control_points = o.control_points;
  if (!analysis::ParseInterpolation(o.interpolation, &fo.space.interpolation))
    rule("--interpolation", o.interpolation, "constant, linear or pchip");
  fo.space.effort_fraction = o.effort_fraction;
  fo.space.search_start = o.search_start;
  fo.space.start_speed = o.start_speed;
  fo.space.search_reference = o.search_reference;
  fo.space.reference_radius = o.reference_radius;
  fo.max_wall_s = o.max_wall_s;
  fo.keep_going = o.keep_going;
  fo.init_samples = o.init_samples;
  fo.restart_after = o.restart_after;
  fo.initial_step = o.initial_step;
  fo.box_margin = o.box_margin;
  fo.coarse_restarts = o.coarse_restarts;
  fo.saturation_weight = o.saturation_weight;
  return fo;
}

void ApplySearchOverrides(const SearchCliOptions& o, analysis::Scenario* scenario) {
  if (o.duration > 0) scenario->duration = o.duration;
  if (o.plant == "fast") {
    if (scenario->control_rate == 0)
      throw UsageError(scenario->source + ": --plant fast needs sampled control; the "
                       "scenario's control_rate is continuous (0)");
    scenario->integrator.type = analysis::IntegratorType::kEigenRkMerson;
  }
}

void CheckSearchSpace(const analysis::Scenario& scenario, const analysis::SearchSpace& space) {
  try {
    const analysis::InputMapping mapping(scenario, *scenario.model, space);
  } catch (const std::invalid_argument& e) {
    throw UsageError(scenario.source + ": " + e.what());
  }
}

analysis::FalsifierResult FalsifyOrUsageError(const analysis::Scenario& scenario,
                                              const analysis::FalsifierOptions& options) {
  try {
    return analysis::Falsify(scenario, options);
  } catch (const std::invalid_argument& e) {
    throw UsageError(scenario.source + ": " + e.what());
  }
}

nlohmann::json SearchOptionsToJson(const SearchCliOptions& o) {
  return {{"optimizer", o.optimizer},
          {"budget", o.budget},
          {"seed", o.seed},
          {"threads", o.threads},
          {"control_points", o.control_points},
          {"interpolation", o.interpolation},
          {"effort_fraction", o.effort_fraction},
          {"duration_override", o.duration},
          {"max_wall_s", o.max_wall_s},
          {"keep_going", o.keep_going},
          {"init_samples", o.init_samples},
          {"restart_after", o.restart_after},
          {"initial_step", o.initial_step},
          {"box_margin", o.box_margin},
          {"coarse_restarts", o.coarse_restarts},
          {"saturation_weight", o.saturation_weight},
          {"search_start", o.search_start},
          {"start_speed", o.start_speed},
          {"search_reference", o.search_reference},
          {"reference_radius", o.reference_radius},
          {"plant", o.plant}};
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
