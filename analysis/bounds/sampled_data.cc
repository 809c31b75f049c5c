// The sampled-data precondition: the derivation and its assumptions are in
// docs/sampled_data.md; the labels below are that page's: S1-S7 its assumptions, B1-B3 its bounds.
#include "analysis/bounds/sampled_data.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "analysis/bounds/box_terms.h"
#include "model/interval.h"
#include "model/number_format.h"

namespace apverify::analysis {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kStep = 1e-6;        // central differences of g and J [rad or m]
constexpr int kMaxCornerDofs = 10;    // 2^10 corners at most
constexpr int kMaxSignDofs = 12;      // 2^12 sign patterns of the actuator box at most

struct BodyPoints {
  int body;
  std::vector<Eigen::Vector3d> p_B;  // every hull vertex of the body's pieces, body frame
};

// Per moving body with collision geometry: the largest vertex speed s_b
// (S2) and the largest Lipschitz constant of a vertex's Jacobian L_b.
struct BodyMaxima {
  double speed{0}, lipschitz{0}, accel{0};
};

}  // namespace

SampledDataMaxima SampleSampledDataMaxima(const model::RobotModel& model, double energy,
                                          uint64_t seed, int samples) {
  SampledDataMaxima m;
  m.energy = energy;
  const int n = model.num_dofs();
  std::vector<double> lo, hi;
  if (n == 0) {
    m.why_not = "the robot has no dofs";
    return m;
  }
  if (!bounds::JointBox(model, &lo, &hi, &m.why_not)) return m;
  // The configurations: the box's corners (few dofs), its centre, then
  // uniform samples from one seeded generator.
  std::vector<Eigen::VectorXd> configs;
  if (n <= kMaxCornerDofs)
    for (long c = 0; c < (1L << n); ++c) {
      Eigen::VectorXd q(n);
      for (int k = 0; k < n; ++k) q[k] = (c >> k) & 1 ? hi[k] : lo[k];
      configs.push_back(q);
    }
  Eigen::VectorXd centre(n);
  for (int k = 0; k < n; ++k) centre[k] = 0.5 * (lo[k] + hi[k]);
  configs.push_back(centre);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int s = 0; s < samples; ++s) {
    Eigen::VectorXd q(n);
    for (int k = 0; k < n; ++k) q[k] = lo[k] + u(rng) * (hi[k] - lo[k]);
    configs.push_back(q);
  }
  return MaximaOverConfigurations(model, energy, configs);
}

