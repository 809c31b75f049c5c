#include "analysis/falsification/trajectory_resampler.h"

#include <limits>

namespace apverify::analysis {

TrajectoryResampler::TrajectoryResampler(const model::RobotModel& model)
    : model_(model),
      plant_(std::make_unique<FastPlant>(model, FastPlant::Method::kRkMerson, kAccuracy, 0.0)),
      data_(model.MakeData()),
      prox_(model.MakeProximity()) {
  const int n = model.num_dofs();
  gap_.setZero(n);
  zero_.setZero(n);
  qs_.setZero(n);
  vs_.setZero(n);
}

TrajectoryResampler::~TrajectoryResampler() = default;

bool TrajectoryResampler::Resample(const TickState& a, const TickState& b, bool held, int n) {
  const int dofs = model_.num_dofs();
  if (n < 1) n = 1;
  if (q_.rows() != dofs || q_.cols() < n) {
    q_.resize(dofs, n);
    v_.resize(dofs, n);
  }
  t_a_ = a.t;
  h_ = b.t - a.t;
  n_ = n;
  failure_.clear();
  gap_.setZero();
  if (!held) {
    // The cubic Hermite interpolant of (q, qdot) at both ends: q(s) =
    // h00 q_a + h10 h v_a + h01 q_b + h11 h v_b, s in [0, 1].
    for (int i = 0; i < n; ++i) {
      const double s = (i + 1) / static_cast<double>(n);
      const double s2 = s * s, s3 = s2 * s;
      const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s;
      const double h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
      q_.col(i) = h00 * a.q + (h10 * h_) * a.qdot + h01 * b.q + (h11 * h_) * b.qdot;
      const double d00 = 6 * s2 - 6 * s, d10 = 3 * s2 - 4 * s + 1;
      const double d01 = -6 * s2 + 6 * s, d11 = 3 * s2 - 2 * s;
      v_.col(i) = (d00 / h_) * a.q + d10 * a.qdot + (d01 / h_) * b.q + d11 * b.qdot;
    }
    return true;
  }
  plant_->Reset(a.t, a.q, a.qdot);
  for (int i = 0; i < n; ++i) {
    const double t = i + 1 == n ? b.t : time(i);
    if (!plant_->AdvanceTo(t, a.f_applied)) {
      failure_ = plant_->failure();
      return false;
    }
    q_.col(i) = plant_->q();
    v_.col(i) = plant_->qdot();
  }
  gap_ = q_.col(n - 1) - b.q;
  return true;
}

double TrajectoryResampler::DistanceAt(const Eigen::Ref<const Eigen::VectorXd>& q) {
  qs_ = q;
  model_.SetState(qs_, zero_, data_.get());
  // The closest pair only (a cutoff of -inf): the broad phase skips every
  // pair whose bound exceeds the best distance so far; d* is the same.
  model_.CalcProximity(data_.get(), -std::numeric_limits<double>::infinity(),
                       geometry::Backend::kFast, &prox_);
  return prox_.closest.distance;
}

void TrajectoryResampler::CalcAcceleration(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                                           const Eigen::VectorXd& f, Eigen::VectorXd* qddot) {
  plant_->CalcAcceleration(q, qdot, f, qddot);
}

}  // namespace apverify::analysis
