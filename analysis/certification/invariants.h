#pragma once
/// @file
/// The invariants a certification checks on a closed-loop run of AP+ (and
/// what applies of them to other methods), observed tick by tick:
///  - energy_bound:  E_A < V_c_hat = alpha d0 at every tick (eq. 11), the
///                   energy argument of the guarantee;
///  - no_collision:  d* > 0 at every tick (eq. 5);
///  - dissipation:   while E_A > E_A,max, E_A does not rise from one tick to
///                   the next by more than the integrator's error on E_A
///                   over the period (EnergyErrorBound; lambda_E = 0 there,
///                   eqs. 19-22, so by eq. 3 dE_A/dt = qdot^T ((omega_A - 1)
///                   f_A + f_D) <= 0);
///  - limiting:      |f_o^L| = 0 whenever E_A >= E_A,max (eqs. 18, 19);
///  - feasible_forces: no actuator saturated (the guarantee's assumption);
///  - joint_range:   every joint within its range at every tick: the end
///                   stops act only outside the ranges, and the guarantee's
///                   bound assumes no stop force (assumption S1 of
///                   docs/sampled_data.md: a stop stores energy the law
///                   does not see). A run that overshoots a range at a tick is
///                   outside that premise (it shows nothing about the claim);
///                   one that leaves it by more than model::kJointRangeTolerance
///                   is invalid (no run the machine can make);
///  - completed:     the integrator reached the end time.
/// Plus the exact certification of the run's closest approach: d* recomputed
/// at the critical configuration with the exact (CGAL) tier, compared with
/// the fast tier.

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "analysis/safety/safety_params.h"
#include "analysis/simulation/simulator.h"
#include "model/robot_model.h"

namespace apverify::analysis {

/// The least evidence a PASS needs. Below it the verdict fails as
/// "insufficient evidence", whatever the runs showed. A config may set its
/// own floor (`evidence_floor:`, e.g. for a smoke test); the evidence then
/// says that it was lowered. The defaults (docs/certification.md):
struct EvidenceFloor {
  /// Simulations of the falsification stage in all (the default config
  /// makes 120; with fewer, one unlucky search decides the verdict).
  long falsification_simulations{100};
  /// [s] the horizon of every falsification scenario (a torque schedule
  /// needs time to drive the machine through the potential's range).
  double falsification_horizon{1.0};
  /// Control points per dof of the searched schedules (1 is a constant
  /// torque: it cannot reverse, which the worst inputs do).
  int control_points{2};
  /// [s] simulated by the scenario suite in all.
  double suite_time{5.0};
  bool lowered{false};  ///< the config set a floor below these defaults
};

/// The loosest integrator accuracy certification accepts (relative, per
/// step): the dissipation check's tolerance is derived from it.
constexpr double kMaxCertificationAccuracy = 1e-5;
/// The largest share of the energy margin V_c_hat - peak (the sampled-data
/// bound at the run's rate) one period's derived dissipation tolerance may
/// take: beyond it the check could pass the very rises S4 excludes.
constexpr double kMaxPeriodToleranceShare = 0.01;

/// Largest tolerances a config may set: looser checks certify nothing.
constexpr double kMaxEnergyRiseTolerance = 1e-3;      ///< x V_c_hat per tick
constexpr double kMaxLimitedNominalTolerance = 1e-6;  ///< [N, N m]
constexpr double kMaxDistanceAgreementTolerance = 1e-6;  ///< [m]

/// The continuous-time bound of d* between the ticks (distance_bound.h,
/// docs/distance_bound.md), the config's `distance_bound:` block.
struct DistanceBoundOptions {
  /// New d* samples (fast-tier queries along the re-integrated trajectory)
  /// the refinement may spend per run where the bound falls to <= 0 while the
  /// samples are positive; 0: no refinement.
  long refine_budget{20000};
  /// kappa >= 1 of assumption A3: |qddot_j| within an interval stays below
  /// kappa times the largest of its values at the interval's ends.
  double acceleration_margin{2.0};
  /// The verified acceleration bound that replaces A3 where it applies (not
  /// a config key: the certification sets it from the enclosure,
  /// analysis/bounds): |qddot|_2 <= proven_acceleration [rad/s^2 or m/s^2]
  /// wherever q lies in the joint box, no end stop acts, the kinetic energy
  /// is at most energy_limit [J] and the command lies in the actuator box;
  /// the kinetic energy rises at most as d sqrt(T)/dt <= free_power_rate /
  /// sqrt(2) (free_power_rate = sup over the box of max_f |L^-1 (f - g)|,
  /// P / sqrt(2 V_c_hat)). +inf: none (A3 in every interval).
  double proven_acceleration{INFINITY};
  double free_power_rate{NAN};
  double energy_limit{NAN};
};
/// Largest refine_budget and acceleration_margin a config may set.
constexpr long kMaxRefineBudget = 100000000;
constexpr double kMaxAccelerationMargin = 1e3;

/// Tolerances of the checks (all >= 0).
struct InvariantTolerances {
  /// Largest rise of E_A from one tick to the next while E_A > E_A,max,
  /// relative to V_c_hat, for an integrator without error control only
  /// (eigen-rk4): every other run's tolerance is derived per period from the
  /// integrator's error (EnergyErrorBound, docs/certification.md).
  double energy_rise{1e-4};
  /// Largest |f_o^L| [N, N m] counted as zero above E_A,max.
  double limited_nominal{1e-9};
  /// Largest |d*_fast - d*_exact| [m] at the critical configuration.
  double distance_agreement{1e-9};
  /// The continuous-time distance bound's settings: they travel with the
  /// tolerances to every watched run.
  DistanceBoundOptions distance_bound;
  /// [J] the largest derived dissipation tolerance of one period (not a
  /// config key: kMaxPeriodToleranceShare of the energy margin at the run's
  /// rate, set per run by the certification); +inf: none.
  double max_period_tolerance{INFINITY};
};

/// kNotApplicable: the rule does not apply to the method (dissipation for
/// AP); kNotExercised: it applies, but the run never gave it a tick to judge
/// (dissipation when E_A never exceeded E_A,max): nothing was shown either
/// way; kOutsidePremise: the run broke an assumption the claim is made
/// under (an end stop acted: joint_range), so it shows nothing about the
/// claim, neither a pass nor a failure of the law.
enum class Verdict { kPass, kFail, kNotApplicable, kNotExercised, kOutsidePremise };
/// "pass", "fail", "n/a", "not exercised", "outside the premise".
const char* ToString(Verdict v);

/// The outcome of one invariant on one run.
struct InvariantResult {
  std::string id;           ///< energy_bound, no_collision, ... (see the file comment)
  std::string rule;         ///< what was checked, in words
  Verdict verdict{Verdict::kNotApplicable};
  double worst{NAN};        ///< the worst value seen (the quantity the rule bounds)
  double limit{NAN};        ///< the bound it is compared with
  double time{NAN};         ///< [s] where the worst value was seen
  long ticks_checked{0};    ///< ticks at which the rule applied
  std::string detail;       ///< one line: worst value, bound, time
};

/// The ids of InvariantMonitor::Finish's results, in order.
const std::vector<std::string>& InvariantIds();

/// Watches one run's ticks (pass Observe as SimulationOptions::on_tick).
/// Observe allocates nothing.
class InvariantMonitor {
 public:
  InvariantMonitor(Method method, const SafetyParams& params, InvariantTolerances tol = {});
  void Observe(const TraceRow& row);
  /// The same, with the dissipation check's tolerance [J] for the period
  /// that ends at this row (EnergyErrorBound::PeriodTolerance); NaN: the
  /// config's energy_rise x V_c_hat (no error control to derive it from).
  void Observe(const TraceRow& row, double rise_tolerance);
  /// The results, one per InvariantIds() entry. A tick whose d* (or, for
  /// the energy laws, E_A) is not finite fails no_collision (energy_bound):
  /// nothing is certified about it. No ticks at all: n/a.
  std::vector<InvariantResult> Finish(const SimulationResult& result) const;
  /// [J] Assumption S4 in the sampled-data bound: the largest sum of the
  /// dissipation check's per-period tolerances over consecutive periods
  /// from ticks above E_A,max (the most E_A may have gained over such a
  /// stretch without failing the check); 0 if none.
  double accumulated_tolerance() const { return max_streak_sum_; }
  /// Periods from a tick above E_A,max (the dissipation check's).
  long periods_above_ceiling() const { return rise_ticks_; }