SampledDataMaxima MaximaOverConfigurations(const model::RobotModel& model, double energy,
                                           const std::vector<Eigen::VectorXd>& configs) {
  SampledDataMaxima m;
  m.energy = energy;
  const int n = model.num_dofs();
  if (n == 0) {
    m.why_not = "the robot has no dofs";
    return m;
  }
  std::vector<BodyPoints> bodies;
  for (int b = 0; b < model.num_bodies(); ++b) {
    if (model.is_base_body(b)) continue;
    BodyPoints bp{b, {}};
    for (const auto& piece : model.description().bodies[b].collision)
      for (const Eigen::Vector3d& v : piece.vertices()) bp.p_B.push_back(v);
    if (!bp.p_B.empty()) bodies.push_back(std::move(bp));
  }
  std::vector<BodyMaxima> body_max(model.num_bodies());
  const Eigen::VectorXd effort = model.effort_limits();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  auto data = model.MakeData();
  std::vector<std::unique_ptr<model::ModelData>> plus, minus;
  for (int i = 0; i < n; ++i) {
    plus.push_back(model.MakeData());
    minus.push_back(model.MakeData());
  }
  Eigen::VectorXd damping(n), c_jk;
  for (int k = 0; k < n; ++k) damping[k] = model.dofs()[k].damping;
  std::vector<Eigen::VectorXd> unit(n, Eigen::VectorXd::Zero(n));
  for (int k = 0; k < n; ++k) unit[k][k] = 1;
  Eigen::MatrixXd M, M_inv;
  Eigen::Matrix3Xd J, Jp, Jm;
  Eigen::VectorXd g, gp, gm, w;
  Eigen::MatrixXd dg(n, n);
  for (const Eigen::VectorXd& q : configs) {
    model.SetState(q, zero, data.get());
    model.CalcMassMatrix(*data, &M);
    model.CalcGravityCompensation(*data, &g);
    const Eigen::LLT<Eigen::MatrixXd> llt(M);
    M_inv = llt.solve(Eigen::MatrixXd::Identity(n, n));
    // The factor of the verified enclosures (analysis/bounds/box_terms.h):
    // M = K K^T with the dofs eliminated leaves first, K = P^T L' for
    // P M P^T = L' L'^T, P the reversal. C below depends on the factor.
    const Eigen::MatrixXd P = Eigen::MatrixXd::Identity(n, n).rowwise().reverse();
    const Eigen::LLT<Eigen::MatrixXd> llt_p(P * M * P.transpose());
    const Eigen::MatrixXd L_inv =
        llt_p.matrixL().solve(Eigen::MatrixXd::Identity(n, n)) * P;  // K^-1
    // S2: |qdot|_2 <= sqrt(2 E / lambda_min(M)) on the ellipsoid.
    const double lambda_min =
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M, Eigen::EigenvaluesOnly).eigenvalues()[0];
    m.v_q = std::max(m.v_q, std::sqrt(2 * energy / lambda_min));
    for (int i = 0; i < n; ++i) {
      Eigen::VectorXd qp = q, qm = q;
      qp[i] += kStep;
      qm[i] -= kStep;
      model.SetState(qp, zero, plus[i].get());
      model.SetState(qm, zero, minus[i].get());
      model.CalcGravityCompensation(*plus[i], &gp);
      model.CalcGravityCompensation(*minus[i], &gm);
      dg.col(i) = (gp - gm) / (2 * kStep);
    }
    m.g_lipschitz = std::max(m.g_lipschitz, dg.norm());
    // B2: the power of an actuator-limited command, max over the box's
    // vertices of sqrt(2 E w^T M^-1 w), w = f - g (a convex function of f).
    double power = 0;
    if (n <= kMaxSignDofs) {
      for (long c = 0; c < (1L << n); ++c) {
        w = -g;
        for (int k = 0; k < n; ++k) w[k] += (c >> k) & 1 ? effort[k] : -effort[k];
        power = std::max(power, std::sqrt(2 * energy * w.dot(M_inv * w)));
      }
    } else {
      for (int k = 0; k < n; ++k)
        power += (effort[k] + std::abs(g[k])) * std::sqrt(2 * energy * M_inv(k, k));
    }
    m.free_power = std::max(m.free_power, power);
    // S7: |M^-1/2 F| for F = f - g - c - D qdot, qdot on the ellipsoid:
    // W = P / sqrt(2E) for f - g over the box (the power bound's own form);
    // D qdot through |M^-1/2 D M^-1/2| sqrt(2E); and c below.
    const double W = power / std::sqrt(2 * energy);
    // With M = L L^T and qdot = L^-T z (|z|^2 = qdot^T M qdot <= 2E), each
    // component r of L^-1 c is the quadratic form z^T Q_r z, Q_r = sum_i
    // (L^-1)_ri L^-1 Gamma_i L^-T (Gamma_i the matrix of c_i, by polarization
    // of c(q, .) at unit rates), so |M^-1/2 c| <= 2E sqrt(sum_r |Q_r|_2^2).
    double C = 0;
    {
      std::vector<Eigen::VectorXd> c_unit(n);
      for (int j = 0; j < n; ++j) {
        model.SetState(q, unit[j], data.get());
        model.CalcBiasForces(*data, &c_unit[j]);
      }
      std::vector<Eigen::MatrixXd> gamma(n, Eigen::MatrixXd::Zero(n, n));  // per component i
      for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) gamma[i](j, j) = c_unit[j][i];
        for (int k = j + 1; k < n; ++k) {
          model.SetState(q, unit[j] + unit[k], data.get());
          model.CalcBiasForces(*data, &c_jk);
          for (int i = 0; i < n; ++i)
            gamma[i](j, k) = gamma[i](k, j) = (c_jk[i] - c_unit[j][i] - c_unit[k][i]) / 2;
        }
      }
      model.SetState(q, zero, data.get());
      std::vector<Eigen::MatrixXd> g_z(n);  // L^-1 Gamma_i L^-T
      for (int i = 0; i < n; ++i) g_z[i] = L_inv * gamma[i] * L_inv.transpose();
      double sum = 0;
      for (int r = 0; r < n; ++r) {
        Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(n, n);
        for (int i = 0; i < n; ++i) Q += L_inv(r, i) * g_z[i];  // K^-1 is not triangular here
        const Eigen::VectorXd ev =
            Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Q, Eigen::EigenvaluesOnly).eigenvalues();
        const double norm = std::max(std::abs(ev[0]), std::abs(ev[n - 1]));
        sum += norm * norm;
      }
      C = 2 * energy * std::sqrt(sum);
    }
    const double d_norm = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(
                              L_inv * damping.asDiagonal() * L_inv.transpose(),
                              Eigen::EigenvaluesOnly)
                              .eigenvalues()[n - 1];
    const double F = W + C + std::max(0.0, d_norm) * std::sqrt(2 * energy);
    // |qddot|_2 <= sqrt(lambda_max(M^-1)) |M^-1/2 F| = |M^-1/2 F| / sqrt(lambda_min).
    m.a_q = std::max(m.a_q, F / std::sqrt(lambda_min));
    // S2: a point's speed sqrt(2 E lambda_max(J M^-1 J^T)); over a convex
    // piece the largest is at a vertex.
    for (const BodyPoints& bp : bodies) {
      BodyMaxima& bm = body_max[bp.body];
      for (const Eigen::Vector3d& p_B : bp.p_B) {
        model.CalcPointJacobian(*data, bp.body, model.CalcPointPosition(*data, bp.body, p_B), &J);
        const Eigen::Matrix3d A = J * M_inv * J.transpose();
        const double lmax =
            Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(A, Eigen::EigenvaluesOnly)
                .eigenvalues()[2];
        bm.speed = std::max(bm.speed, std::sqrt(2 * energy * std::max(0.0, lmax)));
        bm.accel = std::max(bm.accel, std::sqrt(std::max(0.0, lmax)) * F);  // S7
        double l2 = 0;
        for (int i = 0; i < n; ++i) {
          model.CalcPointJacobian(*plus[i], bp.body,
                                  model.CalcPointPosition(*plus[i], bp.body, p_B), &Jp);
          model.CalcPointJacobian(*minus[i], bp.body,
                                  model.CalcPointPosition(*minus[i], bp.body, p_B), &Jm);
          l2 += ((Jp - Jm) / (2 * kStep)).squaredNorm();
        }
        bm.lipschitz = std::max(bm.lipschitz, std::sqrt(l2));
      }
    }
  }
  for (const auto& [a, b] : model.collision_pairs()) {
    const BodyMaxima& x = body_max[a];
    const BodyMaxima& y = body_max[b];
    m.v_d = std::max(m.v_d, x.speed + y.speed);
    m.jacobian_lipschitz = std::max(m.jacobian_lipschitz, x.lipschitz + y.lipschitz);
    m.v_d_sq = std::max(m.v_d_sq, x.speed * x.speed + y.speed * y.speed);
    m.a_d = std::max(m.a_d, x.accel + y.accel);
  }
  m.configurations = static_cast<int>(configs.size());
  m.computed = true;
  return m;
}

