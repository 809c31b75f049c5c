#include "analysis/simulation/trajectory.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace apverify::analysis {
namespace {

double Sign(double x) { return (x > 0) - (x < 0); }

// Derivative at the end of the data, by the one-sided three-point formula
// with the shape-preserving fix of Fritsch-Carlson / Moler (MATLAB's pchip):
// h0, d0 belong to the end segment, h1, d1 to its neighbour.
double EndSlope(double h0, double h1, double d0, double d1) {
  double d = ((2 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
  if (Sign(d) != Sign(d0)) {
    d = 0;
  } else if (Sign(d0) != Sign(d1) && std::abs(d) > std::abs(3 * d0)) {
    d = 3 * d0;
  }
  return d;
}

}  // namespace

const char* ToString(Interpolation interpolation) {
  switch (interpolation) {
    case Interpolation::kConstant: return "constant";
    case Interpolation::kLinear: return "linear";
    case Interpolation::kPchip: return "pchip";
  }
  return "?";
}

bool ParseInterpolation(const std::string& name, Interpolation* out) {
  for (Interpolation i :
       {Interpolation::kConstant, Interpolation::kLinear, Interpolation::kPchip}) {
    if (name == ToString(i)) {
      *out = i;
      return true;
    }
  }
  return false;
}

Trajectory::Trajectory(std::vector<double> times, std::vector<Eigen::VectorXd> values,
                       Interpolation interpolation)
    : times_(std::move(times)), values_(std::move(values)), interpolation_(interpolation) {
  if (times_.empty()) throw std::invalid_argument("Trajectory: no waypoints");
  if (times_.size() != values_.size())
    throw std::invalid_argument("Trajectory: " + std::to_string(times_.size()) + " times but " +
                                std::to_string(values_.size()) + " values");
  dim_ = static_cast<int>(values_.front().size());
  for (size_t k = 0; k < times_.size(); ++k) {
    if (!std::isfinite(times_[k]))
      throw std::invalid_argument("Trajectory: time " + std::to_string(k) + " is not finite");
    if (k > 0 && !(times_[k] > times_[k - 1]))
      throw std::invalid_argument("Trajectory: times must be strictly increasing (time " +
                                  std::to_string(k) + ")");
    if (values_[k].size() != dim_)
      throw std::invalid_argument("Trajectory: value " + std::to_string(k) + " has size " +
                                  std::to_string(values_[k].size()) + ", value 0 has size " +
                                  std::to_string(dim_));
    if (!values_[k].allFinite())
      throw std::invalid_argument("Trajectory: value " + std::to_string(k) + " is not finite");
  }
  if (interpolation_ != Interpolation::kPchip || times_.size() < 2) return;

  // Fritsch-Carlson slopes, per component.
  const size_t n = times_.size();
  slopes_.assign(n, Eigen::VectorXd::Zero(dim_));
  std::vector<double> h(n - 1);
  for (size_t k = 0; k + 1 < n; ++k) h[k] = times_[k + 1] - times_[k];
  for (int i = 0; i < dim_; ++i) {
    std::vector<double> del(n - 1);
    for (size_t k = 0; k + 1 < n; ++k) del[k] = (values_[k + 1][i] - values_[k][i]) / h[k];
    if (n == 2) {
      slopes_[0][i] = slopes_[1][i] = del[0];
      continue;
    }
    for (size_t k = 1; k + 1 < n; ++k) {
      // Interior: zero at a local extremum or flat segment, else the weighted
      // harmonic mean of the neighbouring secants.
      if (del[k - 1] * del[k] <= 0) {
        slopes_[k][i] = 0;
      } else {
        const double w1 = 2 * h[k] + h[k - 1], w2 = h[k] + 2 * h[k - 1];
        slopes_[k][i] = (w1 + w2) / (w1 / del[k - 1] + w2 / del[k]);
      }
    }
    slopes_[0][i] = EndSlope(h[0], h[1], del[0], del[1]);
    slopes_[n - 1][i] = EndSlope(h[n - 2], h[n - 3], del[n - 2], del[n - 3]);
  }
}

void Trajectory::Evaluate(double t, Eigen::VectorXd* value, Eigen::VectorXd* rate,
                          Eigen::VectorXd* acceleration) const {
  if (times_.empty()) throw std::logic_error("Trajectory::Evaluate on an empty trajectory");
  // resize() is a no-op (no allocation) when the size is already right.
  if (value != nullptr) value->resize(dim_);
  if (rate != nullptr) rate->resize(dim_);
  if (acceleration != nullptr) acceleration->resize(dim_);

  const size_t n = times_.size();
  // Outside the range (and on the last waypoint): hold, at rest.
  // (A NaN time holds the first value.)
  if (n == 1 || !(t >= times_.front()) || t >= times_.back()) {
    const Eigen::VectorXd& hold = (n == 1 || !(t >= times_.front())) ? values_.front()
                                                                     : values_.back();
    if (value != nullptr) *value = hold;
    if (rate != nullptr) rate->setZero();
    if (acceleration != nullptr) acceleration->setZero();
    return;
  }
  // Segment k: times_[k] <= t < times_[k + 1].
  const size_t k =
      static_cast<size_t>(std::upper_bound(times_.begin(), times_.end(), t) - times_.begin()) -
      1;
  const Eigen::VectorXd& y0 = values_[k];
  const Eigen::VectorXd& y1 = values_[k + 1];
  const double h = times_[k + 1] - times_[k];
  switch (interpolation_) {
    case Interpolation::kConstant:
      if (value != nullptr) *value = y0;
      if (rate != nullptr) rate->setZero();
      if (acceleration != nullptr) acceleration->setZero();
      return;
    case Interpolation::kLinear: {
      const double s = (t - times_[k]) / h;
      if (value != nullptr) *value = (1 - s) * y0 + s * y1;
      if (rate != nullptr) *rate = (y1 - y0) / h;
      if (acceleration != nullptr) acceleration->setZero();
      return;
    }
    case Interpolation::kPchip: {
      // Cubic Hermite basis in s = (t - t_k) / h.
      const Eigen::VectorXd& d0 = slopes_[k];
      const Eigen::VectorXd& d1 = slopes_[k + 1];
      const double s = (t - times_[k]) / h, s2 = s * s, s3 = s2 * s;
      if (value != nullptr) {
        const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s;
        const double h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
        *value = h00 * y0 + (h10 * h) * d0 + h01 * y1 + (h11 * h) * d1;
      }
      if (rate != nullptr) {
        const double a00 = (6 * s2 - 6 * s) / h, a10 = 3 * s2 - 4 * s + 1;
        const double a01 = (-6 * s2 + 6 * s) / h, a11 = 3 * s2 - 2 * s;
        *rate = a00 * y0 + a10 * d0 + a01 * y1 + a11 * d1;
      }
      if (acceleration != nullptr) {
        const double hh = h * h;
        const double b00 = (12 * s - 6) / hh, b10 = (6 * s - 4) / h;
        const double b01 = (-12 * s + 6) / hh, b11 = (6 * s - 2) / h;
        *acceleration = b00 * y0 + b10 * d0 + b01 * y1 + b11 * d1;
      }
      return;
    }
  }
}

}  // namespace apverify::analysis
