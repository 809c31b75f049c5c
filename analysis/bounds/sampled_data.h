#pragma once
/// @file
/// The sampled-data precondition (docs/sampled_data.md): beside eq. 11's
/// E_A,max < V_c_hat, a bound on how far E_A can rise above E_A,max within
/// the control periods around the crossing, under the command the module
/// holds over each period (zero-order hold), and the check that the peak
/// stays below V_c_hat at a control rate. The guarantee of sec. 3 is a
/// continuous-time result; this is what a module running at a finite rate
/// may claim of it.
///
/// Configuration-dependent maxima (the energy-bounded speeds, the Lipschitz
/// constants of g and of the point Jacobians, the power of an
/// actuator-limited command, the accelerations) come from the verified
/// enclosures over the whole joint box (analysis/bounds/enclosures.h): upper
/// bounds of each supremum, with interval arithmetic throughout. The sampled
/// maxima (SampleSampledDataMaxima) remain an estimate, for comparison.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "analysis/bounds/enclosures.h"
#include "analysis/safety/safety_params.h"
#include "model/robot_model.h"

namespace apverify::analysis {

/// The model's maxima over the joint box, at kinetic energy T <= energy (the
/// speeds of the ellipsoid 1/2 qdot^T M qdot <= energy): verified upper
/// bounds of the suprema (MaximaFromEnclosure), or the largest values over
/// sampled configurations (an estimate).
struct SampledDataMaxima {
  double energy{0};        ///< [J] the kinetic energy the speeds are bounded at (V_c_hat)
  bool verified{false};    ///< upper bounds over the whole box (else a sample's largest values)
  int configurations{0};   ///< sampled configurations (corners and centre included)
  long boxes{0};           ///< boxes of the verified enclosure
  double v_q{0};           ///< max |qdot|_2 = sqrt(2 E / lambda_min(M))
  /// Over the collision pairs: max of s_a + s_b, the rate at which d* can fall
  /// (s_b the fastest hull vertex of body b: sqrt(2 E lambda_max(J M^-1 J^T))).
  double v_d{0};
  /// Over the pairs: max of L_a + L_b, the point Jacobians' Lipschitz
  /// constants [m/rad^2 or 1/m] (central differences), and of s_a^2 + s_b^2
  /// (reported; B1 bounds the held damping through the drift, not by it).
  double jacobian_lipschitz{0};
  double v_d_sq{0};
  double g_lipschitz{0};   ///< max |dg/dq|_F [N m/rad, N/m]
  /// Over the pairs: max of A_a + A_b, A_b the largest |J_p qddot| of body
  /// b's hull vertices [m/s^2] for any qddot = M^-1 (f - g - c - D qdot) with
  /// f in the actuator box and qdot on the ellipsoid (S7).
  double a_d{0};
  double a_q{0};           ///< max |qddot|_2 under the same forces [rad/s^2, m/s^2]
  /// [W] max of qdot^T (f - g(q)) over the ellipsoid and the actuator box
  /// |f_i| <= effort_i: the power any command the actuators can make puts in.
  double free_power{0};
  bool computed{false};
  std::string why_not;     ///< why not computed (a dof without a range), else ""
};

/// Samples `samples` uniform configurations of the joint ranges (plus the
/// box's corners for up to 10 dofs, and its centre) with a generator seeded
/// by `seed`: an estimate (independent code: the model's own Jacobians,
/// central differences, polarization of c).
SampledDataMaxima SampleSampledDataMaxima(const model::RobotModel& model, double energy,
                                          uint64_t seed, int samples = 2000);

/// Whether every maximum is finite (a verified enclosure whose budget ran out
/// may leave some infinite).
bool AllFinite(const SampledDataMaxima& m);

/// The largest values over the given configurations (the same estimator).
SampledDataMaxima MaximaOverConfigurations(const model::RobotModel& model, double energy,
                                           const std::vector<Eigen::VectorXd>& configs);

/// The maxima from a verified enclosure of `model` (the pairs' sums of their
/// bodies' bounds); `sampled`: the enclosure's largest samples instead (its
/// boxes' centres: a lower estimate of each supremum).
SampledDataMaxima MaximaFromEnclosure(const bounds::ModelEnclosure& enclosure,
                                      const model::RobotModel& model, bool sampled = false);

/// The maxima the precondition uses: the enclosure's verified bounds, or,
/// where its budget left some infinite, its largest samples (an estimate,
/// `verified` false); *fell_back (optional) says which.
SampledDataMaxima PreconditionMaxima(const bounds::ModelEnclosure& enclosure,
                                     const model::RobotModel& model, bool* fell_back = nullptr);

/// The bound at one control rate (docs/sampled_data.md, bounds B1-B3).
struct SampledDataBound {
  double rate{0};               ///< [Hz]
  double period{0};             ///< h [s]
  double V_c_hat{0};            ///< alpha d0 [J] (eq. 11)
  /// [J] per period above E_A,max under the law's held command (B1).
  double rise_above_ceiling{0};
  /// [J] the peak from a tick below E_A,trans under any actuator-limited
  /// command (B2), and from a tick in the transitional zone (B3).
  double peak_from_below{0};
  double peak_from_transition{0};
  /// [J] max of the two, plus one period above E_A,max: the bound on E_A.
  double peak{0};
  double rise{0};               ///< peak - E_A,max [J]
  bool passes{false};           ///< peak < V_c_hat
  /// [Hz] the smallest rate at which the check passes (+inf if none does,
  /// e.g. with E_A,max >= V_c_hat); NaN if not computed.
  double min_rate{NAN};
};

/// The bound for `method` (ap+ or ap+switch; others: passes = false, peak NaN)
/// with `p` at `rate` [Hz] > 0, from the model's maxima.
/// `min_rate` false leaves min_rate NaN (the peak alone: what a fit's
/// constraint evaluates many times).
SampledDataBound BoundSampledData(const SampledDataMaxima& m, Method method,
                                  const ApPlusParams& p, double rate, bool min_rate = true);

/// One line: "sampled-data precondition at 1000 Hz: E_A <= 7013 J < V_c_hat
/// 8000 J (rise 213 J above E_A,max in the periods around the crossing;
/// passes from 291 Hz; maxima over 2033 sampled configurations)", or
/// "UNSAFE: ..." when it fails.
std::string DescribeSampledData(const SampledDataMaxima& m, const SampledDataBound& b);

}  // namespace apverify::analysis