bool AllFinite(const SampledDataMaxima& m) {
  for (double v : {m.v_q, m.v_d, m.jacobian_lipschitz, m.g_lipschitz, m.a_d, m.a_q, m.free_power})
    if (!std::isfinite(v)) return false;
  return true;
}

SampledDataMaxima MaximaFromEnclosure(const bounds::ModelEnclosure& e,
                                      const model::RobotModel& model, bool sampled) {
  SampledDataMaxima m;
  m.energy = e.energy;
  m.why_not = e.why_not;
  if (!e.computed) return m;
  m.verified = !sampled;
  m.boxes = e.boxes;
  const auto value = [&](int j) {
    return sampled ? e.quantities[j].sampled : e.quantities[j].bound;
  };
  using T = bounds::BoxTerms;
  m.v_q = value(T::kVq);
  m.free_power = value(T::kPower);
  m.a_q = value(T::kAq);
  m.g_lipschitz = value(T::kGravityLipschitz);
  // Per body (description index): speed, acceleration, Lipschitz constant;
  // 0 for a body that does not move or has no collision geometry.
  std::vector<double> speed(model.num_bodies(), 0), accel(model.num_bodies(), 0),
      lip(model.num_bodies(), 0);
  for (size_t slot = 0; slot < e.collision_bodies.size(); ++slot) {
    const int b = e.collision_bodies[slot];
    const int base = T::kNumFixed + T::kNumPerBody * static_cast<int>(slot);
    speed[b] = value(base + T::kSpeed);
    accel[b] = value(base + T::kAccel);
    lip[b] = value(base + T::kJacobianLipschitz);
  }
  // The pairs' sums rounded upward (a verified bound stays one).
  using I = model::Interval;
  const auto up = [](const I& x) { return x.sup(); };
  for (const auto& [a, b] : model.collision_pairs()) {
    m.v_d = std::max(m.v_d, up(I(speed[a]) + I(speed[b])));
    m.jacobian_lipschitz = std::max(m.jacobian_lipschitz, up(I(lip[a]) + I(lip[b])));
    m.v_d_sq = std::max(m.v_d_sq, up(CGAL::square(I(speed[a])) + CGAL::square(I(speed[b]))));
    m.a_d = std::max(m.a_d, up(I(accel[a]) + I(accel[b])));
  }
  m.computed = true;
  return m;
}

