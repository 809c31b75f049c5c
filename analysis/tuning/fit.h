#pragma once
/// @file
/// Fitting AP+ parameters to targets on the reachability metrics
/// (analysis/reachability.h) with Ceres, within bounds that keep the
/// guarantee's preconditions (paper sec. 3.1 and eqs. 19, 23):
///   E_A,max <= V_c_hat - margin, V_c_hat = alpha d0 (eqs. 11, 14),
///   E_A,trans <= E_A,max - energy_gap (so 0 < E_A,trans < E_A,max),
///   d_end <= d_start - distance_gap, and every parameter positive.
/// The solver's variables are fractions s in [0, 1] (Ceres's box bounds), one
/// per picked parameter, each placing its parameter within the interval the
/// boxes and the preconditions leave it given the parameters before it
/// (FromFractions): d0 and alpha such that alpha d0 covers the energies,
/// E_A,max in [lower, min(upper, alpha d0 - margin)], E_A,trans in [lower,
/// min(upper, E_A,max - gap)], d_end in [lower, min(upper, d_start - gap)].
/// Every s is feasible, so the solver needs no penalty, and raising E_A,max
/// raises E_A,trans with it (the static metrics feel E_A,max through it).
/// Residuals are weight * (smooth metric - target); derivatives are
/// differences over one stencil (central; one-sided at a face of the box)
/// with a tiny step for the closed-form metrics (a), (b) and a coarse one
/// (fd_step) where a simulation is involved ((c), (d)); the stencil's metric
/// evaluations go to the metric function as one batch (its simulations run
/// in parallel).

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "analysis/bounds/sampled_data.h"
#include "analysis/safety/safety_params.h"
#include "analysis/tuning/reachability.h"

