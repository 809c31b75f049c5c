#include "analysis/certification/run_watch.h"

#include <cmath>
#include <cstdio>
#include <utility>

namespace apverify::analysis::internal {

RunWatch::RunWatch(Method method, const SafetyParams& params, const InvariantTolerances& tol,
                   std::string label, double duration, const model::RobotModel& model,
                   Progress progress)
    : monitor(method, params, tol),
      distance(&model, method == Method::kAp ? params.ap.d0 : params.ap_plus.d0),
      bound(model, tol.distance_bound),
      energy_error(model, params.ap_plus, tol.distance_agreement),
      energy_law_(HasEnergyLaw(method)),
      label_(std::move(label)),
      duration_(duration),
      progress_(std::move(progress)) {}

void RunWatch::Observe(const TraceRow& row) {
  // The tolerance of the period ending here, before the bound's Observe
  // (whose kinematics CalcDistanceRates does not touch).
  double rise_tolerance = NAN;
  if (energy_law_) {
    energy_error.Observe(row, bound);
    rise_tolerance = energy_error.PeriodTolerance();
  }
  monitor.Observe(row, rise_tolerance);
  const double d = row.diag.d_star;
  if (std::isfinite(d)) distance.Observe(row.t, row.q, row.qdot, row.f_applied, d);
  bound.Observe(row);
  if (ticks_++ % 10 == 0 && std::isfinite(row.diag.d_star) && std::isfinite(row.diag.E_A)) {
    path_d.push_back(row.diag.d_star);
    path_E.push_back(row.diag.E_A);
  }
  const long tenth = static_cast<long>(row.t * 10);
  if (tenth != last_tenth_) {
    last_tenth_ = tenth;
    if (progress_) progress_(label_, row.t, duration_, row.diag.d_star, row.diag.E_A);
  }
}

RunEvidence MakeRun(const std::string& group, const std::string& name, const Scenario& s,
                    const SimulationResult& r, RunWatch& watch, const model::RobotModel& model,
                    const InvariantTolerances& tol, bool counts) {
  RunEvidence e;
  e.group = group;
  e.name = name;
  e.source = s.source;
  e.method = s.method;
  e.counts = counts;
  e.duration = s.duration;
  e.control_rate = s.control_rate;
  e.integrator = s.integrator.type;
  // A continuous-control run holds no command between its observations: it
  // is neither refined nor bounded between them (both re-integrate under
  // the held command).
  const bool held = s.control_rate > 0;
  const DistanceBoundResult b = watch.bound.Finish();
  double refined = held ? watch.distance.min_distance() : INFINITY;
  const Eigen::VectorXd* q_refined = &watch.distance.q_at_min();
  if (held && b.sampled_min < refined) refined = b.sampled_min, q_refined = &b.q_at_sampled_min;
  e.min_distance = std::min(r.min_distance, refined);
  e.refined = refined < r.min_distance;
  e.max_energy = r.max_energy;
  e.energy_bound = r.energy_bound;
  e.collided = r.collided;
  e.saturated = r.saturated;
  e.completed = r.completed;
  e.failure = r.failure;
  e.wall_time_s = r.wall_time_s;
  e.invariants = watch.monitor.Finish(r);
  e.exact = CertifyDistance(model, e.refined ? *q_refined : r.q_at_min_distance, tol);
  e.path_d = std::move(watch.path_d);
  e.path_E = std::move(watch.path_E);
  if (held) {
    e.distance_bound_status = b.status;
    e.distance_bound = b.bound;
    e.distance_bound_ticks = b.bound_ticks;
    e.distance_bound_time = b.time_of_bound;
    e.sampled_min_distance = b.sampled_min;
    e.bound_intervals = b.intervals;
    e.bound_refined_intervals = b.refined_intervals;
    e.bound_inconclusive_intervals = b.inconclusive_intervals;
    e.bound_refine_samples = b.samples;
    e.bound_inconclusive_from = b.inconclusive_from;
    e.bound_inconclusive_to = b.inconclusive_to;
    e.bound_reintegration_gap = b.max_reintegration_gap;
    e.bound_violation_time = b.violation_time;
    e.bound_proven_intervals = b.proven_intervals;
    e.bound_assumed_intervals = b.assumed_intervals;
    e.bound_a3_checks = b.a3_checks;
    e.bound_a3_breaches = b.a3_breaches;
  }
  e.periods_above_ceiling = watch.monitor.periods_above_ceiling();
  e.dissipation_accumulated = watch.monitor.accumulated_tolerance();
  e.bound_refine_budget = tol.distance_bound.refine_budget;
  return e;
}

std::string BoundText(const RunEvidence& r) {
  char buf[96];
  switch (r.distance_bound_status) {
    case DistanceBoundStatus::kPositive:
      std::snprintf(buf, sizeof buf, "%.4f m", r.distance_bound);
      return buf;
    case DistanceBoundStatus::kInconclusive:
      return "inconclusive";
    case DistanceBoundStatus::kViolation:
      return "violation";
    case DistanceBoundStatus::kNotComputed:
      break;
  }
  return "not computed";
}

std::string RunLine(const RunEvidence& r) {
  int failed = 0;
  for (const auto& i : r.invariants) failed += i.verdict == Verdict::kFail;
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "  %-34s min d* %.4f m (exact %.6f, continuous-time bound %s)  max E_A %.0f J  %s",
                r.name.c_str(), r.min_distance, r.exact.exact, BoundText(r).c_str(), r.max_energy,
                failed == 0 ? "invariants hold"
                            : (std::to_string(failed) + " invariant(s) violated").c_str());
  return buf;
}

}  // namespace apverify::analysis::internal
