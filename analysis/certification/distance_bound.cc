// The continuous-time lower bound of d* between control ticks; the
// derivation, with its assumptions A0-A6, is docs/distance_bound.md.
#include "analysis/certification/distance_bound.h"
#include "analysis/certification/distance_bound_sample.h"

#include <algorithm>
#include <utility>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

namespace apverify::analysis {
namespace {

// The refinement doubles the samples of an interval up to this many
// sub-intervals (then the interval stays inconclusive).
constexpr int kMaxSubdivision = 1 << 12;

}  // namespace

const char* ToString(DistanceBoundStatus s) {
  switch (s) {
    case DistanceBoundStatus::kNotComputed: return "not computed";
    case DistanceBoundStatus::kPositive: return "positive";
    case DistanceBoundStatus::kInconclusive: return "inconclusive";
    case DistanceBoundStatus::kViolation: return "violation";
  }
  return "?";
}

bool ParseDistanceBoundStatus(const std::string& name, DistanceBoundStatus* s) {
  for (const DistanceBoundStatus v :
       {DistanceBoundStatus::kNotComputed, DistanceBoundStatus::kPositive,
        DistanceBoundStatus::kInconclusive, DistanceBoundStatus::kViolation})
    if (name == ToString(v)) return *s = v, true;
  return false;
}

ContinuousDistanceBound::ContinuousDistanceBound(const model::RobotModel& model,
                                                 const DistanceBoundOptions& options, bool held)
    : model_(model),
      options_(options),
      held_(held),
      data_(model.MakeData()),
      resampler_(model),
      n_(model.num_dofs()) {
  const model::RobotDescription& desc = model.description();
  const int nb = model.num_bodies();
  // Each body's dofs from the root down: walk the joints up from the body.
  std::vector<int> parent_joint(nb, -1);
  for (size_t j = 0; j < desc.joints.size(); ++j) {
    const int child = desc.FindBody(desc.joints[j].child);
    if (child >= 0) parent_joint[child] = static_cast<int>(j);
  }
  std::vector<int> dof_of_joint(desc.joints.size(), -1);
  for (int k = 0; k < n_; ++k) dof_of_joint[model.dofs()[k].joint] = k;
  chain_.resize(nb);
  chain_offset_.resize(nb);
  spheres_.resize(nb);
  sphere_offset_.resize(nb);
  int reach_size = 0, sphere_size = 0;
  for (int b = 0; b < nb; ++b) {
    int body = b;
    for (int guard = 0; guard <= nb && body >= 0 && parent_joint[body] >= 0; ++guard) {
      const int j = parent_joint[body];
      if (dof_of_joint[j] >= 0) chain_[b].push_back(dof_of_joint[j]);
      body = desc.FindBody(desc.joints[j].parent);
    }
    std::reverse(chain_[b].begin(), chain_[b].end());
    for (const geometry::ConvexPiece& p : desc.bodies[b].collision)
      spheres_[b].emplace_back(p.bounding_center(), p.bounding_radius());
    chain_offset_[b] = reach_size;
    reach_size += static_cast<int>(chain_[b].size());
    sphere_offset_[b] = sphere_size;
    sphere_size += static_cast<int>(spheres_[b].size());
  }
  for (const auto& [a, b] : model.collision_pairs()) {
    Pair p;
    p.a = a;
    p.b = b;
    const auto has = [](const std::vector<int>& v, int x) {
      return std::find(v.begin(), v.end(), x) != v.end();
    };
    for (size_t i = 0; i < chain_[a].size(); ++i)
      if (!has(chain_[b], chain_[a][i])) p.only_a.push_back(static_cast<int>(i));
    for (size_t i = 0; i < chain_[b].size(); ++i)
      if (!has(chain_[a], chain_[b][i])) p.only_b.push_back(static_cast<int>(i));
    pairs_.push_back(std::move(p));
  }
  axis_child_.resize(n_);
  for (int k = 0; k < n_; ++k) axis_child_[k] = desc.joints[model.dofs()[k].joint].axis.normalized();
  axis_W_.resize(n_);
  origin_W_.resize(n_);
  rmax_.resize(reach_size);
  const auto make = [reach_size, sphere_size, pairs = pairs_.size(), n = n_] {
    auto s = std::make_unique<Sample>();
    s->reach.resize(reach_size);
    s->centers.resize(sphere_size);
    s->lower.resize(pairs);
    s->acc_in.setZero(n);
    s->acc_out.setZero(n);
    return s;
  };
  make_sample_ = make;
  prev_ = make();
  cur_ = make();
  rates_ = make();
  rates_->state.q.setZero(n_);  // CalcDistanceRates assigns into it
  W_.setZero(n_);
  W_prev_.setZero(n_);
  A_.setZero(n_);
  A0_.setZero(n_);
  zero_.setZero(n_);
  M_.setIdentity(n_, n_);
  M_inv_.setIdentity(n_, n_);
  llt_.compute(M_);
  r_.sampled_min = INFINITY;
}

ContinuousDistanceBound::~ContinuousDistanceBound() = default;

void ContinuousDistanceBound::Kinematics(Sample* s) {
  model_.SetState(s->state.q, zero_, data_.get());
  for (int k = 0; k < n_; ++k) {
    const Eigen::Isometry3d& X = model_.body_pose(*data_, model_.dofs()[k].body);
    // The joint frame is the child's (model/description.h): its axis through
    // the child's origin.
    axis_W_[k] = X.linear() * axis_child_[k];
    origin_W_[k] = X.translation();
  }
  for (size_t b = 0; b < chain_.size(); ++b) {
    if (spheres_[b].empty()) continue;
    const Eigen::Isometry3d& X = model_.body_pose(*data_, static_cast<int>(b));
    for (size_t i = 0; i < spheres_[b].size(); ++i)
      s->centers[sphere_offset_[b] + i] = X * spheres_[b][i].first;
    for (size_t p = 0; p < chain_[b].size(); ++p) {
      const int k = chain_[b][p];
      double reach = 1;  // prismatic: every point moves at |qdot_k|
      if (model_.dofs()[k].type == model::JointType::kRevolute) {
        reach = 0;
        for (size_t i = 0; i < spheres_[b].size(); ++i) {
          const Eigen::Vector3d& c = s->centers[sphere_offset_[b] + i];
          reach = std::max(reach, (c - origin_W_[k]).cross(axis_W_[k]).norm() +
                                      spheres_[b][i].second);
        }
      }
      s->reach[chain_offset_[b] + p] = reach;
    }
  }
  // Each pair's distance is at least d* (the minimum over the pairs, eq. 5)
  // and at least its bounding spheres'.
  for (size_t p = 0; p < pairs_.size(); ++p) {
    const int a = pairs_[p].a, b = pairs_[p].b;
    double spheres = INFINITY;
    for (size_t i = 0; i < spheres_[a].size(); ++i)
      for (size_t j = 0; j < spheres_[b].size(); ++j)
        spheres = std::min(spheres, (s->centers[sphere_offset_[a] + i] -
                                     s->centers[sphere_offset_[b] + j]).norm() -
                                        spheres_[a][i].second - spheres_[b][j].second);
    s->lower[p] = std::max(s->d, spheres);
  }
}

double ContinuousDistanceBound::CalcReach(const Eigen::VectorXd& q, int body, int dof) {
  Sample& s = *cur_;
  s.state.q = q;
  s.d = 0;
  Kinematics(&s);
  for (size_t p = 0; p < chain_[body].size(); ++p)
    if (chain_[body][p] == dof) return s.reach[chain_offset_[body] + p];
  return 0;
}

void ContinuousDistanceBound::CalcDistanceRates(const Eigen::VectorXd& q, Eigen::VectorXd* G) {
  Sample& s = *rates_;
  s.state.q = q;
  s.d = 0;
  Kinematics(&s);
  G->setZero(n_);
  for (const Pair& p : pairs_) {
    for (const int i : p.only_a) {
      const int j = chain_[p.a][i];
      (*G)[j] = std::max((*G)[j], s.reach[chain_offset_[p.a] + i]);
    }
    for (const int i : p.only_b) {
      const int j = chain_[p.b][i];
      (*G)[j] = std::max((*G)[j], s.reach[chain_offset_[p.b] + i]);
    }
  }
}

double ContinuousDistanceBound::IntervalBound(const Sample& a, const Sample& b) {
  const double h = b.state.t - a.state.t;
  const double ends = std::min(a.d, b.d);
  if (!(h > 0)) return ends;
  m_inv_valid_ = false;
  last_assumed_ = !ProvenAccelerations(a, h);
  if (last_assumed_) {
    const double kappa = options_.acceleration_margin;
    // A3: |qddot_j| <= A_j over the interval; the mean acceleration is a
    // lower bound of its largest value, so it is never below that.
    for (int j = 0; j < n_; ++j) {
      const double mean = std::abs(b.state.qdot[j] - a.state.qdot[j]) / h;
      A_[j] = kappa * std::max({std::abs(a.acc_out[j]), std::abs(b.acc_in[j]), mean});
    }
    // A joint that may reach an end stop within the interval: the stop's
    // largest force through M^-1 at the interval's start (A3'). That force
    // grows with the speeds it allows, so W is iterated to a bound that
    // reproduces itself (then, by continuity, the speeds never pass it); an
    // interval where it does not settle bounds nothing.
    A0_ = A_;
    SpeedBounds(a, b, h);
    bool settled = !StopAccelerations(a, b, h);
    for (int it = 0; it < 30 && !settled; ++it) {
      W_prev_ = W_;
      SpeedBounds(a, b, h);
      if ((W_ - W_prev_).maxCoeff() <= 1e-9 * (1 + W_prev_.maxCoeff())) {
        W_ = W_ * (1 + 1e-6);
        W_.array() += 1e-12;
        W_prev_ = W_;
        StopAccelerations(a, b, h);
        SpeedBounds(a, b, h);
        settled = (W_.array() < W_prev_.array()).all();
        W_ = W_prev_;
        break;
      }
      StopAccelerations(a, b, h);
    }
    if (!settled) return -INFINITY;
    level_assumed_.push_back({a.state.t, b.state.t, A_});
  } else {
    SpeedBounds(a, b, h);  // the verified bound; no stop can act
  }
  // Per body, from the leaf up: the reach from each axis over the interval
  // (A1, A2): the mean of the ends' reaches plus half the displacement the
  // dofs below it can make.
  for (size_t body = 0; body < chain_.size(); ++body) {
    if (spheres_[body].empty()) continue;
    const int off = chain_offset_[body];
    double below = 0;  // sum of W_i rmax_i over the chain below
    for (int p = static_cast<int>(chain_[body].size()) - 1; p >= 0; --p) {
      const int j = chain_[body][p];
      double r = 1;
      if (model_.dofs()[j].type == model::JointType::kRevolute)
        r = (a.reach[off + p] + b.reach[off + p]) / 2 + h / 2 * below;
      rmax_[off + p] = r;
      below += W_[j] * r;
    }
  }
  double bound = INFINITY;
  for (size_t p = 0; p < pairs_.size(); ++p) {
    const Pair& pair = pairs_[p];
    // The pair's relative speed: only the dofs that move one body and not
    // the other (the shared ones move both rigidly).
    double S = 0;
    for (int i : pair.only_a) S += W_[chain_[pair.a][i]] * rmax_[chain_offset_[pair.a] + i];
    for (int i : pair.only_b) S += W_[chain_[pair.b][i]] * rmax_[chain_offset_[pair.b] + i];
    const double la = a.lower[p], lb = b.lower[p];
    // min over tau in [0, h] of max(la - S tau, lb - S (h - tau)).
    double L = 0;
    if (!(S > 0)) {
      L = std::max(la, lb);
    } else {
      const double tau = (la - lb + S * h) / (2 * S);
      L = tau <= 0 ? lb - S * h : tau >= h ? la - S * h : (la + lb - S * h) / 2;
    }
    bound = std::min(bound, L);
  }
  return std::min(bound, ends);
}

void ContinuousDistanceBound::NoteSample(double d, const Eigen::VectorXd& q, double t) {
  if (d < r_.sampled_min) {
    r_.sampled_min = d;
    r_.time_of_sampled_min = t;
    r_.q_at_sampled_min = q;
  }
  if (d <= 0 && std::isnan(r_.violation_time)) r_.violation_time = t;
}

double ContinuousDistanceBound::Refine(const Sample& a, const Sample& b, double tick_bound,
                                       bool* violation) {
  double best = tick_bound;
  for (int n = 2; n <= kMaxSubdivision; n *= 2) {
    if (r_.samples + (n - 1) > options_.refine_budget) return best;
    if (!resampler_.Resample(a.state, b.state, true, n)) return best;
    while (static_cast<int>(pool_.size()) < n - 1) pool_.push_back(make_sample_());
    for (int i = 0; i + 1 < n; ++i) {
      Sample& s = *pool_[i];
      s.state.t = resampler_.time(i);
      s.state.q = resampler_.q().col(i);
      s.state.qdot = resampler_.qdot().col(i);
      s.state.f_applied = a.state.f_applied;
      resampler_.CalcAcceleration(s.state.q, s.state.qdot, a.state.f_applied, &s.acc_in);
      s.acc_out = s.acc_in;
      s.d = resampler_.DistanceAt(s.state.q);
      ++r_.samples;
      NoteSample(s.d, s.state.q, s.state.t);
      if (!(s.d > 0)) {
        *violation = true;
        return std::min(best, s.d);
      }
      Kinematics(&s);
    }
    // A5: the re-integrated trajectory lies within its landing gap at b of
    // the recorded one; the gap as a displacement of a collision point.
    double gap = 0;
    const Eigen::VectorXd& dq = resampler_.end_gap();
    for (int j = 0; j < n_; ++j) {
      double reach = 0;
      for (size_t body = 0; body < chain_.size(); ++body)
        for (size_t p = 0; p < chain_[body].size(); ++p)
          if (chain_[body][p] == j) reach = std::max(reach, b.reach[chain_offset_[body] + p]);
      gap += std::abs(dq[j]) * reach;
    }
    r_.max_reintegration_gap = std::max(r_.max_reintegration_gap, gap);
    double refined = INFINITY;
    level_assumed_.clear();
    for (int i = 0; i < n; ++i) {
      const Sample& s0 = i == 0 ? a : *pool_[i - 1];
      const Sample& s1 = i + 1 == n ? b : *pool_[i];
      refined = std::min(refined, IntervalBound(s0, s1));
    }
    if (refined - gap > best) {
      best = refined - gap;
      assumed_ = level_assumed_;  // the bound now rests on this level's intervals
    }
    if (best > 0) return best;
  }
  return best;
}

void ContinuousDistanceBound::Observe(const TraceRow& row) {
  Observe(row.t, row.q, row.qdot, row.f_applied, row.diag.d_star);
}

void ContinuousDistanceBound::Observe(double t, const Eigen::VectorXd& q,
                                      const Eigen::VectorXd& qdot,
                                      const Eigen::VectorXd& f_applied, double d) {
  if (!held_) return;
  if (!(std::isfinite(d) || d == INFINITY) || !q.allFinite() || !qdot.allFinite() ||
      !f_applied.allFinite() || q.size() != n_) {
    // Nothing is bounded across a tick that is not finite.
    ++r_.non_finite_ticks;
    have_prev_ = false;
    return;
  }
  Sample& c = *cur_;
  c.state.t = t;
  c.state.q = q;
  c.state.qdot = qdot;
  c.state.f_applied = f_applied;
  c.d = d;
  resampler_.CalcAcceleration(q, qdot, f_applied, &c.acc_out);
  if (have_prev_) resampler_.CalcAcceleration(q, qdot, prev_->state.f_applied, &c.acc_in);
  else c.acc_in = c.acc_out;
  Kinematics(&c);
  NoteSample(d, q, t);
  if (have_prev_) {
    const Sample& p = *prev_;
    ++r_.intervals;
    level_assumed_.clear();
    double L = IntervalBound(p, c);
    assumed_ = level_assumed_;
    bound_ticks_ = std::min(bound_ticks_, L);
    if (L <= 0 && p.d > 0 && d > 0) {
      bool violation = false;
      if (options_.refine_budget > 0) {
        ++r_.refined_intervals;
        L = Refine(p, c, L, &violation);
      }
      if (L <= 0 && !violation) {
        if (r_.inconclusive_intervals++ == 0) {
          r_.inconclusive_from = p.state.t;
          r_.inconclusive_to = t;
        }
      }
    }
    if (assumed_.empty()) {
      ++r_.proven_intervals;
    } else {
      ++r_.assumed_intervals;
      CheckA3(p, c);
    }
    if (L < bound_) {
      bound_ = L;
      r_.time_of_bound = p.state.t;
    }
  }
  std::swap(prev_, cur_);
  have_prev_ = true;
}

DistanceBoundResult ContinuousDistanceBound::Finish() const {
  DistanceBoundResult r = r_;
  if (r.intervals > 0) {
    r.bound = bound_;
    r.bound_ticks = bound_ticks_;
  }
  if (r.sampled_min <= 0) r.status = DistanceBoundStatus::kViolation;
  else if (!held_ || r.intervals == 0) r.status = DistanceBoundStatus::kNotComputed;
  else if (r.non_finite_ticks > 0 || !(r.bound > 0) || r.a3_breaches > 0)
    r.status = DistanceBoundStatus::kInconclusive;  // a breached A3 shows nothing where it was used
  else r.status = DistanceBoundStatus::kPositive;
  // Across a tick that was not finite nothing is bounded.
  if (r.non_finite_ticks > 0) r.bound = NAN;
  return r;
}

}  // namespace apverify::analysis
