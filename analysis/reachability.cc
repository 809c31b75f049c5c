#include "analysis/reachability.h"

#include <algorithm>
#include <array>
#include <map>
#include <stdexcept>

#include "analysis/falsifier.h"
#include "analysis/simulator.h"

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

// V_A = max(0, alpha (d0 - d*)), eq. (14).
double PotentialAP(const ApPlusParams& p, double d_star) {
  return std::max(0.0, p.alpha * (p.d0 - d_star));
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
  for (const auto& [key, d] : voxels) out.voxel_max_d_star.push_back(d);
  return out;
}

std::vector<PathSample> SampleReferencePath(const Scenario& scenario, double max_wall_s) {
  Scenario s = scenario;
  s.method = Method::kNone;
  SimulationOptions options;
  options.max_wall_s = max_wall_s;
  const SimulationResult r = Simulate(s, options);
  std::vector<PathSample> out;
  out.reserve(r.trace.size());
  for (const TraceRow& row : r.trace)
    out.push_back(PathSample{std::max(0.0, row.diag.d_star), row.diag.T});
  return out;
}

ReachabilityMetrics EvaluateReachability(const ReachabilitySetup& setup,
                                         const ApPlusParams& params,
                                         const std::vector<Metric>& which) {
  const auto wanted = [&](Metric m) {
    return which.empty() || std::find(which.begin(), which.end(), m) != which.end();
  };
  ReachabilityMetrics out;
  const double d_req = RequiredDistance(params);
  const double wd = setup.widths.distance;

  // (a) static accessibility: d* > d_req.
  if (wanted(Metric::kConfigAccess) && !setup.statics.d_star.empty()) {
    double hard = 0, smooth = 0;
    for (double d : setup.statics.d_star) {
      hard += d > d_req ? 1 : 0;
      smooth += SmoothStep(d - d_req, wd);
    }
    const double n = static_cast<double>(setup.statics.d_star.size());
    out.hard[0] = hard / n;
    out.smooth[0] = smooth / n;
  }
  // A voxel is accessible if one of its configurations is: its largest d*.
  if (wanted(Metric::kPositionAccess) && !setup.statics.voxel_max_d_star.empty()) {
    double hard = 0, smooth = 0;
    for (double d : setup.statics.voxel_max_d_star) {
      hard += d > d_req ? 1 : 0;
      smooth += SmoothStep(d - d_req, wd);
    }
    const double n = static_cast<double>(setup.statics.voxel_max_d_star.size());
    out.hard[1] = hard / n;
    out.smooth[1] = smooth / n;
  }

  // (b) speed budget: E_A,trans - V_A(q) >= T along the paths (sec. 3.6).
  if (wanted(Metric::kSpeedBudget)) {
    double hard = 0, smooth = 0, count = 0, min_scale = INFINITY;
    for (const auto& path : setup.paths) {
      for (const PathSample& s : path) {
        const double left = params.E_A_trans - PotentialAP(params, s.d_star);
        const double margin = left - s.T;
        hard += margin >= 0 ? 1 : 0;
        smooth += SmoothStep(margin, setup.widths.energy);
        count += 1;
        if (s.T > 1e-9) min_scale = std::min(min_scale, std::sqrt(std::max(0.0, left) / s.T));
      }
    }
    if (count > 0) {
      out.hard[2] = hard / count;
      out.smooth[2] = smooth / count;
      out.min_speed_scale = min_scale;
    }
  }

  // (c) dynamic reachability: final tracking error within tolerance.
  if (wanted(Metric::kDynamicReach) && !setup.targets.empty()) {
    double hard = 0, smooth = 0;
    for (const ReachTarget& target : setup.targets) {
      const Scenario s = WithApPlus(target.scenario, params);
      SimulationOptions options;
      options.record_trace = false;
      options.max_wall_s = setup.max_wall_s;
      const SimulationResult r = Simulate(s, options);
      ++out.simulations;
      if (!r.completed || std::isnan(r.final_tracking_error)) {
        ++out.failed_simulations;
        continue;  // a failed run reaches nothing
      }
      const double margin = target.tolerance - r.final_tracking_error;
      hard += margin >= 0 ? 1 : 0;
      smooth += SmoothStep(margin, setup.widths.error * target.tolerance);
    }
    const double n = static_cast<double>(setup.targets.size());
    out.hard[3] = hard / n;
    out.smooth[3] = smooth / n;
  }

  // (d) tracking lag: time with |p - p_ref| > tolerance.
  if (wanted(Metric::kTrackingLag) && !setup.lags.empty()) {
    double hard = 0, smooth = 0;
    for (const LagCase& lag : setup.lags) {
      const Scenario s = WithApPlus(lag.scenario, params);
      SimulationOptions options;
      options.max_wall_s = setup.max_wall_s;
      const SimulationResult r = Simulate(s, options);
      ++out.simulations;
      const double dt = 1.0 / s.trace_rate;
      if (!r.completed) {
        ++out.failed_simulations;
        hard += s.duration;  // a failed run lags all along
        smooth += s.duration;
        continue;
      }
      for (const TraceRow& row : r.trace) {
        if (std::isnan(row.tracking_error)) continue;
        const double margin = row.tracking_error - lag.tolerance;
        hard += margin > 0 ? dt : 0;
        smooth += dt * SmoothStep(margin, setup.widths.error * lag.tolerance);
      }
    }
    out.hard[4] = hard;
    out.smooth[4] = smooth;
  }
  return out;
}

}  // namespace apverify::analysis