namespace {

struct Peaks {
  double rise_above, from_below, from_transition, peak;
};

// The bound's arithmetic in intervals rounded outward (CGAL's Interval_nt):
// each figure below is the upper end of its enclosure, so the peak is an
// upper bound of the formula's exact value, not a rounded one.
Peaks PeaksAt(const SampledDataMaxima& m, Method method, const ApPlusParams& p, double rate) {
  using I = model::Interval;
  const I h = I(1) / I(rate);
  const I v_q(m.v_q), v_d(m.v_d), L_J(m.jacobian_lipschitz), a_d(m.a_d), a_q(m.a_q);
  const I alpha(p.alpha), E_max(p.E_A_max), E_trans(p.E_A_trans), Vc(p.VcHat());
  const I vq2h = v_q * v_q * h;
  // S7: how far the held Jacobians' rates J_k qdot(t) of a pair's two points
  // drift from J_k qdot_k within the period: |J_k qddot| <= A + L_J |q - q_k|
  // |qddot| per point, summed over the pair: Delta <= (a_d + L_J v_q h a_q) h.
  const I drift = (a_d + L_J * v_q * h * a_q) * h;
  // B2: from a tick at energy E0 under any actuator-limited command. The
  // speeds scale with sqrt(E) (T <= E_A), so dE/dt <= k sqrt(E) with
  // k = (P + alpha v_d) / sqrt(V_c_hat), and E(h) <= (sqrt(E0) + k h / 2)^2.
  const I k_s = (I(m.free_power) + alpha * v_d) / CGAL::sqrt(I(m.energy));
  const auto any_command = [&](const I& E0) {
    return CGAL::square(CGAL::sqrt(CGAL::max(I(0), E0)) + k_s * h / I(2));
  };
  // B1, per unit time: the held potential force, lambda_A omega_A alpha
  // ddot_k(t) with ddot_k(t_k) = x: omega_A(x) x <= 1 / (4 epsilon) (eq. 16),
  // plus alpha Delta; with omega_A held at 1 (and for the switching law, whose
  // f_A is not scaled), alpha (v_d + L_J v_q^2 h) instead. V_A's own change:
  // alpha v_d. The held damping: -kappa x.y <= kappa |y - x|^2 / 4 with
  // |y - x| <= Delta (eq. 17). Gravity held: L_g v_q^2 t.
  const bool omega_scaled = !p.hold_omega_one && method == Method::kApPlus;
  const I held_potential = omega_scaled ? I(1) / (I(4) * I(p.epsilon)) + drift : v_d + L_J * vq2h;
  I rise_above = h * alpha * (held_potential + v_d) + I(0.5) * I(m.g_lipschitz) * vq2h * h;
  if (p.enable_damping) rise_above += h * I(p.kappa) * drift * drift / I(4);
  const bool limited = p.enable_limiting && method == Method::kApPlus;
  // Without limiting f_o^L = f_o - g is any command, above E_A,max too.
  if (!p.enable_limiting) rise_above = CGAL::max(rise_above, any_command(Vc) - Vc);
  I from_below, from_transition;
  if (method == Method::kApPlusSwitch) {
    // Eq. 13: f = f_o below E_A,max, any command the actuators allow.
    from_below = any_command(E_max);
    from_transition = from_below;
  } else {
    from_below = any_command(E_trans);  // B2
    // B3: |f_o^L| <= lambda_E f_max in the transitional zone (eq. 18).
    from_transition = limited ? CGAL::max(E_max, E_trans + I(p.f_max) * v_q * h) + rise_above
                              : any_command(E_max);
  }
  const I peak = CGAL::max(from_below, from_transition) + rise_above;
  return {rise_above.sup(), from_below.sup(), from_transition.sup(), peak.sup()};
}

}  // namespace

