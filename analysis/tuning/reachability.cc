#include "analysis/tuning/reachability.h"

#include "analysis/safety/safety_laws.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <map>
#include <stdexcept>
#include <thread>

#include "analysis/falsification/statistics.h"
#include "analysis/simulation/simulator.h"

namespace apverify::analysis {
namespace {

constexpr const char* kMetricNames[kNumMetrics] = {"config_access", "position_access",
                                                   "speed_budget", "dynamic_reach",
                                                   "tracking_lag"};

// Uniform in [0, 1) from 53 bits of SplitMix64: the same numbers on every
// standard library.
double Uniform01(uint64_t seed, uint64_t index) {
  return static_cast<double>(DeriveSeed(seed, index) >> 11) * 0x1.0p-53;
}

Scenario WithApPlus(const Scenario& s, const ApPlusParams& params) {
  Scenario out = s;
  out.method = Method::kApPlus;
  out.params.ap_plus = params;
  return out;
}

}  // namespace

const char* ToString(Metric metric) { return kMetricNames[static_cast<int>(metric)]; }

bool ParseMetric(const std::string& name, Metric* metric) {
  for (int i = 0; i < kNumMetrics; ++i) {
    if (name == kMetricNames[i]) {
      *metric = static_cast<Metric>(i);
      return true;
    }
  }
  return false;
}

bool IsSimulated(Metric metric) {
  return metric == Metric::kDynamicReach || metric == Metric::kTrackingLag;
}

double SmoothStep(double x, double width) {
  const double z = x / width;
  if (z >= 0) return 1.0 / (1.0 + std::exp(-z));
  const double e = std::exp(z);
  return e / (1.0 + e);
}

double RequiredDistance(const ApPlusParams& p) {
  return std::max(p.d_end, p.d0 - p.E_A_trans / p.alpha);
}

double SmoothRequiredDistance(const ApPlusParams& p, double width) {
  const double a = p.d_end, b = p.d0 - p.E_A_trans / p.alpha;
  const double hi = std::max(a, b), z = -std::abs(b - a) / width;
  return hi + width * std::log1p(std::exp(z));  // = a + w ln(1 + e^((b - a)/w)), no overflow
}

Scenario OnPlant(const Scenario& scenario, const std::optional<IntegratorType>& type) {
  Scenario out = scenario;
  if (type && scenario.control_rate > 0) out.integrator.type = *type;
  return out;
}

ReachabilityMetrics::ReachabilityMetrics() {
  for (int i = 0; i < kNumMetrics; ++i) hard[i] = smooth[i] = NAN;
}

StaticSamples SampleConfigurations(const model::RobotModel& model, int body,
                                   const Eigen::Vector3d& p_B, int samples, double voxel,
                                   uint64_t seed) {
  if (samples < 1)
    throw std::invalid_argument("SampleConfigurations: samples = " + std::to_string(samples) +
                                "; must be >= 1");
  if (!(voxel > 0))
    throw std::invalid_argument("SampleConfigurations: voxel = " + std::to_string(voxel) +
                                "; must be > 0");
  if (body < 0 || body >= model.num_bodies())
    throw std::invalid_argument("SampleConfigurations: body " + std::to_string(body) +
                                " is not a body of the model");
  const int n = model.num_dofs();
  const Eigen::VectorXd lo = model.lower_limits(), hi = model.upper_limits();
  auto data = model.MakeData();
  model::Proximity prox = model.MakeProximity();
  StaticSamples out;
  out.voxel_size = voxel;
  out.d_star.reserve(static_cast<size_t>(samples));
  std::map<std::array<long, 3>, double> voxels;  // ordered: deterministic output
  Eigen::VectorXd q(n);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  for (int k = 0; k < samples; ++k) {
    for (int i = 0; i < n; ++i)
      q[i] = lo[i] + (hi[i] - lo[i]) *
                         Uniform01(seed, static_cast<uint64_t>(k) * static_cast<uint64_t>(n) + i);
    model.SetState(q, zero, data.get());
    model.CalcProximity(data.get(), 0.0, geometry::Backend::kFast, &prox);
    const double d = std::max(0.0, prox.closest.distance);
    out.d_star.push_back(d);
    const Eigen::Vector3d p = model.CalcPointPosition(*data, body, p_B);
    const std::array<long, 3> key{static_cast<long>(std::floor(p.x() / voxel)),
                                  static_cast<long>(std::floor(p.y() / voxel)),
                                  static_cast<long>(std::floor(p.z() / voxel))};
    auto it = voxels.find(key);
    if (it == voxels.end())
      voxels.emplace(key, d);
    else
      it->second = std::max(it->second, d);
  }
  for (const auto& [key, d] : voxels) {
    out.voxel_max_d_star.push_back(d);
    out.voxel_center.emplace_back((key[0] + 0.5) * voxel, (key[1] + 0.5) * voxel,
                                  (key[2] + 0.5) * voxel);
  }
  return out;
}

std::vector<bool> ReachableVoxels(const StaticSamples& samples, const ApPlusParams& params) {
  const double d_req = RequiredDistance(params);
  std::vector<bool> out;
  out.reserve(samples.voxel_max_d_star.size());
  for (double d : samples.voxel_max_d_star) out.push_back(d > d_req);
  return out;
}

std::vector<PathSample> SampleReferencePath(const Scenario& scenario, double max_wall_s) {
  Scenario s = scenario;
  s.method = Method::kNone;
  SimulationOptions options;
  options.max_wall_s = max_wall_s;
  const SimulationResult r = Simulate(s, options);
  // A path cut short would silently shrink the speed-budget sample.
  if (!r.completed)
    throw std::runtime_error(scenario.source + ": the reference path run (scenario " +
                             scenario.name + ") did not complete: " + r.failure);
  std::vector<PathSample> out;
  out.reserve(r.trace.size());
  for (const TraceRow& row : r.trace)
    out.push_back(PathSample{std::max(0.0, row.diag.d_star), row.diag.T, row.t});
  return out;
}

namespace {

using RunOutcome = ReachabilityEvaluator::RunOutcome;

// The simulated runs of a setup, numbered: targets first, then lag cases.
int NumRuns(const ReachabilitySetup& s) {
  return static_cast<int>(s.targets.size() + s.lags.size());
}

RunOutcome Run(const ReachabilitySetup& setup, int run, const ApPlusParams& params) {
  RunOutcome out;
  const int nt = static_cast<int>(setup.targets.size());
  SimulationOptions options;
  options.max_wall_s = setup.max_wall_s;
  if (run < nt) {
    options.record_trace = false;
    const SimulationResult r = Simulate(WithApPlus(setup.targets[run].scenario, params), options);
    out.completed = r.completed && !std::isnan(r.final_tracking_error);
    out.final_error = r.final_tracking_error;
    return out;
  }
  const LagCase& lag = setup.lags[run - nt];
  const Scenario s = WithApPlus(lag.scenario, params);
  const SimulationResult r = Simulate(s, options);
  out.completed = r.completed;
  // Each row stands for the time until the next one (rows fall on control
  // ticks, so their spacing need not be 1 / trace_rate).
  for (size_t i = 0; i < r.trace.size(); ++i) {
    const TraceRow& row = r.trace[i];
    const double t_next = i + 1 < r.trace.size() ? r.trace[i + 1].t : r.sim_time_s;
    const double dt = std::max(0.0, t_next - row.t);
    if (std::isnan(row.tracking_error)) continue;
    const double margin = row.tracking_error - lag.tolerance;
    out.lag_hard += margin > 0 ? dt : 0;
    out.lag_smooth += dt * SmoothStep(margin, setup.widths.error * lag.tolerance);
  }
  return out;
}

// Every field of the parameters, for the cache's key (no padding bytes).
std::vector<double> ParamsKey(const ApPlusParams& p) {
  return {p.d0,    p.d_start, p.d_end, p.alpha,         p.kappa,
          p.epsilon, p.E_A_trans, p.E_A_max, p.a_max, p.f_max,
          p.gamma, static_cast<double>(p.enable_damping), static_cast<double>(p.hold_omega_one),
          static_cast<double>(p.enable_limiting)};
}

bool Wanted(const std::vector<Metric>& which, Metric m) {
  return which.empty() || std::find(which.begin(), which.end(), m) != which.end();
}

// The closed-form metrics (a), (b) into `out`.
void ClosedForm(const ReachabilitySetup& setup, const ApPlusParams& params,
                const std::vector<Metric>& which, ReachabilityMetrics* out) {
  const double d_req = RequiredDistance(params);
  const double wd = setup.widths.distance;
  const double d_req_smooth = SmoothRequiredDistance(params, wd);

  // (a) static accessibility: d* > d_req.
  const auto access = [&](const std::vector<double>& d_star, int slot) {
    double hard = 0, smooth = 0;
    for (double d : d_star) {
      hard += d > d_req ? 1 : 0;
      smooth += SmoothStep(d - d_req_smooth, wd);
    }
    const double n = static_cast<double>(d_star.size());
    out->hard[slot] = hard / n;
    out->smooth[slot] = smooth / n;
  };
  if (Wanted(which, Metric::kConfigAccess) && !setup.statics.d_star.empty())
    access(setup.statics.d_star, 0);
  // A voxel is accessible if one of its configurations is: its largest d*.
  if (Wanted(which, Metric::kPositionAccess) && !setup.statics.voxel_max_d_star.empty())
    access(setup.statics.voxel_max_d_star, 1);

  // (b) speed budget: E_A,trans - V_A(q) >= T along the paths (sec. 3.6).
  if (Wanted(which, Metric::kSpeedBudget)) {
    double hard = 0, smooth = 0, count = 0, min_scale = INFINITY;
    for (const auto& path : setup.paths) {
      for (const PathSample& s : path) {
        const double left = params.E_A_trans - ApPlusPotential(s.d_star, params.d0, params.alpha);
        const double margin = left - s.T;
        hard += margin >= 0 ? 1 : 0;
        smooth += SmoothStep(margin, setup.widths.energy);
        count += 1;
        if (s.T > 1e-9) min_scale = std::min(min_scale, std::sqrt(std::max(0.0, left) / s.T));
      }
    }
    if (count > 0) {
      out->hard[2] = hard / count;
      out->smooth[2] = smooth / count;
      out->min_speed_scale = min_scale;
    }
  }
}

// (c) and (d) from the runs' outcomes, in the setup's order.
void Simulated(const ReachabilitySetup& setup, const std::vector<Metric>& which,
               const std::vector<const RunOutcome*>& runs, ReachabilityMetrics* out) {
  const int nt = static_cast<int>(setup.targets.size());
  // (c) dynamic reachability: final tracking error within tolerance.
  if (Wanted(which, Metric::kDynamicReach) && !setup.targets.empty()) {
    double hard = 0, smooth = 0;
    for (int i = 0; i < nt; ++i) {
      const RunOutcome& r = *runs[i];
      ++out->simulations;
      if (!r.completed) {
        ++out->failed_simulations;
        continue;  // a failed run reaches nothing
      }
      const double tol = setup.targets[i].tolerance;
      const double margin = tol - r.final_error;
      hard += margin >= 0 ? 1 : 0;
      smooth += SmoothStep(margin, setup.widths.error * tol);
    }
    const double n = static_cast<double>(nt);
    out->hard[3] = hard / n;
    out->smooth[3] = smooth / n;
  }
  // (d) tracking lag: time with |p - p_ref| > tolerance.
  if (Wanted(which, Metric::kTrackingLag) && !setup.lags.empty()) {
    double hard = 0, smooth = 0;
    for (size_t j = 0; j < setup.lags.size(); ++j) {
      const RunOutcome& r = *runs[nt + j];
      ++out->simulations;
      if (!r.completed) {
        ++out->failed_simulations;
        hard += setup.lags[j].scenario.duration;  // a failed run lags all along
        smooth += setup.lags[j].scenario.duration;
        continue;
      }
      hard += r.lag_hard;
      smooth += r.lag_smooth;
    }
    out->hard[4] = hard;
    out->smooth[4] = smooth;
  }
}

bool NeedsRun(const ReachabilitySetup& setup, const std::vector<Metric>& which, int run) {
  const bool target = run < static_cast<int>(setup.targets.size());
  return Wanted(which, target ? Metric::kDynamicReach : Metric::kTrackingLag);
}

// Runs jobs[i] = (run, params) into outcomes[i] over `threads` threads; each
// slot is written by one thread only.
void RunAll(const ReachabilitySetup& setup,
            const std::vector<std::pair<int, const ApPlusParams*>>& jobs,
            std::vector<RunOutcome>* outcomes) {
  outcomes->assign(jobs.size(), RunOutcome{});
  std::atomic<size_t> next{0};
  auto worker = [&]() {
    for (;;) {
      const size_t i = next.fetch_add(1);
      if (i >= jobs.size()) return;
      (*outcomes)[i] = Run(setup, jobs[i].first, *jobs[i].second);
    }
  };
  const int threads =
      std::max(1, std::min(setup.threads, static_cast<int>(jobs.size())));
  if (threads == 1) {
    worker();
    return;
  }
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
}

}  // namespace

ReachabilityEvaluator::ReachabilityEvaluator(ReachabilitySetup setup) : setup_(std::move(setup)) {}

std::vector<ReachabilityMetrics> ReachabilityEvaluator::Evaluate(
    const std::vector<MetricRequest>& requests) {
  const int runs = NumRuns(setup_);
  // The distinct runs not cached yet, in request order.
  std::vector<std::pair<int, const ApPlusParams*>> jobs;
  std::vector<std::pair<int, std::vector<double>>> job_keys;
  std::map<std::pair<int, std::vector<double>>, size_t> in_batch;
  for (const MetricRequest& q : requests) {
    for (int r = 0; r < runs; ++r) {
      if (!NeedsRun(setup_, q.which, r)) continue;
      auto key = std::make_pair(r, ParamsKey(q.params));
      if (cache_.count(key) || in_batch.count(key)) {
        ++cache_hits_;
        continue;
      }
      in_batch.emplace(key, jobs.size());
      jobs.emplace_back(r, &q.params);
      job_keys.push_back(std::move(key));
    }
  }
  std::vector<RunOutcome> outcomes;
  const auto t0 = std::chrono::steady_clock::now();
  RunAll(setup_, jobs, &outcomes);
  simulation_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  simulations_run_ += static_cast<long>(jobs.size());
  for (size_t i = 0; i < jobs.size(); ++i) cache_[job_keys[i]] = outcomes[i];

  std::vector<ReachabilityMetrics> out(requests.size());
  std::vector<const RunOutcome*> outcome_of(static_cast<size_t>(runs), nullptr);
  for (size_t k = 0; k < requests.size(); ++k) {
    const MetricRequest& q = requests[k];
    ClosedForm(setup_, q.params, q.which, &out[k]);
    const std::vector<double> pk = ParamsKey(q.params);
    for (int r = 0; r < runs; ++r)
      outcome_of[r] = NeedsRun(setup_, q.which, r) ? &cache_.at({r, pk}) : nullptr;
    Simulated(setup_, q.which, outcome_of, &out[k]);
  }
  return out;
}

ReachabilityMetrics ReachabilityEvaluator::Evaluate(const ApPlusParams& params,
                                                    const std::vector<Metric>& which) {
  return Evaluate(std::vector<MetricRequest>{{params, which}}).front();
}

ReachabilityMetrics EvaluateReachability(const ReachabilitySetup& setup,
                                         const ApPlusParams& params,
                                         const std::vector<Metric>& which) {
  ReachabilityMetrics out;
  ClosedForm(setup, params, which, &out);
  const int runs = NumRuns(setup);
  std::vector<std::pair<int, const ApPlusParams*>> jobs;
  for (int r = 0; r < runs; ++r)
    if (NeedsRun(setup, which, r)) jobs.emplace_back(r, &params);
  std::vector<RunOutcome> outcomes;
  RunAll(setup, jobs, &outcomes);
  std::vector<const RunOutcome*> outcome_of(static_cast<size_t>(runs), nullptr);
  for (size_t i = 0; i < jobs.size(); ++i) outcome_of[jobs[i].first] = &outcomes[i];
  Simulated(setup, which, outcome_of, &out);
  return out;
}

}  // namespace apverify::analysis
