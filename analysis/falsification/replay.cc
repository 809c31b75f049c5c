#include "analysis/falsification/replay.h"

#include <cmath>
#include <memory>

#include "analysis/falsification/input_mapping.h"
#include "model/number_format.h"
#include "analysis/safety/safety_laws.h"
#include "model/yaml_reader.h"

namespace apverify::analysis {
namespace {

// The fields of the method's parameters are equal.
bool SameParams(Method method, const SafetyParams& a, const SafetyParams& b) {
  const auto same = [](const auto& fields, const auto& x, const auto& y) {
    for (const auto& f : fields) {
      if (f.number && !(x.*f.number == y.*f.number)) return false;
      if (f.flag && x.*f.flag != y.*f.flag) return false;
    }
    return true;
  };
  if (method == Method::kAp) return same(ApParamFields(), a.ap, b.ap);
  if (method == Method::kNone) return true;
  return same(ApPlusParamFields(), a.ap_plus, b.ap_plus);
}

// The start x maps to, inside the safe start set by its own numbers (d* >
// d_end, E_A = T + V_A <= E_A,max: eq. 14 and E_A of sec. 2.1), computed
// here apart from the mapping's rule.
bool StartInSafeSet(const Scenario& scenario, const InputMapping& mapping,
                    const Eigen::VectorXd& x, Eigen::VectorXd* q0, Eigen::VectorXd* qdot0,
                    std::string* why) {
  const model::RobotModel& model = *scenario.model;
  auto data = model.MakeData();
  if (mapping.StartState(x, model, data.get(), q0, qdot0, why) != 0) return false;
  if (!mapping.searches_start()) return true;
  const ApPlusParams& p = scenario.params.ap_plus;
  model::Proximity prox = model.MakeProximity();
  model.SetState(*q0, *qdot0, data.get());
  model.CalcProximity(data.get(), 0.0, geometry::Backend::kFast, &prox);
  Eigen::MatrixXd M;
  model.CalcMassMatrix(*data, &M);
  const double d = prox.closest.distance;
  const double E_A = 0.5 * qdot0->dot(M * *qdot0) + ApPlusPotential(d, p.d0, p.alpha);
  if (d > p.d_end && E_A <= p.E_A_max * (1 + 1e-9)) return true;
  *why = "d* = " + std::to_string(d) + " m, E_A = " + std::to_string(E_A) + " J";
  return false;
}

bool Close(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() &&
         (a - b).cwiseAbs().maxCoeff() <= 1e-9 * (1 + b.cwiseAbs().maxCoeff());
}

}  // namespace

ReplayResult Replay(const Counterexample& c, const std::string& file,
                    const ReplayOptions& o) {
  ReplayResult out;
  Scenario& scenario = out.scenario;
  scenario = LoadScenario(c.scenario_path);
  if (!(c.duration > 0))
    throw model::InputError({file + ": key scenario.duration = " + model::FormatNumber(c.duration) +
                             "; must be > 0"});
  if (c.control_rate == 0 && scenario.control_rate != 0)
    throw model::InputError({file + ": key scenario.control_rate = 0 (continuous); the "
                             "scenario's control_rate is " +
                             model::FormatNumber(scenario.control_rate) + " Hz, not continuous"});
  scenario.method = c.method;
  scenario.duration = c.duration;
  scenario.control_rate = c.control_rate;
  scenario.integrator.accuracy = c.integrator_accuracy / 10;  // 10x tighter
  // RK4 has no error control: its step is what tightens.
  if (scenario.integrator.type == IntegratorType::kEigenRk4)
    scenario.integrator.max_step =
        (scenario.integrator.max_step > 0 ? scenario.integrator.max_step : 1e-3) / 10;
  // The run is replayed with the parameters the counterexample was found with
  // (a certification may have set them over the scenario file's).
  if (c.has_params) {
    out.params_match = SameParams(c.method, c.params, scenario.params);
    scenario.params = c.params;
  }

  const model::RobotModel& model = *scenario.model;
  std::unique_ptr<InputMapping> mapping_ptr;
  try {
    mapping_ptr = std::make_unique<InputMapping>(scenario, model, c.space);
  } catch (const std::invalid_argument& e) {
    throw model::InputError({file + ": key search_space: " + e.what()});
  }
  const InputMapping& mapping = *mapping_ptr;
  if (c.x.size() != mapping.dim())
    throw model::InputError({file + ": key x has " + std::to_string(c.x.size()) +
                             " entries; the rule is control_points * coordinates" +
                             (mapping.searches_start() ? " + 2 * dofs + 1 start dims" : "") +
                             " = " + std::to_string(mapping.dim())});
  bool within = mapping.WithinBounds(c.torques, 1e-9) && c.times.size() == mapping.times().size();
  for (size_t k = 0; within && k < c.times.size(); ++k)  // the scenario's reference times
    within = std::abs(c.times[k] - mapping.times()[k]) <= 1e-9 * (1 + std::abs(c.times[k]));
  for (double xi : c.x) within = within && xi >= 0 && xi <= 1;
  const auto points = mapping.ControlPoints(c.x);
  const double scale = mapping.searches_reference() ? 1.0 : model.effort_limits().maxCoeff();
  for (size_t k = 0; within && k < points.size(); ++k)
    within = (points[k] - c.torques[k]).cwiseAbs().maxCoeff() <= 1e-6 * (1 + scale);
  Eigen::VectorXd q0, qdot0;
  out.start_in_safe_set = StartInSafeSet(scenario, mapping, c.x, &q0, &qdot0, &out.start_problem);
  // A searched start must be recorded; a fixed one, if recorded, must match.
  out.start_matches = !mapping.searches_start();
  if (c.q0.size() > 0) out.start_matches = Close(c.q0, q0) && Close(c.qdot0, qdot0);
  out.inputs_within_bounds = within && out.start_in_safe_set && out.start_matches;

  if (out.start_in_safe_set) out.evaluation = EvaluateInput(scenario, mapping, c.x, o.max_wall_s);
  const Robustness& b = out.evaluation.robustness;
  if (b.q_at_min_distance.size() == model.num_dofs()) {
    auto data = model.MakeData();
    model::Proximity prox = model.MakeProximity();
    model.SetState(b.q_at_min_distance, Eigen::VectorXd::Zero(model.num_dofs()), data.get());
    model.CalcProximity(data.get(), scenario.params.ap_plus.d0, geometry::Backend::kExact, &prox);
    out.exact_min_distance = prox.closest.distance;
  }
  const bool sign_agrees = (b.rho <= 0) == (c.expected_rho <= 0);
  const bool close = std::abs(b.rho - c.expected_rho) <= o.tolerance;
  out.within_joint_ranges = out.evaluation.completed && !out.evaluation.left_joint_range;
  out.reproduced = out.inputs_within_bounds && out.within_joint_ranges && sign_agrees && close;
  return out;
}

}  // namespace apverify::analysis
