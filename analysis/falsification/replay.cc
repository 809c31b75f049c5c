#include "analysis/falsification/replay.h"
#include "analysis/falsification/sampled_data_gate.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "analysis/falsification/input_mapping.h"
#include "analysis/falsification/search_internal.h"
#include "analysis/simulation/scenario_yaml.h"
#include "model/number_format.h"
#include "model/yaml_reader.h"

namespace apverify::analysis {
namespace {

using model::FormatNumber;

bool Close(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() &&
         (a - b).cwiseAbs().maxCoeff() <= 1e-9 * (1 + b.cwiseAbs().maxCoeff());
}

// The scenario's own plant at 10x finer discretisation: accuracy and
// max_step both 10x smaller (max_step governs a sampled run's steps).
Scenario Finer(const Scenario& s) {
  Scenario f = s;
  f.integrator.accuracy = s.integrator.accuracy / 10;
  f.integrator.max_step = (s.integrator.max_step > 0 ? s.integrator.max_step : 1e-3) / 10;
  return f;
}

// The other plant: the fast plant for a Simbody scenario under sampled
// control, Simbody's RK-Merson for a fast-plant one; continuous control has
// no fast plant, so Simbody's RK3 (another scheme) stands in.
Scenario OtherPlant(const Scenario& s) {
  Scenario o = s;
  if (IsFastPlant(s.integrator.type)) o.integrator.type = IntegratorType::kRkMerson;
  else if (s.control_rate > 0) o.integrator.type = IntegratorType::kEigenRkMerson;
  else o.integrator.type = s.integrator.type == IntegratorType::kRk3 ? IntegratorType::kRkMerson
                                                                     : IntegratorType::kRk3;
  return o;
}

double Steps(const Scenario& s) {
  const double h = s.integrator.max_step > 0 ? s.integrator.max_step : 1e-3;
  return std::max(1.0, s.duration / h);
}

// Compares the recorded inputs with the files as they are now.
std::vector<std::string> StaleFields(const Counterexample& c, const Scenario& s,
                                     const ReplayOptions& o, bool* params_match) {
  std::vector<std::string> st;
  const auto add = [&st](const std::string& field, const std::string& was,
                         const std::string& now) {
    st.push_back(field + ": recorded " + was + ", now " + now);
  };
  const InputHashes now = HashInputs(s);
  // The file reader refuses a missing hash; a record built in memory without
  // one cannot be checked against its inputs either.
  for (const auto& [field, hash] : {std::pair<const char*, const std::string&>{"scenario_hash", c.scenario_hash},
                                    {"robot_hash", c.robot_hash},
                                    {"params_hash", c.params_hash}})
    if (hash.empty()) st.push_back(std::string("inputs.") + field + ": not recorded");
  if (!c.scenario_hash.empty() && c.scenario_hash != now.scenario)
    add("inputs.scenario_hash (the scenario file " + c.scenario_path + ")", c.scenario_hash,
        now.scenario);
  if (!c.robot_hash.empty() && c.robot_hash != now.robot)
    add("inputs.robot_hash (the robot description or its meshes)", c.robot_hash, now.robot);
  if (c.method != s.method) add("scenario.method", ToString(c.method), ToString(s.method));
  *params_match = !c.has_params || SameParams(s.method, c.params, s.params);
  if (!*params_match) add("scenario.params", "other values", "the scenario's");
  if (!c.params_hash.empty() && c.params_hash != ParamsHash(s.method, s.params))
    add("inputs.params_hash (the method's parameters)", c.params_hash,
        ParamsHash(s.method, s.params));
  if (c.duration != s.duration)
    add("scenario.duration", FormatNumber(c.duration), FormatNumber(s.duration));
  if (c.control_rate != s.control_rate)
    add("scenario.control_rate", FormatNumber(c.control_rate), FormatNumber(s.control_rate));
  if (c.integrator_accuracy != s.integrator.accuracy)
    add("scenario.integrator_accuracy", FormatNumber(c.integrator_accuracy),
        FormatNumber(s.integrator.accuracy));
  if (!o.current_version.empty() && c.version != o.current_version)
    add("version", "'" + c.version + "'", "'" + o.current_version + "'");
  return st;
}

// Agreement of one re-simulation with the record; a reason per field.
void Agree(const std::string& run, const Evaluation& e, const Counterexample& c, double tol_rho,
           double tol_t, std::vector<std::string>* why) {
  const Robustness& b = e.robustness;
  if (!e.completed) why->push_back(run + ": did not complete (" + e.failure + ")");
  if (e.left_joint_range) why->push_back(run + ": left a joint range");
  if (e.classification != c.classification)
    why->push_back(run + ": expected.classification: recorded " +
                   std::string(ToString(c.classification)) + ", replayed " +
                   ToString(e.classification));
  if (b.broken != c.broken)
    why->push_back(run + ": expected.broken_margin: recorded " + std::string(ToString(c.broken)) +
                   ", replayed " + ToString(b.broken));
  if (!((b.rho <= 0) == (c.expected_rho <= 0)) || !(std::abs(b.rho - c.expected_rho) <= tol_rho))
    why->push_back(run + ": expected.robustness: recorded " + FormatNumber(c.expected_rho) +
                   ", replayed " + FormatNumber(b.rho) + " (tolerance " + FormatNumber(tol_rho) +
                   ")");
  if (std::isfinite(c.energy_margin) &&
      !(std::abs(b.energy_margin - c.energy_margin) <= tol_rho))
    why->push_back(run + ": expected.energy_margin: recorded " + FormatNumber(c.energy_margin) +
                   ", replayed " + FormatNumber(b.energy_margin));
  if (std::isfinite(c.distance_margin) &&
      !(std::abs(b.distance_margin - c.distance_margin) <= tol_rho))
    why->push_back(run + ": expected.distance_margin: recorded " +
                   FormatNumber(c.distance_margin) + ", replayed " +
                   FormatNumber(b.distance_margin));
  if (std::isfinite(c.violation_time) || std::isfinite(b.violation_time))
    if (!(std::abs(b.violation_time - c.violation_time) <= tol_t))
      why->push_back(run + ": expected.violation_time: recorded " +
                     FormatNumber(c.violation_time) + " s, replayed " +
                     FormatNumber(b.violation_time) + " s (tolerance " + FormatNumber(tol_t) +
                     " s)");
}

}  // namespace

const char* ToString(ReplayStatus s) {
  switch (s) {
    case ReplayStatus::kReproduced: return "reproduced";
    case ReplayStatus::kStale: return "stale";
    case ReplayStatus::kNotReproduced: return "not_reproduced";
  }
  return "not_reproduced";
}

double RhoTolerance(double accuracy, double steps) {
  return std::clamp(accuracy * steps, 1e-4, 1e-2);
}

ReplayResult Replay(const Counterexample& c, const std::string& file, const ReplayOptions& o) {
  Scenario as_is = LoadScenario(c.scenario_path);  // the source of truth
  AttachSampledData(&as_is);  // classified as the search classified it
  return ReplayAgainst(c, as_is, file, o);
}

ReplayResult ReplayAgainst(const Counterexample& c, const Scenario& as_is,
                           const std::string& file, const ReplayOptions& o) {
  ReplayResult out;
  out.stale = StaleFields(c, as_is, o, &out.params_match);
  out.scenario = Finer(as_is);  // its sampled-data maxima (or none) kept
  const Scenario& scenario = out.scenario;
  const model::RobotModel& model = *scenario.model;
  std::unique_ptr<InputMapping> mapping_ptr;
  try {
    mapping_ptr = std::make_unique<InputMapping>(as_is, model, c.space);
  } catch (const std::invalid_argument& e) {
    throw model::InputError({file + ": key search_space: " + e.what()});
  }
  const InputMapping& mapping = *mapping_ptr;
  if (c.x.size() != mapping.dim())
    throw model::InputError({file + ": key x has " + std::to_string(c.x.size()) +
                             " entries; the rule is control_points * coordinates" +
                             (mapping.searches_start() ? " + 2 * dofs + 1 start dims" : "") +
                             " = " + std::to_string(mapping.dim())});
  std::vector<std::string>& why = out.reasons;
  if (!c.digest_matches)
    why.push_back("digest: the file's content does not match its digest (edited after it was "
                  "written)");

  // The searched input: x, within the unit box; the rest recomputed from it.
  bool within = true;
  for (double xi : c.x) within = within && xi >= 0 && xi <= 1;
  if (!within) why.push_back("x: outside the unit box [0, 1]");
  const auto points = mapping.ControlPoints(c.x);
  const double scale = mapping.searches_reference() ? 1.0 : model.effort_limits().maxCoeff();
  bool same_points = c.torques.size() == points.size() && c.times.size() == mapping.times().size();
  for (size_t k = 0; same_points && k < points.size(); ++k)
    same_points = c.torques[k].size() == points[k].size() &&
                  (points[k] - c.torques[k]).cwiseAbs().maxCoeff() <= 1e-6 * (1 + scale) &&
                  std::abs(c.times[k] - mapping.times()[k]) <= 1e-9 * (1 + std::abs(c.times[k]));
  if (!same_points)
    why.push_back("control_points: not the ones x maps to under the scenario's search space");
  within = within && same_points && mapping.WithinBounds(points, 1e-9);
  // The seed: random search's sample number simulation_index is a function
  // of the seed alone.
  if (c.optimizer == Optimizer::kRandom && c.simulation_index >= 0 &&
      c.simulation_index < 1000000) {
    internal::UniformStream stream(mapping, model, c.seed, c.simulation_index + 1);
    Eigen::VectorXd x;
    try {
      for (long k = 0; k <= c.simulation_index; ++k) x = stream.Next();
    } catch (const std::invalid_argument&) {
      x.resize(0);
    }
    if (!Close(x, c.x))
      why.push_back("seed: x is not sample " + std::to_string(c.simulation_index) +
                    " of the random search with seed " + std::to_string(c.seed));
  }
  Eigen::VectorXd q0, qdot0;
  std::string map_why;
  const bool mapped = mapping.StartState(c.x, model, model.MakeData().get(), &q0, &qdot0,
                                         &map_why) == 0;
  out.start_in_safe_set = mapped && StartInSafeSet(as_is, q0, qdot0, &out.start_problem);
  if (!mapped) out.start_problem = map_why;
  out.start_matches = !mapping.searches_start();
  if (c.q0.size() > 0) out.start_matches = Close(c.q0, q0) && Close(c.qdot0, qdot0);
  if (!out.start_matches) why.push_back("start: not the start x maps to");
  out.inputs_within_bounds = within && mapped && out.start_matches;

  out.rho_tolerance = o.tolerance > 0 ? o.tolerance
                                      : RhoTolerance(as_is.integrator.accuracy, Steps(as_is));
  const double period = as_is.control_rate > 0 ? 1 / as_is.control_rate : 0;
  out.time_tolerance = 2 * std::max(period, as_is.integrator.max_step > 0
                                                ? as_is.integrator.max_step
                                                : 1e-3) +
                       out.rho_tolerance * as_is.duration;
  if (!out.stale.empty()) {
    out.status = ReplayStatus::kStale;  // the run the file describes is not the scenario's now
    return out;
  }
  if (!mapped) {
    why.push_back("start: " + map_why);
  } else {
    out.evaluation = EvaluateInput(scenario, mapping, c.x, o.max_wall_s);
    Scenario other = OtherPlant(as_is);
    other.sampled_data = out.scenario.sampled_data;
    out.independent_plant = ToString(other.integrator.type);
    out.independent = EvaluateInput(other, mapping, c.x, o.max_wall_s);
    Agree(std::string("replay on ") + ToString(scenario.integrator.type), out.evaluation, c,
          out.rho_tolerance, out.time_tolerance, &why);
    Agree("independent check on " + out.independent_plant, out.independent, c, out.rho_tolerance,
          out.time_tolerance, &why);
  }
  const Robustness& b = out.evaluation.robustness;
  if (b.q_at_min_distance.size() == model.num_dofs()) {
    auto data = model.MakeData();
    model::Proximity prox = model.MakeProximity();
    model.SetState(b.q_at_min_distance, Eigen::VectorXd::Zero(model.num_dofs()), data.get());
    model.CalcProximity(data.get(), MethodD0(scenario), geometry::Backend::kExact, &prox);
    out.exact_min_distance = prox.closest.distance;
    // Where the distance broke, the exact tier must confirm it.
    if (b.broken == Margin::kDistance && !(out.exact_min_distance <= b.min_distance + 1e-6))
      why.push_back("exact_min_distance: the exact tier's d* " +
                    FormatNumber(out.exact_min_distance) + " m is above the fast tier's " +
                    FormatNumber(b.min_distance) + " m");
  }
  out.within_joint_ranges = out.evaluation.completed && !out.evaluation.left_joint_range &&
                            out.independent.completed && !out.independent.left_joint_range;
  if (!(b.rho <= 0)) why.push_back("robustness: the replay found no violation");
  out.reproduced = why.empty() && out.inputs_within_bounds && out.within_joint_ranges;
  out.status = out.reproduced ? ReplayStatus::kReproduced : ReplayStatus::kNotReproduced;
  return out;
}

}  // namespace apverify::analysis