namespace apverify::analysis {

/// The parameters that can be tuned.
enum class TunedParam { kEAMax, kEATrans, kD0, kAlpha, kKappa, kDStart, kDEnd, kFMax, kAMax };
/// "E_A_max", "E_A_trans", "d0", "alpha", "kappa", "d_start", "d_end",
/// "f_max", "a_max" (the scenario's method keys).
const char* ToString(TunedParam p);
bool ParseTunedParam(const std::string& name, TunedParam* p);
double GetParam(const ApPlusParams& params, TunedParam p);
void SetParam(ApPlusParams* params, TunedParam p, double value);

/// A picked parameter and its box.
struct FreeParam {
  TunedParam param{TunedParam::kEATrans};
  double lower{0}, upper{0};  ///< 0 < lower < upper, in the parameter's unit
};

/// A target on a metric: residual weight * (smooth value - target).
struct Objective {
  Metric metric{Metric::kPositionAccess};
  double target{1};
  double weight{1};
};

/// The least-squares problem.
struct TuningProblem {
  ApPlusParams initial;              ///< start; the parameters not picked stay at these
  std::vector<FreeParam> free;       ///< at least one
  std::vector<Objective> objectives; ///< at least one
  double energy_margin{500};         ///< [J] E_A,max <= alpha d0 - margin, > 0
  double energy_gap{200};            ///< [J] E_A,trans <= E_A,max - gap, > 0
  double distance_gap{0.02};         ///< [m] d_end <= d_start - gap, > 0
  /// Residual prior_weight * (p - p_initial) / p_initial per picked parameter
  /// (0: none): keeps the fit near the start where the metrics are flat.
  double prior_weight{0};
  /// Steps of the differences, in fractions of each parameter's interval.
  double fd_step{0.02};              ///< of the simulated metrics
  double static_fd_step{1e-6};       ///< of the closed-form metrics
  double function_tolerance{1e-6};   ///< Ceres's: relative cost change that ends the fit
  int max_iterations{20};
  /// The sampled-data precondition as a constraint of the fit (null: none):
  /// the peak of E_A at `precondition_rate` [Hz] (docs/sampled_data.md) at
  /// most V_c_hat - precondition_margin [J]. The maxima are enclosed at an
  /// energy at least every V_c_hat the boxes allow (they grow with it, so
  /// they bound the model's at each). Met by construction, as the other
  /// preconditions: E_A,max and E_A,trans take their upper ends from it.
  std::shared_ptr<const SampledDataMaxima> precondition_maxima;
  double precondition_rate{0};
  double precondition_margin{0};
};

/// The sampled-data peak [J] of `p` under the problem's constraint (NaN
/// without one).
double PreconditionPeak(const TuningProblem& problem, const ApPlusParams& p);

/// The picked parameter `p` (null if it is not picked).
const FreeParam* FindFree(const TuningProblem& problem, TunedParam p);
/// The values of the picked parameters in `p`, in problem.free's order.
Eigen::VectorXd FreeValues(const TuningProblem& problem, const ApPlusParams& p);

/// Every rule of the problem's own settings that is broken (weights,
/// margins, boxes, objectives), one message each naming the field, the value
/// and the rule; empty if the problem is well posed.
std::vector<std::string> ValidateProblem(const TuningProblem& problem);

/// `values` (one per free parameter, in problem.free's order) onto the
/// feasible set: each clamped to its box, then d_start, d_end, alpha, d0,
/// E_A,max and E_A,trans moved (in that order, only those picked) as little
/// as needed to meet the preconditions above. Continuous in `values`.
ApPlusParams ProjectFeasible(const TuningProblem& problem, const Eigen::VectorXd& values);

/// The fit's parametrisation: fractions s in [0, 1]^k (problem.free's order)
/// to parameters that meet the boxes and the preconditions (any s, by
/// construction; continuous in s), and back (the inverse on the feasible set).
ApPlusParams FromFractions(const TuningProblem& problem, const Eigen::VectorXd& s);
Eigen::VectorXd ToFractions(const TuningProblem& problem, const ApPlusParams& params);

/// The preconditions and boxes `params` breaks (empty: none).
std::vector<std::string> CheckFeasible(const TuningProblem& problem, const ApPlusParams& params);

/// The residuals' names in the fit's order (TuneResult::jacobian's rows):
/// "position_access" per objective, then "prior E_A_trans" per picked parameter.
std::vector<std::string> ResidualNames(const TuningProblem& problem);

/// The limits a picked parameter of `params` sits on (within a relative
/// 1e-7): its box ("lower bound 0.05", "upper bound 7300") and the
/// preconditions above ("E_A_max <= alpha d0 - energy_margin = 7500", ...),
/// one list per picked parameter in problem.free's order (empty: interior).
/// A precondition between two picked parameters is listed once, under the
/// one placed after the other (E_A_trans's gap under E_A_trans, d_end's
/// under d_end, the margin under E_A_max).
std::vector<std::vector<std::string>> FindBindingLimits(const TuningProblem& problem,
                                                        const ApPlusParams& params);

/// The smooth value of a metric at a parameter set (the tuner's model).
using MetricFunction = std::function<double(Metric, const ApPlusParams&)>;
/// One metric at one parameter set, and a batch of them: returns the smooth
/// value of each, in order.
struct MetricPoint {
  Metric metric;
  ApPlusParams params;
};
using MetricBatchFunction = std::function<std::vector<double>(const std::vector<MetricPoint>&)>;

/// What a fit gave.
struct TuneResult {
  ApPlusParams initial;        ///< problem.initial
  ApPlusParams start;          ///< its projection (the solver's start)
  ApPlusParams fitted;         ///< projection of the solver's result
  double initial_cost{NAN}, final_cost{NAN};  ///< Ceres's 1/2 |r|^2
  std::vector<double> start_fractions, fitted_fractions;  ///< the solver's variables
  bool usable{false};          ///< Ceres's summary.IsSolutionUsable()
  bool converged{false};       ///< Ceres's termination type is CONVERGENCE
  int iterations{0};
  long evaluations{0};         ///< metric evaluations, finite differences included
  std::string termination;     ///< Ceres's termination type and message
  std::string brief_report, full_report;  ///< Ceres's summary
  /// The Jacobian Ceres used at the solution, by the fit's own stencil:
  /// d residual_r / d s_i, rows the objectives then the prior terms (one per
  /// picked parameter), columns the picked parameters' fractions s_i.
  Eigen::MatrixXd jacobian;
  Eigen::VectorXd residuals;   ///< at the solution, rows as the Jacobian's
  /// d p_i / d s_i at the solution: the width of each picked parameter's
  /// interval given the ones before it, in the parameter's unit (0 for an
  /// interval collapsed onto a point), so that jacobian(r, i) /
  /// fraction_scale[i] is d residual_r / d p_i with the others' fractions held.
  std::vector<double> fraction_scale;
};

/// Fits the problem with Ceres (Levenberg-Marquardt, box bounds).
/// @throws std::invalid_argument listing ValidateProblem's messages, or if
///         no point within the boxes meets the preconditions.
TuneResult Tune(const TuningProblem& problem, const MetricFunction& metric);
/// The same with batches (one per Ceres evaluation: the centre and, for the
/// Jacobian, the stencil).
TuneResult Tune(const TuningProblem& problem, const MetricBatchFunction& metric);

}  // namespace apverify::analysis
