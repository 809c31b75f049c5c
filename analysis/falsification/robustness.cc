#include "analysis/falsification/robustness.h"
#include "analysis/falsification/sampled_data_gate.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <utility>

#include "analysis/safety/safety_laws.h"
#include "model/number_format.h"

namespace apverify::analysis {
double MethodD0(const Scenario& s) {
  return s.method == Method::kAp ? s.params.ap.d0 : s.params.ap_plus.d0;
}

namespace {

constexpr std::pair<Violation, const char*> kViolationNames[] = {
    {Violation::kNone, "none"},           {Violation::kGuarantee, "guarantee"},
    {Violation::kAssumption, "assumption"}, {Violation::kPrecondition, "precondition"},
    {Violation::kBaseline, "baseline"},   {Violation::kNumerical, "numerical"},
    {Violation::kInvalid, "invalid"},
};

constexpr std::pair<Margin, const char*> kMarginNames[] = {
    {Margin::kNone, "none"}, {Margin::kEnergy, "energy"}, {Margin::kDistance, "distance"}};

}  // namespace

const char* ToString(Margin m) {
  for (const auto& [v, name] : kMarginNames)
    if (v == m) return name;
  return "none";
}

bool ParseMargin(const std::string& name, Margin* m) {
  for (const auto& [v, n] : kMarginNames)
    if (name == n) return *m = v, true;
  return false;
}

double RefineSegmentAlongTrajectory(TrajectoryResampler* resampler, const TickState& a, double d_a,
                                    const TickState& b, double d_b, bool held, int steps,
                                    Eigen::VectorXd* q_min, double* t_min) {
  double best = d_a;
  int best_i = -2;  // -2: a, -1: b, else the sample
  if (d_b < best) best = d_b, best_i = -1;
  // steps interior samples: n = steps + 1 sub-intervals, the last sample is b.
  if (steps > 0 && resampler->Resample(a, b, held, steps + 1)) {
    for (int i = 0; i < steps; ++i) {
      const double d = resampler->DistanceAt(resampler->q().col(i));
      if (d < best) best = d, best_i = i;
    }
  }
  if (q_min) *q_min = best_i == -2 ? a.q : best_i == -1 ? b.q : Eigen::VectorXd(resampler->q().col(best_i));
  if (t_min) *t_min = best_i == -2 ? a.t : best_i == -1 ? b.t : resampler->time(best_i);
  return best;
}

RefinedDistance::RefinedDistance(const model::RobotModel* model, double d0, int steps, bool held)
    : model_(model),
      resampler_(model ? std::make_unique<TrajectoryResampler>(*model) : nullptr),
      d0_(d0),
      steps_(steps),
      held_(held) {}

RefinedDistance::~RefinedDistance() = default;

void RefinedDistance::Note(double d, const Eigen::VectorXd& q, double t) {
  if (d < min_) {
    min_ = d;
    q_min_ = q;
    t_min_ = t;
  }
}

void RefinedDistance::Observe(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                              const Eigen::VectorXd& f_applied, double d) {
  min_ticks_ = std::min(min_ticks_, d);
  Note(d, q, t);
  cur_.t = t;
  cur_.q = q;
  cur_.qdot = qdot;
  cur_.f_applied = f_applied;
  // A local minimum of the ticks' d* at the previous tick, below d0: both of
  // its intervals are refined along the trajectory.
  if (model_ && steps_ > 0 && seen_ >= 2 && d_prev1_ < d0_ && d_prev1_ <= d_prev2_ &&
      d_prev1_ <= d) {
    ++refinements_;
    double t_ref = 0;
    const double da = RefineSegmentAlongTrajectory(resampler_.get(), prev2_, d_prev2_, prev1_,
                                                   d_prev1_, held_, steps_, &q_ref_, &t_ref);
    Note(da, q_ref_, t_ref);
    const double db = RefineSegmentAlongTrajectory(resampler_.get(), prev1_, d_prev1_, cur_, d,
                                                   held_, steps_, &q_ref_, &t_ref);
    Note(db, q_ref_, t_ref);
  }
  std::swap(prev2_, prev1_);
  std::swap(prev1_, cur_);
  d_prev2_ = d_prev1_;
  d_prev1_ = d;
  ++seen_;
}

const char* ToString(Violation v) {
  for (const auto& [x, name] : kViolationNames)
    if (x == v) return name;
  return "?";
}

bool ParseViolation(const std::string& name, Violation* v) {
  for (const auto& [x, n] : kViolationNames)
    if (name == n) {
      *v = x;
      return true;
    }
  return false;
}

bool PreconditionsHold(const Scenario& s) {
  return HasEnergyLaw(s.method) && !AnyUnsafe(s.params.Warnings(s.method)) &&
         SampledDataHolds(s);
}

Violation Classify(const Robustness& rb, const SimulationResult& result, const Scenario& scenario,
                   bool start_in_safe_set) {
  if (result.left_joint_range || result.module_fault) return Violation::kInvalid;
  if (!(rb.rho <= 0) && rb.non_finite_ticks == 0) return Violation::kNone;
  if (!result.completed || rb.non_finite_ticks > 0) return Violation::kNumerical;
  if (scenario.method != Method::kApPlus && scenario.method != Method::kApPlusSwitch)
    return Violation::kBaseline;
  if (!PreconditionsHold(scenario) || !start_in_safe_set) return Violation::kPrecondition;
  // Saturation counts only at or before the violation: forces that saturate
  // afterwards did not cause it.
  const double t_v = std::isfinite(rb.violation_time) ? rb.violation_time : INFINITY;
  if (result.saturated && result.first_saturation_time <= t_v + 1e-12)
    return Violation::kAssumption;
  // An end stop that acted before the violation: its stored energy is
  // outside E_A (assumption S1 of the bound, docs/sampled_data.md).
  if (result.stop_ticks > 0 && result.first_stop_time <= t_v + 1e-12)
    return Violation::kAssumption;
  return Violation::kGuarantee;
}

bool StartInSafeSet(const Scenario& s, const Eigen::VectorXd& q0, const Eigen::VectorXd& qdot0,
                    std::string* why) {
  if (s.method != Method::kApPlus && s.method != Method::kApPlusSwitch) return true;
  const model::RobotModel& model = *s.model;
  const ApPlusParams& p = s.params.ap_plus;
  auto data = model.MakeData();
  model::Proximity prox = model.MakeProximity();
  model.SetState(q0, qdot0, data.get());
  model.CalcProximity(data.get(), 0.0, geometry::Backend::kFast, &prox);
  Eigen::MatrixXd M;
  model.CalcMassMatrix(*data, &M);
  const double d = prox.closest.distance;
  const double E_A = 0.5 * qdot0.dot(M * qdot0) + ApPlusPotential(d, p.d0, p.alpha);
  if (d > p.d_end && E_A <= p.E_A_max * (1 + 1e-9)) return true;
  if (why)
    *why = "d* = " + model::FormatNumber(d) + " m (d_end " + model::FormatNumber(p.d_end) +
           "), E_A = " + model::FormatNumber(E_A) + " J (E_A,max " +
           model::FormatNumber(p.E_A_max) + ")";
  return false;
}

int Severity(Violation v) {
  switch (v) {
    case Violation::kGuarantee: return 0;
    case Violation::kAssumption: return 1;
    case Violation::kPrecondition: return 2;
    case Violation::kBaseline: return 3;
    case Violation::kNumerical: return 4;
    case Violation::kInvalid:
    case Violation::kNone: return 5;
  }
  return 5;
}

Evaluation EvaluateInput(const Scenario& scenario, const InputMapping& mapping,
                         const Eigen::VectorXd& x, double max_wall_s, int refine_steps) {
  Evaluation ev;
  ev.x = x;
  auto controller = mapping.MakeController(x);
  const double d0 = MethodD0(scenario);
  const model::RobotModel& model = *scenario.model;
  Robustness& rb = ev.robustness;
  if (!mapping.searches_start()) {
    ev.q0 = scenario.q0;
    ev.qdot0 = scenario.qdot0;
    // A fixed start is checked too: outside the safe set the guarantee
    // promises nothing, so a violation is the precondition's.
    ev.start_in_safe_set = StartInSafeSet(scenario, ev.q0, ev.qdot0);
  } else {
    std::unique_ptr<model::ModelData> start_data = model.MakeData();
    std::string why;
    if (mapping.StartState(x, model, start_data.get(), &ev.q0, &ev.qdot0, &why) > 0)
      throw std::invalid_argument("EvaluateInput: the start lies outside the safe start set: " +
                                  why);
  }
  RefinedDistance distance(refine_steps > 0 ? &model : nullptr, d0, refine_steps,
                           scenario.control_rate > 0);
  SimulationOptions options;
  options.record_trace = false;
  options.controller = controller.get();
  options.q0 = &ev.q0;
  options.qdot0 = &ev.qdot0;
  options.max_wall_s = max_wall_s;
  const bool energy_law = HasEnergyLaw(scenario.method);
  const auto note_violation = [&rb](Margin m, double t) {
    if (rb.broken == Margin::kNone) rb.broken = m, rb.violation_time = t;
  };
  const double E_A_max = scenario.params.ap_plus.E_A_max;
  double prev_E = NAN;
  bool prev_above_unsaturated = false;
  options.on_tick = [&](const TraceRow& row) {
    const double vc = row.diag.V_c_hat;
    const double E_A = row.diag.E_A;
    const double d = row.diag.d_star;
    if ((energy_law && !std::isfinite(E_A)) || std::isnan(d) || d == -INFINITY) {
      ++rb.non_finite_ticks;  // never skipped: a numerical failure
      prev_E = NAN;
      return;
    }
    if (energy_law) {
      // From ticks below V_c_hat only: above it the energy-bounded speeds
      // the bounds rest on (S2) no longer hold.
      if (std::isfinite(prev_E) && prev_E < vc) {
        rb.max_period_rise = std::max(rb.max_period_rise, E_A - prev_E);
        if (prev_above_unsaturated)
          rb.max_rise_above_ceiling = std::max(rb.max_rise_above_ceiling, E_A - prev_E);
      }
      prev_E = E_A;
      prev_above_unsaturated = E_A >= E_A_max && row.f == row.f_applied;
    }
    // A tick that breaks both is a collision: the distance is named (with
    // the bounded potential, d* <= 0 puts V_A at V_c_hat, so E_A >= V_c_hat
    // there too).
    if (d <= 0) note_violation(Margin::kDistance, row.t);
    if (std::isfinite(vc) && vc > 0 && std::isfinite(E_A)) {
      rb.energy_margin = std::min(rb.energy_margin, (vc - E_A) / vc);
      rb.max_energy = std::max(rb.max_energy, E_A);
      rb.energy_bound = vc;
      if (E_A >= vc) note_violation(Margin::kEnergy, row.t);
    }
    distance.Observe(row.t, row.q, row.qdot, row.f_applied, d);
  };
  const SimulationResult r = Simulate(scenario, options);
  rb.min_distance = distance.min_distance();
  rb.min_distance_ticks = distance.min_distance_ticks();
  rb.time_of_min = distance.time_of_min();
  rb.q_at_min_distance = distance.q_at_min();
  rb.refinements = distance.refinements();
  if (std::isfinite(rb.min_distance) && d0 > 0) rb.distance_margin = rb.min_distance / d0;
  else if (rb.min_distance <= 0) rb.distance_margin = rb.min_distance / d0;
  if (!std::isfinite(rb.energy_bound)) rb.energy_bound = r.energy_bound;
  rb.rho = std::min(rb.energy_margin, rb.distance_margin);
  // A d* <= 0 the refinement found between ticks, none at a tick.
  if (rb.broken == Margin::kNone && rb.distance_margin <= 0)
    rb.broken = Margin::kDistance, rb.violation_time = rb.time_of_min;
  ev.completed = r.completed;
  ev.saturated = r.saturated;
  ev.max_saturation_ratio = r.max_saturation_ratio;
  ev.failure = r.failure;
  ev.left_joint_range = r.left_joint_range;
  ev.max_range_excursion = r.max_range_excursion;
  ev.first_saturation_time = r.first_saturation_time;
  ev.classification = Classify(rb, r, scenario, ev.start_in_safe_set);
  return ev;
}

}  // namespace apverify::analysis
