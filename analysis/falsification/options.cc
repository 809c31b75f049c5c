#include "analysis/falsification/options.h"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "model/number_format.h"

namespace apverify::analysis {
namespace {

constexpr std::pair<Optimizer, const char*> kOptimizerNames[] = {
    {Optimizer::kCrs2, "crs2"},         {Optimizer::kIsres, "isres"},
    {Optimizer::kDirectL, "direct-l"},  {Optimizer::kMlsl, "mlsl"},
    {Optimizer::kBobyqa, "bobyqa"},     {Optimizer::kSbplx, "sbplx"},
    {Optimizer::kNelderMead, "neldermead"}, {Optimizer::kRandom, "random"},
};

}  // namespace

const char* ToString(Optimizer optimizer) {
  for (const auto& [o, name] : kOptimizerNames)
    if (o == optimizer) return name;
  return "?";
}

bool ParseOptimizer(const std::string& name, Optimizer* optimizer) {
  for (const auto& [o, n] : kOptimizerNames)
    if (name == n) {
      *optimizer = o;
      return true;
    }
  return false;
}

const std::vector<Optimizer>& AllOptimizers() {
  static const std::vector<Optimizer> all = [] {
    std::vector<Optimizer> v;
    for (const auto& [o, name] : kOptimizerNames) v.push_back(o);
    return v;
  }();
  return all;
}

std::string OptimizerNames() {
  std::string all;
  for (const auto& [o, name] : kOptimizerNames) all += std::string(all.empty() ? "" : ", ") + name;
  return all;
}

const char* ToString(PlantChoice plant) {
  return plant == PlantChoice::kFast ? "fast" : "scenario";
}

bool ParsePlantChoice(const std::string& name, PlantChoice* plant) {
  if (name == "scenario") *plant = PlantChoice::kScenario;
  else if (name == "fast") *plant = PlantChoice::kFast;
  else return false;
  return true;
}

const char* ToString(Preset preset) {
  return preset == Preset::kRandom ? "random" : "benchmark";
}

bool ParsePreset(const std::string& name, Preset* preset) {
  if (name == "benchmark") *preset = Preset::kBenchmark;
  else if (name == "random") *preset = Preset::kRandom;
  else return false;
  return true;
}

void ApplyPreset(Preset preset, FalsifierOptions* o) {
  const FalsifierOptions plain;
  o->preset = ToString(preset);
  o->space.control_points = 3;
  o->space.interpolation = Interpolation::kLinear;
  o->space.effort_fraction = 0.5;
  const bool nlopt = preset == Preset::kBenchmark;
  o->optimizer = nlopt ? Optimizer::kNelderMead : Optimizer::kRandom;
  o->init_samples = nlopt ? 1 : plain.init_samples;
  o->restart_after = nlopt ? 10 : plain.restart_after;
  o->initial_step = nlopt ? 1.0 : plain.initial_step;
  o->box_margin = nlopt ? 0.5 : plain.box_margin;
  o->coarse_restarts = nlopt ? 2 : plain.coarse_restarts;
  o->saturation_weight = nlopt ? 0.05 : plain.saturation_weight;
}

FalsifierOptions PresetOptions(Preset preset) {
  FalsifierOptions o;
  ApplyPreset(preset, &o);
  return o;
}

std::vector<OptionViolation> FalsifierOptions::Validate() const {
  std::vector<OptionViolation> v;
  const auto rule = [&](const char* field, double value, bool ok, const char* text) {
    if (!ok) v.push_back({field, model::FormatNumber(value), text});
  };
  const auto in_unit = [](double x) { return x >= 0 && x <= 1; };
  rule("budget", static_cast<double>(budget), budget >= 1, "must be >= 1");
  rule("threads", threads, threads >= 1 && threads <= 256, "must be >= 1 and <= 256");
  rule("control_points", space.control_points,
       space.control_points >= 1 && space.control_points <= 10000, "must be >= 1 and <= 10000");
  rule("effort_fraction", space.effort_fraction,
       space.effort_fraction > 0 && space.effort_fraction <= 1, "must be > 0 and <= 1");
  rule("start_speed", space.start_speed, space.start_speed > 0 && space.start_speed <= 1,
       "must be > 0 and <= 1");
  rule("reference_radius", space.reference_radius,
       space.reference_radius > 0 && std::isfinite(space.reference_radius), "must be > 0");
  rule("max_wall_s", max_wall_s, max_wall_s >= 0 && std::isfinite(max_wall_s), "must be >= 0");
  rule("refine_steps", refine_steps, refine_steps >= 0, "must be >= 0");
  rule("init_samples", static_cast<double>(init_samples), init_samples >= 0, "must be >= 0");
  rule("restart_after", static_cast<double>(restart_after), restart_after >= 0, "must be >= 0");
  rule("initial_step", initial_step, in_unit(initial_step), "must be in [0, 1]");
  rule("box_margin", box_margin, in_unit(box_margin), "must be in [0, 1]");
  rule("coarse_restarts", static_cast<double>(coarse_restarts), coarse_restarts >= 0,
       "must be >= 0");
  rule("saturation_weight", saturation_weight,
       saturation_weight >= 0 && std::isfinite(saturation_weight), "must be >= 0");
  rule("duration", duration, duration >= 0 && duration <= kMaxDurationS,
       "must be >= 0 (0 keeps the scenario's) and at most 3600 s");
  return v;
}

Scenario SearchScenario(const Scenario& scenario, const FalsifierOptions& options) {
  Scenario s = scenario;
  if (options.duration > 0) s.duration = options.duration;
  if (options.plant == PlantChoice::kFast) {
    if (s.control_rate == 0)
      throw std::invalid_argument(scenario.source +
                                  ": plant fast needs sampled control; the scenario's "
                                  "control_rate is continuous (0)");
    s.integrator.type = IntegratorType::kEigenRkMerson;
  }
  return s;
}

}  // namespace apverify::analysis