 private:
  // A rule that applies on the ticks above E_A,max: the worst value seen
  // there against `limit` (not exercised if it never applied).
  InvariantResult AboveCeiling(const char* id, const char* rule, const char* no_law,
                               const char* never, const char* worst_format,
                               const char* ticks_unit, double limit, long ticks, double worst,
                               double time) const;

  Method method_;
  ApPlusParams p_;
  InvariantTolerances tol_;
  bool energy_law_;  // AP+ or ap+switch: the energy invariants apply
  double max_E_{-INFINITY}, t_max_E_{NAN};
  double min_d_{INFINITY}, t_min_d_{NAN};
  // Dissipation: the period whose rise most exceeds its tolerance, that
  // rise and tolerance; the periods judged by the config's constant.
  double max_excess_{-INFINITY}, max_rise_{NAN}, rise_limit_{NAN}, t_rise_{NAN};
  long rise_ticks_{0}, constant_ticks_{0};
  // Periods above E_A,max with an end stop engaged at either tick: outside
  // premise S1 (the stop's stored energy is not in E_A), not judged; the
  // largest rise over its tolerance among them.
  long stop_periods_{0};
  double stop_excess_{-INFINITY}, t_stop_rise_{NAN};
  double prev_excursion_{0};
  double streak_sum_{0}, max_streak_sum_{0};  // S4: tolerances over consecutive periods
  long loose_periods_{0};  // periods whose tolerance exceeded max_period_tolerance
  double loose_limit_{NAN}, t_loose_{NAN};
  double max_fol_{-INFINITY}, t_fol_{NAN};
  long fol_ticks_{0};
  long ticks_{0};
  long nonfinite_d_{0}, nonfinite_E_{0};  // ticks whose d* or E_A was not finite
  double t_nonfinite_{NAN};
  bool have_prev_{false};
  double prev_E_{NAN};
};

/// d* at one configuration by both distance tiers.
struct ExactDistanceCheck {
  bool evaluated{false};
  double fast{NAN};    ///< [m], FCL/GJK in double precision
  double exact{NAN};   ///< [m], CGAL with exact arithmetic (rounded once)
  int body_i{-1}, body_j{-1};  ///< the exact tier's closest pair
  Verdict verdict{Verdict::kNotApplicable};  ///< pass: exact > 0 and the tiers agree
  std::string detail;
};

/// Recomputes d* at q with the exact and the fast tier (q empty or of the
/// wrong size: not evaluated).
ExactDistanceCheck CertifyDistance(const model::RobotModel& model, const Eigen::VectorXd& q,
                                   const InvariantTolerances& tol = {});

}  // namespace apverify::analysis
