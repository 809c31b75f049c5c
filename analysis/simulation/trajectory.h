#pragma once
#include <string>
#include <vector>

#include <Eigen/Core>

namespace apverify::analysis {

/// How a trajectory passes between its waypoints.
enum class Interpolation {
  kConstant,  ///< zero-order hold: the value of the last waypoint passed
  kLinear,    ///< piecewise linear
  kPchip,     ///< piecewise cubic Hermite, shape preserving (Fritsch-Carlson)
};
const char* ToString(Interpolation interpolation);
/// "constant" | "linear" | "pchip"; false if the name is none of them.
bool ParseInterpolation(const std::string& name, Interpolation* out);

/// A vector-valued function of time through timed waypoints. Before the first
/// waypoint it holds the first value, after the last the last value (with
/// zero rate and acceleration there).
class Trajectory {
 public:
  Trajectory() = default;
  /// @throws std::invalid_argument if there are no waypoints, the times are
  ///         not strictly increasing, or the values differ in size.
  Trajectory(std::vector<double> times, std::vector<Eigen::VectorXd> values,
             Interpolation interpolation);

  int dim() const { return dim_; }
  bool empty() const { return times_.empty(); }
  double start_time() const { return times_.front(); }
  double end_time() const { return times_.back(); }
  const std::vector<double>& times() const { return times_; }
  const std::vector<Eigen::VectorXd>& values() const { return values_; }
  Interpolation interpolation() const { return interpolation_; }

  /// The value and its first and second time derivatives at `t`. Any output
  /// may be null. Does not allocate when the outputs have size dim().
  void Evaluate(double t, Eigen::VectorXd* value, Eigen::VectorXd* rate = nullptr,
                Eigen::VectorXd* acceleration = nullptr) const;

 private:
  std::vector<double> times_;
  std::vector<Eigen::VectorXd> values_;
  std::vector<Eigen::VectorXd> slopes_;  // pchip: derivative at each waypoint
  Interpolation interpolation_{Interpolation::kLinear};
  int dim_{0};
};

}  // namespace apverify::analysis
