#include "analysis/simulation/plant.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace apverify::analysis {
namespace {

// RK4's step when the scenario leaves max_step to the integrator [s].
constexpr double kRk4DefaultStep = 1e-3;
constexpr long kMaxAttemptsPerInterval = 1000000;  // Merson attempts per AdvanceTo

// RMS of e_i / max(1, |y0_i|, |y1_i|): relative error with a unit floor [rad,
// m, rad/s, m/s], as Simbody's integrators weigh q and u.
double WeightedRms(const Eigen::VectorXd& e, const Eigen::VectorXd& y0, const Eigen::VectorXd& y1) {
  double sum = 0;
  for (int i = 0; i < e.size(); ++i) {
    const double scale = std::max({1.0, std::abs(y0[i]), std::abs(y1[i])});
    const double x = e[i] / scale;
    sum += x * x;
  }
  return std::sqrt(sum / std::max<Eigen::Index>(1, e.size()));
}

}  // namespace

FastPlant::FastPlant(const model::RobotModel& model, Method method, double accuracy,
                     double max_step)
    : model_(model), data_(model.MakeData()), method_(method), accuracy_(accuracy),
      max_step_(max_step) {
  if (!(accuracy > 0 && accuracy < 1))
    throw std::invalid_argument("FastPlant: accuracy = " + std::to_string(accuracy) +
                                "; must be > 0 and < 1");
  if (!(max_step >= 0) || !std::isfinite(max_step))
    throw std::invalid_argument("FastPlant: max_step = " + std::to_string(max_step) +
                                "; must be >= 0");
  const int n = model.num_dofs();
  for (Eigen::VectorXd* v : {&q_, &v_, &q1_, &v1_, &qs_, &vs_, &rhs_, &acc_}) v->setZero(n);
  damping_.resize(n);
  for (int i = 0; i < n; ++i) damping_[i] = model.dofs()[i].damping;
  kq_.setZero(n, 5);
  kv_.setZero(n, 5);
  ldlt_.Resize(n);
}

FastPlant::~FastPlant() = default;

void FastPlant::Reset(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot) {
  const int n = model_.num_dofs();
  if (q.size() != n || qdot.size() != n)
    throw std::invalid_argument("FastPlant::Reset: q has " + std::to_string(q.size()) +
                                " and qdot " + std::to_string(qdot.size()) +
                                " entries; the model has " + std::to_string(n) + " dofs");
  t_ = t;
  q_ = q;
  v_ = qdot;
  h_next_ = 0;
  stage0_valid_ = false;
  failure_.clear();
}

void FastPlant::CalcAcceleration(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                                 const Eigen::VectorXd& f, Eigen::VectorXd* qddot) {
  ++evaluations_;
  // M qddot + c + g = f - D qdot + f_stop, by the recursive algorithms.
  AppliedForces(q, qdot, f);
  model_.CalcForwardDynamics(q, qdot, rhs_, data_.get(), qddot);
}

void FastPlant::AppliedForces(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                              const Eigen::VectorXd& f) {
  // f - D qdot + f_stop, the end stops as the Simbody plant's
  // MobilityLinearStop (0 within range).
  for (int k = 0; k < rhs_.size(); ++k)
    rhs_[k] = (f[k] - damping_[k] * qdot[k]) + model_.CalcStopForce(k, q[k], qdot[k]);
}

bool FastPlant::Solve(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                      const Eigen::VectorXd& f, const Eigen::MatrixXd& M,
                      const Eigen::VectorXd& g, const Eigen::VectorXd& c, Eigen::VectorXd* qddot) {
  // M qddot = f - c - g - D qdot + f_stop; M is symmetric positive definite.
  if (!ldlt_.Compute(M)) return false;
  ++evaluations_;
  AppliedForces(q, qdot, f);
  rhs_ -= c + g;
  ldlt_.Solve(rhs_, qddot);
  return true;
}

// Stage i: the derivative of (q, qdot) at the stage state (qs_, vs_).
void FastPlant::Stage(int i, const Eigen::VectorXd& f) {
  kq_.col(i) = vs_;
  CalcAcceleration(qs_, vs_, f, &acc_);
  kv_.col(i) = acc_;
}