SampledDataMaxima PreconditionMaxima(const bounds::ModelEnclosure& enclosure,
                                     const model::RobotModel& model, bool* fell_back) {
  SampledDataMaxima m = MaximaFromEnclosure(enclosure, model);
  const bool back = m.computed && !AllFinite(m);
  if (back) m = MaximaFromEnclosure(enclosure, model, true);
  if (fell_back != nullptr) *fell_back = back;
  return m;
}

SampledDataBound BoundSampledData(const SampledDataMaxima& m, Method method,
                                  const ApPlusParams& p, double rate, bool min_rate) {
  SampledDataBound b;
  b.rate = rate;
  b.period = rate > 0 ? 1 / rate : NAN;
  b.V_c_hat = p.VcHat();
  b.peak = b.rise = b.rise_above_ceiling = b.peak_from_below = b.peak_from_transition = NAN;
  if (!m.computed || !(rate > 0) || (method != Method::kApPlus && method != Method::kApPlusSwitch))
    return b;
  const Peaks k = PeaksAt(m, method, p, rate);
  b.rise_above_ceiling = k.rise_above;
  b.peak_from_below = k.from_below;
  b.peak_from_transition = k.from_transition;
  b.peak = k.peak;
  b.rise = k.peak - p.E_A_max;
  b.passes = k.peak < b.V_c_hat;
  if (!min_rate) return b;
  // The peak grows with h: bisect the rate on a log scale.
  const auto pass = [&](double r) { return PeaksAt(m, method, p, r).peak < b.V_c_hat; };
  double lo = 1e-2, hi = 1e7;
  if (!pass(hi)) {
    b.min_rate = std::numeric_limits<double>::infinity();
  } else if (pass(lo)) {
    b.min_rate = lo;
  } else {
    for (int i = 0; i < 80; ++i) {
      const double mid = std::sqrt(lo * hi);
      (pass(mid) ? hi : lo) = mid;
    }
    b.min_rate = hi;
  }
  return b;
}

std::string DescribeSampledData(const SampledDataMaxima& m, const SampledDataBound& b) {
  using model::FormatSignificant;
  if (!m.computed) return "sampled-data precondition not computed: " + m.why_not;
  if (std::isnan(b.peak)) return "sampled-data precondition: not applicable (no energy law)";
  std::string s = b.passes ? "" : "UNSAFE: ";
  s += "sampled-data precondition at " + FormatSignificant(b.rate, 6) + " Hz: E_A <= " +
       FormatSignificant(b.peak, 6) + " J " + (b.passes ? "<" : ">=") + " V_c_hat " +
       FormatSignificant(b.V_c_hat, 6) + " J (E_A,max + " + FormatSignificant(b.rise, 4) +
       " J within the periods around the crossing; passes from " +
       (std::isinf(b.min_rate) ? std::string("no rate") : FormatSignificant(b.min_rate, 4) + " Hz") +
       (m.verified ? "; maxima verified over the joint box, " + std::to_string(m.boxes) + " boxes)"
        : m.boxes > 0
            ? "; maxima over the enclosure's " + std::to_string(m.boxes) +
                  " sampled box centres: an estimate, not a proof)"
            : "; maxima over " + std::to_string(m.configurations) +
                  " sampled configurations: an estimate)");
  return s;
}

}  // namespace apverify::analysis
