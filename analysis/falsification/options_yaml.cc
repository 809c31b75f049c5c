#include "analysis/falsification/options_yaml.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace apverify::analysis {
namespace {

using model::Dot;
using model::YamlReader;

bool Contains(const std::vector<std::string>& v, const std::string& x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

// A whole number >= 0 that fits a long (the reader's Integer stops at 2e9).
long Count(YamlReader& r, const YAML::Node& n, const std::string& k, const char* name,
           long fallback) {
  const double v = r.Number(n, k, name, static_cast<double>(fallback));
  if (!std::isfinite(v)) return fallback;
  if (v != std::floor(v) || std::abs(v) > 9e15) {
    r.Error(n[name], Dot(k, name), "must be a whole number");
    return fallback;
  }
  return static_cast<long>(v);
}

}  // namespace

const std::vector<std::string>& FalsifierOptionKeys() {
  static const std::vector<std::string> keys{
      "optimizer",       "budget",         "seed",           "threads",
      "max_wall_s",      "refine_steps",   "keep_going",     "init_samples",
      "restart_after",   "initial_step",   "box_margin",     "coarse_restarts",
      "saturation_weight", "plant",        "duration",       "control_points",
      "interpolation",   "effort_fraction", "center_on_gravity", "search_reference",
      "reference_radius", "search_start",  "start_speed"};
  return keys;
}

bool ReadFalsifierOptions(YamlReader& r, const YAML::Node& n, const std::string& k,
                          const std::vector<std::string>& other_keys,
                          const std::vector<std::string>& excluded, FalsifierOptions* o) {
  const size_t start = r.errors().size();
  std::vector<std::string> allowed = other_keys;
  for (const std::string& key : FalsifierOptionKeys())
    if (!Contains(excluded, key)) allowed.push_back(key);
  if (!r.CheckMap(n, k, allowed)) return false;
  const auto has = [&](const char* key) { return n[key].IsDefined() && !Contains(excluded, key); };
  SearchSpace& sp = o->space;
  if (has("optimizer")) {
    const std::string name = r.String(n, k, "optimizer");
    if (!name.empty() && !ParseOptimizer(name, &o->optimizer))
      r.Error(n["optimizer"], Dot(k, "optimizer"), "must be one of " + OptimizerNames());
  }
  if (has("plant")) {
    const std::string name = r.String(n, k, "plant");
    if (!name.empty() && !ParsePlantChoice(name, &o->plant))
      r.Error(n["plant"], Dot(k, "plant"), "must be scenario or fast");
  }
  if (has("interpolation")) {
    const std::string name = r.String(n, k, "interpolation");
    if (!name.empty() && !ParseInterpolation(name, &sp.interpolation))
      r.Error(n["interpolation"], Dot(k, "interpolation"), "must be constant, linear or pchip");
  }
  if (has("seed")) {
    const double v = r.Number(n, k, "seed", 0.0);
    if (std::isfinite(v) && (v < 0 || v != std::floor(v) || v > 9e15))
      r.Error(n["seed"], Dot(k, "seed"), "must be a whole number >= 0");
    else if (std::isfinite(v))
      o->seed = static_cast<uint64_t>(v);
  }
  const auto count = [&](const char* key, long* field) {
    if (has(key)) *field = Count(r, n, k, key, *field);
  };
  const auto integer = [&](const char* key, int* field) {
    if (has(key)) *field = r.Integer(n, k, key, *field);
  };
  const auto number = [&](const char* key, double* field) {
    if (has(key)) *field = r.Number(n, k, key, *field);
  };
  const auto flag = [&](const char* key, bool* field) {
    if (has(key)) *field = r.Bool(n, k, key, *field);
  };
  count("budget", &o->budget);
  integer("threads", &o->threads);
  number("max_wall_s", &o->max_wall_s);
  integer("refine_steps", &o->refine_steps);
  flag("keep_going", &o->keep_going);
  count("init_samples", &o->init_samples);
  count("restart_after", &o->restart_after);
  number("initial_step", &o->initial_step);
  number("box_margin", &o->box_margin);
  count("coarse_restarts", &o->coarse_restarts);
  number("saturation_weight", &o->saturation_weight);
  number("duration", &o->duration);
  integer("control_points", &sp.control_points);
  number("effort_fraction", &sp.effort_fraction);
  flag("center_on_gravity", &sp.center_on_gravity);
  flag("search_reference", &sp.search_reference);
  number("reference_radius", &sp.reference_radius);
  flag("search_start", &sp.search_start);
  number("start_speed", &sp.start_speed);
  // Values already reported (not numbers, not finite) would be reported twice.
  if (r.errors().size() != start) return false;
  for (const OptionViolation& v : o->Validate()) {
    const YAML::Node at = n[v.field];
    if (at.IsDefined())
      r.Error(at, Dot(k, v.field), v.rule);
    else
      r.ErrorAt(n.Mark(), Dot(k, v.field), v.value + " (default)", v.rule);
  }
  return r.errors().size() == start;
}

}  // namespace apverify::analysis