double FastPlant::AttemptStep(double h, const Eigen::VectorXd& f,
                              const model::ModelData* reference) {
  ++steps_attempted_;
  // The stages' angles lie within the step's motion of q_: their sines and
  // cosines by angle addition from q_'s (the same to a few ulp).
  if (reference)
    model_.SetAngleReference(*reference, data_.get());
  else
    model_.SetAngleReference(q_, data_.get());
  struct Clear {
    const model::RobotModel& model;
    model::ModelData* data;
    ~Clear() { model.ClearAngleReference(data); }
  } clear{model_, data_.get()};
  // The first stage depends on the start state and f alone: a rejected
  // attempt's serves the next attempt from the same state.
  if (!stage0_valid_) {
    qs_ = q_;
    vs_ = v_;
    Stage(0, f);
    stage0_valid_ = true;
  }
  if (method_ == Method::kRk4) {
    // Classic RK4: k1 at t, k2 and k3 at t + h/2, k4 at t + h.
    qs_ = q_ + (h / 2) * kq_.col(0);
    vs_ = v_ + (h / 2) * kv_.col(0);
    Stage(1, f);
    qs_ = q_ + (h / 2) * kq_.col(1);
    vs_ = v_ + (h / 2) * kv_.col(1);
    Stage(2, f);
    qs_ = q_ + h * kq_.col(2);
    vs_ = v_ + h * kv_.col(2);
    Stage(3, f);
    q1_ = q_ + (h / 6) * (kq_.col(0) + 2 * kq_.col(1) + 2 * kq_.col(2) + kq_.col(3));
    v1_ = v_ + (h / 6) * (kv_.col(0) + 2 * kv_.col(1) + 2 * kv_.col(2) + kv_.col(3));
    return 0;
  }
  // Merson's 4(3) pair: k1 at t, k2 and k3 at t + h/3, k4 at t + h/2, k5 at
  // t + h; the fourth-order solution y + h/6 (k1 + 4 k4 + k5), and the error
  // estimate h/30 (2 k1 - 9 k3 + 8 k4 - k5) (a fifth of the difference from
  // the third-order solution y + h/2 (k1 - 3 k3 + 4 k4)). Plain loops over
  // q and qdot alike, each entry's operations in the order written (as
  // Eigen's expressions evaluate them), without the expressions' per-call
  // overhead on a handful of entries.
  const int n = static_cast<int>(q_.size());
  const double* k[2][5];
  for (int i = 0; i < 5; ++i) {
    k[0][i] = kq_.col(i).data();
    k[1][i] = kv_.col(i).data();
  }
  const double* y[2] = {q_.data(), v_.data()};
  double* __restrict ys[2] = {qs_.data(), vs_.data()};  // apart from y and the stages
  double* __restrict y1[2] = {q1_.data(), v1_.data()};
  const double h3 = h / 3, h6 = h / 6, h8 = h / 8, h2 = h / 2, h30 = h / 30;
  for (int s = 0; s < 2; ++s)
    for (int i = 0; i < n; ++i) ys[s][i] = y[s][i] + h3 * k[s][0][i];
  Stage(1, f);
  for (int s = 0; s < 2; ++s)
    for (int i = 0; i < n; ++i) ys[s][i] = y[s][i] + h6 * (k[s][0][i] + k[s][1][i]);
  Stage(2, f);
  for (int s = 0; s < 2; ++s)
    for (int i = 0; i < n; ++i) ys[s][i] = y[s][i] + h8 * (k[s][0][i] + 3 * k[s][2][i]);
  Stage(3, f);
  for (int s = 0; s < 2; ++s)
    for (int i = 0; i < n; ++i)
      ys[s][i] = y[s][i] + h2 * (k[s][0][i] - 3 * k[s][2][i] + 4 * k[s][3][i]);
  Stage(4, f);
  // The error estimates go to the stage buffers (the stages are spent).
  for (int s = 0; s < 2; ++s)
    for (int i = 0; i < n; ++i) {
      y1[s][i] = y[s][i] + h6 * (k[s][0][i] + 4 * k[s][3][i] + k[s][4][i]);
      ys[s][i] = h30 * (2 * k[s][0][i] - 9 * k[s][2][i] + 8 * k[s][3][i] - k[s][4][i]);
    }
  return std::max(WeightedRms(qs_, q_, q1_), WeightedRms(vs_, v_, v1_));
}

namespace {

bool SameBits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<size_t>(a.size())) == 0;
}

}  // namespace

double FastPlant::StepFactor(double err, double accuracy) {
  // 0.9 (acc/err)^(1/4) >= 5 once acc/err >= 953: below err = acc/1000
  // (acc/err > 999.99, so 0.9 (acc/err)^(1/4) > 5.06) the factor is at its
  // bound of 5, the value pow and the clamp give, without the pow (the
  // common case on a fine step).
  if (err < 1e-3 * accuracy) return 5.0;
  return std::clamp(0.9 * std::pow(accuracy / err, 0.25), 0.1, 5.0);
}

bool FastPlant::AdvanceTo(double t_end, const Eigen::VectorXd& f, const StateTerms* terms) {
  if (f.size() != q_.size())
    throw std::invalid_argument("FastPlant::AdvanceTo: f has " + std::to_string(f.size()) +
                                " entries; the model has " + std::to_string(q_.size()) + " dofs");
  const double tiny = 1e-12 * std::max(1.0, std::abs(t_end));
  if (!(t_end >= t_ - tiny))
    throw std::invalid_argument("FastPlant::AdvanceTo: t_end = " + std::to_string(t_end) +
                                " s is before the plant's time " + std::to_string(t_) + " s");
  if (!f.allFinite()) {
    failure_ = "the generalized forces are not finite at t = " + std::to_string(t_) + " s";
    return false;
  }
  // A new interval may hold other forces: the first stage is computed anew,
  // from the caller's M, g and c if they are this very state's (a solve with
  // that M instead of the recursive algorithms: the same to round-off).
  stage0_valid_ = false;
  // The caller's data at q_, for the steps from q_ (null once q_ moves on).
  const model::ModelData* reference =
      terms && terms->data && SameBits(terms->data->q(), q_) ? terms->data : nullptr;
  if (terms && terms->q && terms->qdot && terms->M && terms->g && terms->c &&
      SameBits(*terms->q, q_) && SameBits(*terms->qdot, v_) && t_end - t_ > tiny) {
    kq_.col(0) = v_;
    if (Solve(q_, v_, f, *terms->M, *terms->g, *terms->c, &acc_)) {
      kv_.col(0) = acc_;
      stage0_valid_ = true;
    }
  }
  if (method_ == Method::kRk4) {
    const double span = t_end - t_;
    if (span <= tiny) return true;
    const double h_max = max_step_ > 0 ? max_step_ : kRk4DefaultStep;
    const long steps = std::max(1L, static_cast<long>(std::ceil(span / h_max - 1e-9)));
    const double h = span / static_cast<double>(steps);
    for (long k = 0; k < steps; ++k) {
      AttemptStep(h, f, reference);
      if (!q1_.allFinite() || !v1_.allFinite()) {
        failure_ = "the state is not finite after the step at t = " + std::to_string(t_) + " s";
        return false;
      }
      q_.swap(q1_);
      v_.swap(v1_);
      stage0_valid_ = false;
      reference = nullptr;  // q_ moved on
      ++steps_taken_;
      t_ = k + 1 == steps ? t_end : t_ + h;
    }
    t_ = t_end;
    return true;
  }
  // Error-controlled steps; the last one of the interval ends on t_end. The
  // predicted step size carries over from interval to interval.
  if (!(h_next_ > 0)) h_next_ = max_step_ > 0 ? max_step_ : std::max(t_end - t_, 1e-3);
  long attempts = 0;
  while (t_end - t_ > tiny) {
    // A step size that shrinks without underflowing could otherwise crawl
    // through one interval for hours.
    if (++attempts > kMaxAttemptsPerInterval) {
      failure_ = "more than " + std::to_string(kMaxAttemptsPerInterval) +
                 " step attempts between t = " + std::to_string(t_) + " s and t_end = " +
                 std::to_string(t_end) + " s";
      return false;
    }
    double h = h_next_;
    if (max_step_ > 0) h = std::min(h, max_step_);
    const double remaining = t_end - t_;
    // Stretch a step that would leave a sliver before t_end.
    const bool last = h >= remaining * (1 - 1e-9) || remaining - h < 1e-3 * h;
    if (last) h = remaining;
    const double err = AttemptStep(h, f, reference);
    const bool finite = q1_.allFinite() && v1_.allFinite() && std::isfinite(err);
    // Step size control: growth at most 5x and shrinking at most 10x.
    const double factor = finite ? StepFactor(err, accuracy_) : 0.1;
    if (finite && err <= accuracy_) {
      q_.swap(q1_);
      v_.swap(v1_);
      stage0_valid_ = false;
      reference = nullptr;  // q_ moved on
      ++steps_taken_;
      t_ = last ? t_end : t_ + h;
      // A step cut short at the tick does not shrink the prediction.
      h_next_ = std::max(h_next_ * (last && h < h_next_ ? 1.0 : 0.0), h * factor);
      if (max_step_ > 0) h_next_ = std::min(h_next_, max_step_);
    } else {
      h_next_ = h * factor;
      if (h_next_ < 1e-14 * std::max(1.0, std::abs(t_))) {
        failure_ = "step size underflow at t = " + std::to_string(t_) + " s (error norm " +
                   std::to_string(err) + " for accuracy " + std::to_string(accuracy_) + ")";
        return false;
      }
    }
  }
  t_ = t_end;
  return true;
}

}  // namespace apverify::analysis
