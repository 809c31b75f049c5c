#include "analysis/falsification/falsifier.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <random>
#include <stdexcept>
#include <thread>

#include <nlopt.hpp>

#include "analysis/safety/safety_laws.h"

namespace apverify::analysis {

uint64_t SplitMix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

uint64_t DeriveSeed(uint64_t master, uint64_t index) {
  return SplitMix64(SplitMix64(master) ^ index);
}

namespace {

double MethodD0(const Scenario& s) {
  return s.method == Method::kAp ? s.params.ap.d0 : s.params.ap_plus.d0;
}

// A uniform decision vector from one seed.
Eigen::VectorXd UniformSample(int dim, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::VectorXd x(dim);
  for (int i = 0; i < dim; ++i) x[i] = u(rng);
  return x;
}

double DistanceAt(const model::RobotModel& model, model::ModelData* data, model::Proximity* prox,
                  const Eigen::VectorXd& q, const Eigen::VectorXd& zero, double cutoff) {
  model.SetState(q, zero, data);
  model.CalcProximity(data, cutoff, geometry::Backend::kFast, prox);
  return prox->closest.distance;
}

}  // namespace

InputMapping::InputMapping(const Scenario& scenario, const model::RobotModel& model,
                           const SearchSpace& space)
    : K_(space.control_points),
      N_(model.num_dofs()),
      P_(model.num_dofs()),
      interpolation_(space.interpolation),
      search_reference_(space.search_reference),
      search_start_(space.search_start) {
  if (!(scenario.duration > 0))
    throw std::invalid_argument("Scenario.duration = " + std::to_string(scenario.duration) +
                                " violates duration > 0");
  if (search_reference_) {
    if (!(space.reference_radius > 0 && std::isfinite(space.reference_radius)))
      throw std::invalid_argument("SearchSpace.reference_radius = " +
                                  std::to_string(space.reference_radius) +
                                  " violates reference_radius > 0");
    controller_ = scenario.controller;
    const Trajectory* ref = nullptr;
    if (controller_.type == ControllerSpec::Type::kTaskPd) ref = &controller_.task_pd.reference;
    if (controller_.type == ControllerSpec::Type::kJointPd) ref = &controller_.joint_pd.reference;
    if (!ref || ref->empty())
      throw std::invalid_argument(
          std::string("SearchSpace.search_reference needs a task_pd or joint_pd controller "
                      "with a reference; the scenario's controller is ") +
          ToString(controller_.type));
    K_ = static_cast<int>(ref->times().size());
    P_ = ref->dim();
    times_ = ref->times();
    interpolation_ = ref->interpolation();
    if (controller_.type == ControllerSpec::Type::kJointPd) {
      lower_ = model.lower_limits();
      upper_ = model.upper_limits();
    } else {  // the box spanned by the waypoints, widened by the radius
      lower_ = upper_ = ref->values().front();
      for (const auto& v : ref->values()) {
        lower_ = lower_.cwiseMin(v);
        upper_ = upper_.cwiseMax(v);
      }
      lower_.array() -= space.reference_radius;
      upper_.array() += space.reference_radius;
    }
  } else {
    if (K_ < 1)
      throw std::invalid_argument("SearchSpace.control_points = " + std::to_string(K_) +
                                  " violates control_points >= 1");
    if (!(space.effort_fraction > 0 && space.effort_fraction <= 1))
      throw std::invalid_argument("SearchSpace.effort_fraction = " +
                                  std::to_string(space.effort_fraction) +
                                  " violates 0 < effort_fraction <= 1");
    const Eigen::VectorXd effort = model.effort_limits();
    Eigen::VectorXd center = Eigen::VectorXd::Zero(N_);
    if (space.center_on_gravity && scenario.q0.size() == N_) {
      auto data = model.MakeData();
      model.SetState(scenario.q0, Eigen::VectorXd::Zero(N_), data.get());
      model.CalcGravityCompensation(*data, &center);
    }
    lower_.resize(N_);
    upper_.resize(N_);
    for (int i = 0; i < N_; ++i) {
      const double c = std::clamp(center[i], -effort[i], effort[i]);
      const double half = space.effort_fraction * effort[i];
      lower_[i] = std::max(-effort[i], c - half);
      upper_[i] = std::min(effort[i], c + half);
    }
    times_.resize(K_);
    for (int k = 0; k < K_; ++k)
      times_[k] = K_ == 1 ? 0.0 : scenario.duration * k / (K_ - 1);
  }
  q0_ = scenario.q0;
  qdot0_ = scenario.qdot0;
  if (search_start_) {
    // The safe start set is AP+'s: E_A <= E_A,max. AP's E_A (eq. 10) sums
    // another potential over the pairs and has no ceiling, so a start of this
    // set could break AP's bound at t = 0, a violation of nothing.
    if (scenario.method != Method::kApPlus && scenario.method != Method::kApPlusSwitch)
      throw std::invalid_argument(
          std::string("SearchSpace.search_start needs method ap+ or ap+switch (the safe start "
                      "set is E_A <= E_A,max); the scenario's method is ") +
          ToString(scenario.method));
    if (!(space.start_speed > 0 && space.start_speed <= 1))
      throw std::invalid_argument("SearchSpace.start_speed = " +
                                  std::to_string(space.start_speed) +
                                  " violates 0 < start_speed <= 1");
    q_lower_ = model.lower_limits();
    q_upper_ = model.upper_limits();
    start_speed_ = space.start_speed;
    const ApPlusParams& p = scenario.params.ap_plus;
    d0_ = p.d0;
    d_end_ = p.d_end;
    alpha_ = p.alpha;
    E_A_max_ = p.E_A_max;
  }
}

void InputMapping::CheckSize(const Eigen::VectorXd& x) const {
  if (x.size() != dim())
    throw std::invalid_argument("InputMapping: decision vector of size " +
                                std::to_string(x.size()) + ", expected " + std::to_string(dim()) +
                                " (control points * coordinates + start dims)");
}

std::vector<Eigen::VectorXd> InputMapping::ControlPoints(const Eigen::VectorXd& x) const {
  CheckSize(x);
  std::vector<Eigen::VectorXd> points(K_, Eigen::VectorXd(P_));
  for (int k = 0; k < K_; ++k)
    for (int i = 0; i < P_; ++i) {
      const double u = std::clamp(x[k * P_ + i], 0.0, 1.0);
      points[k][i] = lower_[i] + u * (upper_[i] - lower_[i]);
    }
  return points;
}

Trajectory InputMapping::Schedule(const Eigen::VectorXd& x) const {
  std::vector<Eigen::VectorXd> points = ControlPoints(x);
  std::vector<double> times = times_;
  if (K_ == 1 && !search_reference_) {  // a schedule needs increasing times: hold the value
    times.push_back(times_[0] + 1.0);
    points.push_back(points[0]);
  }
  return Trajectory(std::move(times), std::move(points), interpolation_);
}

std::unique_ptr<NominalController> InputMapping::MakeController(const Eigen::VectorXd& x) const {
  if (!search_reference_) return MakeTorqueScheduleController(Schedule(x));
  if (controller_.type == ControllerSpec::Type::kJointPd) {
    JointPdParams p = controller_.joint_pd;
    p.reference = Schedule(x);
    return MakeJointPdController(p);
  }
  TaskPdParams p = controller_.task_pd;
  p.reference = Schedule(x);
  return MakeTaskPdController(p, N_);
}

bool InputMapping::WithinBounds(const std::vector<Eigen::VectorXd>& points, double tol) const {
  if (static_cast<int>(points.size()) != K_) return false;
  for (const auto& p : points) {
    if (p.size() != P_) return false;
    for (int i = 0; i < P_; ++i) {
      const double slack = tol * (upper_[i] - lower_[i]);
      if (!(p[i] >= lower_[i] - slack && p[i] <= upper_[i] + slack)) return false;
    }
  }
  return true;
}

double InputMapping::StartState(const Eigen::VectorXd& x, const model::RobotModel& model,
                                model::ModelData* data, Eigen::VectorXd* q0,
                                Eigen::VectorXd* qdot0, std::string* why) const {
  if (!search_start_) {
    *q0 = q0_;
    *qdot0 = qdot0_;
    return 0;
  }
  CheckSize(x);
  const int o = input_dim();
  auto unit = [&](int j) { return std::clamp(x[o + j], 0.0, 1.0); };
  Eigen::VectorXd q(N_), u(N_);
  for (int i = 0; i < N_; ++i) {
    q[i] = q_lower_[i] + unit(i) * (q_upper_[i] - q_lower_[i]);
    u[i] = 2 * unit(N_ + i) - 1;
  }
  model.SetState(q, Eigen::VectorXd::Zero(N_), data);
  model::Proximity prox = model.MakeProximity();
  model.CalcProximity(data, 0.0, geometry::Backend::kFast, &prox);
  const double d = prox.closest.distance;
  const double V_A = ApPlusPotential(d, d0_, alpha_);  // eq. (14)
  double outside = 0;
  std::string rules;
  if (!(d > d_end_)) {
    outside += std::max(1e-9, (d_end_ - d) / d0_);
    rules += "d* = " + std::to_string(d) + " m <= d_end = " + std::to_string(d_end_) + " m";
  }
  if (!(V_A < E_A_max_)) {
    outside += std::max(1e-9, (V_A - E_A_max_) / E_A_max_);
    rules += std::string(rules.empty() ? "" : "; ") + "V_A = " + std::to_string(V_A) +
             " J >= E_A_max = " + std::to_string(E_A_max_) + " J";
  }
  *q0 = q;
  if (outside > 0) {
    *qdot0 = Eigen::VectorXd::Zero(N_);
    if (why) *why = rules;
    return outside;
  }
  // E_A = T + V_A <= E_A,max (eq. 10 with eq. 14): T = s * start_speed *
  // (E_A,max - V_A), shaved by 1e-12 so that round-off cannot cross it.
  Eigen::MatrixXd M;
  model.CalcMassMatrix(*data, &M);
  const double T = unit(2 * N_) * start_speed_ * (E_A_max_ - V_A) * (1 - 1e-12);
  const double uMu = u.dot(M * u);
  *qdot0 = uMu > 0 ? Eigen::VectorXd(u * std::sqrt(2 * T / uMu)) : Eigen::VectorXd::Zero(N_);
  return 0;
}

double RefineSegmentMinDistance(const model::RobotModel& model, model::ModelData* data,
                                const Eigen::VectorXd& q_a, double d_a,
                                const Eigen::VectorXd& q_b, double d_b, int steps,
                                Eigen::VectorXd* q_min) {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(q_a.size());
  model::Proximity prox = model.MakeProximity();
  const double cutoff = std::numeric_limits<double>::infinity();
  double best = d_a;
  double best_s = 0;
  if (d_b < best) best = d_b, best_s = 1;
  auto f = [&](double s) {
    const double d = DistanceAt(model, data, &prox, q_a + s * (q_b - q_a), zero, cutoff);
    if (d < best) best = d, best_s = s;
    return d;
  };
  const double r = (std::sqrt(5.0) - 1) / 2;  // 0.618
  double lo = 0, hi = 1;
  double s1 = hi - r * (hi - lo), s2 = lo + r * (hi - lo);
  double f1 = steps >= 1 ? f(s1) : INFINITY, f2 = steps >= 2 ? f(s2) : INFINITY;
  for (int i = 2; i < steps; ++i) {
    if (f1 <= f2) {
      hi = s2, s2 = s1, f2 = f1;
      s1 = hi - r * (hi - lo);
      f1 = f(s1);
    } else {
      lo = s1, s1 = s2, f1 = f2;
      s2 = lo + r * (hi - lo);
      f2 = f(s2);
    }
  }
  if (q_min) *q_min = q_a + best_s * (q_b - q_a);
  return best;
}

std::string Classify(double rho, const SimulationResult& result) {
  if (!(rho <= 0)) return "none";
  if (!result.completed) return "numerical";
  if (result.saturated) return "assumption";
  return "guarantee";
}

Evaluation EvaluateInput(const Scenario& scenario, const InputMapping& mapping,
                         const Eigen::VectorXd& x, const model::RobotModel* refine_model,
                         double max_wall_s, int refine_steps) {
  Evaluation ev;
  ev.x = x;
  auto controller = mapping.MakeController(x);
  const double d0 = MethodD0(scenario);
  Robustness& rb = ev.robustness;
  std::unique_ptr<model::ModelData> data;
  if (refine_model) data = refine_model->MakeData();
  if (!mapping.searches_start()) {
    ev.q0 = scenario.q0;
    ev.qdot0 = scenario.qdot0;
  } else {
    const model::RobotModel* m = refine_model ? refine_model : scenario.model.get();
    std::unique_ptr<model::ModelData> start_data = m->MakeData();
    std::string why;
    if (mapping.StartState(x, *m, start_data.get(), &ev.q0, &ev.qdot0, &why) > 0)
      throw std::invalid_argument("EvaluateInput: the start lies outside the safe start set: " +
                                  why);
  }

  // The last three ticks (k-2, k-1, k): a local minimum of d* at k-1 below
  // d0 has both of its segments refined.
  Eigen::VectorXd q_prev2, q_prev1, q_ref;
  double d_prev2 = INFINITY, d_prev1 = INFINITY, t_prev1 = 0;
  long seen = 0;
  auto note_distance = [&](double d, const Eigen::VectorXd& q, double t) {
    if (d < rb.min_distance) {
      rb.min_distance = d;
      rb.q_at_min_distance = q;
      rb.time_of_min = t;
    }
  };

  SimulationOptions options;
  options.record_trace = false;
  options.controller = controller.get();
  options.q0 = &ev.q0;
  options.qdot0 = &ev.qdot0;
  options.max_wall_s = max_wall_s;
  options.on_tick = [&](const TraceRow& row) {
    const double vc = row.diag.V_c_hat;
    if (std::isfinite(vc) && vc > 0 && std::isfinite(row.diag.E_A)) {
      rb.energy_margin = std::min(rb.energy_margin, (vc - row.diag.E_A) / vc);
      rb.max_energy = std::max(rb.max_energy, row.diag.E_A);
      rb.energy_bound = vc;
    }
    const double d = row.diag.d_star;
    rb.min_distance_ticks = std::min(rb.min_distance_ticks, d);
    note_distance(d, row.q, row.t);
    if (refine_model && seen >= 2 && d_prev1 < d0 && d_prev1 <= d_prev2 && d_prev1 <= d) {
      ++rb.refinements;
      const double da =
          RefineSegmentMinDistance(*refine_model, data.get(), q_prev2, d_prev2, q_prev1, d_prev1,
                                   refine_steps, &q_ref);
      note_distance(da, q_ref, t_prev1);
      const double db = RefineSegmentMinDistance(*refine_model, data.get(), q_prev1, d_prev1,
                                                 row.q, d, refine_steps, &q_ref);
      note_distance(db, q_ref, t_prev1);
    }
    std::swap(q_prev2, q_prev1);
    q_prev1 = row.q;
    d_prev2 = d_prev1;
    d_prev1 = d;
    t_prev1 = row.t;
    ++seen;
  };
  const SimulationResult r = Simulate(scenario, options);
  if (std::isfinite(rb.min_distance) && d0 > 0) rb.distance_margin = rb.min_distance / d0;
  else if (rb.min_distance <= 0) rb.distance_margin = rb.min_distance / d0;
  if (!std::isfinite(rb.energy_bound)) rb.energy_bound = r.energy_bound;
  rb.rho = std::min(rb.energy_margin, rb.distance_margin);
  ev.completed = r.completed;
  ev.saturated = r.saturated;
  ev.max_saturation_ratio = r.max_saturation_ratio;
  ev.failure = r.failure;
  ev.classification = Classify(rb.rho, r);
  return ev;
}

const std::vector<std::string>& FalsifierOptimizers() {
  static const std::vector<std::string> names{"crs2",  "isres", "direct-l",   "mlsl",
                                              "bobyqa", "sbplx", "neldermead", "random"};
  return names;
}

double ClopperPearsonUpper(long n, long k, double alpha) {
  if (n < 1) throw std::invalid_argument("ClopperPearsonUpper: n = " + std::to_string(n) +
                                         " violates n >= 1");
  if (k < 0) throw std::invalid_argument("ClopperPearsonUpper: k = " + std::to_string(k) +
                                         " violates k >= 0");
  if (!(alpha > 0 && alpha < 1))
    throw std::invalid_argument("ClopperPearsonUpper: alpha = " + std::to_string(alpha) +
                                " violates 0 < alpha < 1");
  if (k >= n) return 1.0;
  // P[Bin(n, p) <= k], decreasing in p.
  auto cdf = [&](double p) {
    if (p <= 0) return 1.0;
    if (p >= 1) return 0.0;
    double sum = 0;
    for (long i = 0; i <= k; ++i) {
      const double log_term = std::lgamma(n + 1.0) - std::lgamma(i + 1.0) -
                              std::lgamma(n - i + 1.0) + i * std::log(p) +
                              (n - i) * std::log1p(-p);
      sum += std::exp(log_term);
    }
    return sum;
  };
  double lo = 0, hi = 1;
  for (int it = 0; it < 200 && hi - lo > 1e-15; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (cdf(mid) > alpha) lo = mid;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}

namespace {

// The run to report: among violations the most severe class first (a real
// counterexample before a saturated one before a numerical failure), then
// the smaller rho.
int Severity(const Evaluation& e) {
  if (e.classification == "guarantee") return 0;
  if (e.classification == "assumption") return 1;
  return 2;
}
bool Better(const Evaluation& a, const Evaluation& b) {
  const bool va = a.robustness.rho <= 0, vb = b.robustness.rho <= 0;
  if (va && vb && Severity(a) != Severity(b)) return Severity(a) < Severity(b);
  return a.robustness.rho < b.robustness.rho;
}

// How many proposed starts outside the safe start set a run may meet before
// the set is taken to be out of the search's reach.
long MaxRejections(long budget) { return 1000 * std::max(budget, 10L); }

// The uniform samples of a run, in order: candidate j is
// UniformSample(dim, DeriveSeed(seed, j)); with a searched start those
// outside the safe start set are skipped and counted.
class UniformStream {
 public:
  UniformStream(const InputMapping& mapping, const model::RobotModel& model, uint64_t seed,
                long budget)
      : mapping_(mapping), model_(model), data_(model.MakeData()), seed_(seed),
        max_rejections_(MaxRejections(budget)) {}
  Eigen::VectorXd Next() {
    for (;;) {
      Eigen::VectorXd x = UniformSample(mapping_.dim(), DeriveSeed(seed_, next_++));
      if (!mapping_.searches_start() ||
          mapping_.StartState(x, model_, data_.get(), &q0_, &qdot0_) == 0)
        return x;
      if (++rejected_ > max_rejections_)
        throw std::invalid_argument(
            "search_start: no start inside the safe start set (d* > d_end, V_A < E_A_max "
            "within the joint limits) in " + std::to_string(rejected_) + " uniform draws");
    }
  }
  long rejected() const { return rejected_; }

 private:
  const InputMapping& mapping_;
  const model::RobotModel& model_;
  std::unique_ptr<model::ModelData> data_;
  uint64_t seed_, next_{0};
  long rejected_{0}, max_rejections_;
  Eigen::VectorXd q0_, qdot0_;
};

FalsifierResult RandomSearch(const Scenario& scenario, const InputMapping& mapping,
                             const FalsifierOptions& o) {
  const long n = o.budget;
  const int threads = std::max(1, o.threads);
  std::vector<Evaluation> results(n);
  std::vector<char> done(n, 0);
  // The samples are drawn serially (cheap: a start check at most), so that
  // sample i is the same with any number of threads.
  std::vector<Eigen::VectorXd> samples(n);
  std::vector<long> rejected_before(n);
  const model::RobotModel& model = *scenario.model;
  {
    UniformStream stream(mapping, model, o.seed, n);
    for (long i = 0; i < n; ++i) {
      samples[i] = stream.Next();
      rejected_before[i] = stream.rejected();
    }
  }
  std::atomic<long> next{0};
  // Without keep_going: the lowest violating index so far; samples above it
  // are not needed.
  std::atomic<long> stop_at{n};
  std::mutex progress_mutex;
  long finished = 0;
  double best_rho = INFINITY;
  auto worker = [&]() {
    for (;;) {
      const long i = next.fetch_add(1);
      if (i >= n || i > stop_at.load()) return;
      results[i] =
          EvaluateInput(scenario, mapping, samples[i], &model, o.max_wall_s, o.refine_steps);
      done[i] = 1;
      if (results[i].robustness.rho <= 0 && !o.keep_going) {
        long cur = stop_at.load();
        while (i < cur && !stop_at.compare_exchange_weak(cur, i)) {
        }
      }
      if (o.on_progress) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        ++finished;
        best_rho = std::min(best_rho, results[i].robustness.rho);
        o.on_progress(finished, best_rho);
      }
    }
  };
  if (threads == 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
  }
  // Reduce in index order (up to the first violation unless keep_going):
  // independent of the thread count.
  FalsifierResult out;
  const long last = std::min(n - 1, stop_at.load());
  for (long i = 0; i <= last; ++i) {
    if (!done[i]) throw std::logic_error("RandomSearch: sample " + std::to_string(i) + " missing");
    ++out.simulations;
    if (!results[i].completed) {
      ++out.numerical_failures;
      if (results[i].robustness.rho > 0) ++out.uniform_incomplete;
    }
    if (out.best_index < 0 || Better(results[i], out.best)) {
      out.best = results[i];
      out.best_index = i;
    }
    if (results[i].robustness.rho <= 0) {
      ++out.violations;
      if (out.first_violation_simulations < 0) out.first_violation_simulations = i + 1;
    }
  }
  out.uniform_samples = out.simulations;
  out.uniform_violations = out.violations;
  out.rejected_starts = rejected_before[last];
  out.falsified = out.violations > 0;
  out.classification = out.falsified ? out.best.classification : "none";
  // Stopping at the first violation biases the count; the bound is only
  // reported for an unbiased sample.
  if (out.uniform_samples > 0 && (o.keep_going || !out.falsified))
    out.violation_probability_upper = ClopperPearsonUpper(
        out.uniform_samples, out.uniform_violations + out.uniform_incomplete);
  return out;
}

nlopt::algorithm AlgorithmOf(const std::string& name) {
  if (name == "crs2") return nlopt::GN_CRS2_LM;
  if (name == "isres") return nlopt::GN_ISRES;
  if (name == "direct-l") return nlopt::GN_DIRECT_L;
  if (name == "mlsl") return nlopt::G_MLSL_LDS;
  if (name == "bobyqa") return nlopt::LN_BOBYQA;
  if (name == "sbplx") return nlopt::LN_SBPLX;
  return nlopt::LN_NELDERMEAD;
}

FalsifierResult NloptSearch(const Scenario& scenario, const InputMapping& mapping,
                            const FalsifierOptions& o) {
  const model::RobotModel& model = *scenario.model;
  const int n = mapping.dim();
  FalsifierResult out;
  auto stop = [&] { return out.simulations >= o.budget || (!o.keep_going && out.violations > 0); };
  // One simulation, folded into the result.
  // Returns what NLopt minimizes: rho, shaped by the saturation if asked.
  auto evaluate = [&](const Eigen::VectorXd& x, bool uniform) -> double {
    Evaluation ev = EvaluateInput(scenario, mapping, x, &model, o.max_wall_s, o.refine_steps);
    const long index = out.simulations++;
    if (!ev.completed) ++out.numerical_failures;
    const double rho = ev.robustness.rho;
    const double shaped =
        rho - o.saturation_weight * std::max(0.0, ev.max_saturation_ratio - 1.0);
    if (uniform) ++out.uniform_samples;
    if (uniform && !ev.completed && rho > 0) ++out.uniform_incomplete;
    if (rho <= 0) {
      ++out.violations;
      if (uniform) ++out.uniform_violations;
      if (out.first_violation_simulations < 0) out.first_violation_simulations = out.simulations;
    }
    if (out.best_index < 0 || Better(ev, out.best)) {
      out.best = std::move(ev);
      out.best_index = index;
    }
    if (o.on_progress) o.on_progress(out.simulations, out.best.robustness.rho);
    return shaped;
  };
  // The optimizer's start: its value is known (the best init sample), so
  // NLopt's first evaluation there is not simulated again.
  Eigen::VectorXd known_x;
  double known_value = NAN;
  UniformStream stream(mapping, model, o.seed, o.budget);
  auto start_data = model.MakeData();
  Eigen::VectorXd q0_scratch, qdot0_scratch;
  const long max_rejections = MaxRejections(o.budget);
  bool rejections_exhausted = false;
  // A coarse run searches the constant schedules only (every control point
  // equal): y = [one control point, start dims], embedded into x.
  const int P = mapping.coordinates(), K = mapping.control_points();
  const int coarse_dim = P + mapping.start_dim();
  bool coarse = false;
  auto embed = [&](const double* y) {
    Eigen::VectorXd x(n);
    if (!coarse) {
      x = Eigen::Map<const Eigen::VectorXd>(y, n);
    } else {
      for (int k = 0; k < K; ++k) x.segment(k * P, P) = Eigen::Map<const Eigen::VectorXd>(y, P);
      x.tail(mapping.start_dim()) =
          Eigen::Map<const Eigen::VectorXd>(y + P, mapping.start_dim());
    }
    return Eigen::VectorXd(x.cwiseMax(0.0).cwiseMin(1.0));
  };
  auto objective = [&](const std::vector<double>& yv) -> double {
    if (stop()) throw nlopt::forced_stop();
    const Eigen::VectorXd x = embed(yv.data());
    // (within round-off: BOBYQA rescales its variables)
    if (known_x.size() == n && (x - known_x).cwiseAbs().maxCoeff() <= 1e-12)
      return std::isfinite(known_value) ? known_value : 1e3;
    if (mapping.searches_start()) {
      // Outside the safe start set: not simulated; worse than any run (rho <= 1).
      const double outside =
          mapping.StartState(x, model, start_data.get(), &q0_scratch, &qdot0_scratch);
      if (outside > 0) {
        if (++out.rejected_starts > max_rejections) {
          rejections_exhausted = true;
          throw nlopt::forced_stop();
        }
        return 1e4 + outside;  // worse than any run, failed runs (1e3) included
      }
    }
    const double value = evaluate(x, false);
    if (stop()) throw nlopt::forced_stop();
    // NLopt cannot use a NaN (a failed run without samples): worst value.
    return std::isfinite(value) ? value : 1e3;
  };
  using Objective = decltype(objective);
  auto trampoline = [](const std::vector<double>& xv, std::vector<double>& grad,
                       void* data) -> double { return (*static_cast<Objective*>(data))(xv); };

  const nlopt::algorithm algorithm = AlgorithmOf(o.optimizer);
  Eigen::VectorXd best_coarse;  // the coarse runs' best x, for the first fine run
  double best_coarse_rho = INFINITY, best_coarse_sat = 0;
  for (uint64_t restart = 0; !stop(); ++restart) {
    coarse = static_cast<long>(restart) < o.coarse_restarts && K > 1;
    const int m = coarse ? coarse_dim : n;
    // Fresh uniform samples first; the optimizer starts from the best. A
    // coarse run starts from a uniform point of its subspace instead.
    Eigen::VectorXd start;
    double start_value = INFINITY;
    for (long i = 0; i < o.init_samples && !coarse && !stop(); ++i) {
      const Eigen::VectorXd x = stream.Next();
      const double value = evaluate(x, true);
      if (start.size() == 0 || value < start_value || std::isnan(start_value))
        start = x, start_value = value;
    }
    // The first fine run refines the coarse runs' best (its value known),
    // unless an init sample is better.
    if (!coarse && best_coarse.size() == n) {
      const double coarse_value =
          best_coarse_rho - o.saturation_weight * std::max(0.0, best_coarse_sat - 1.0);
      if (start.size() == 0 || coarse_value < start_value) start = best_coarse, start_value = coarse_value;
      best_coarse.resize(0);
    }
    if (stop()) break;
    const uint64_t seed = DeriveSeed(o.seed, restart + (1ull << 32));  // apart from samples
    out.restart_seeds.push_back(seed);
    nlopt::srand(static_cast<unsigned long>(seed));
    nlopt::opt opt(algorithm, m);
    opt.set_lower_bounds(std::vector<double>(m, -o.box_margin));
    opt.set_upper_bounds(std::vector<double>(m, 1.0 + o.box_margin));
    opt.set_min_objective(trampoline, &objective);
    long maxeval = o.budget - out.simulations;
    if (o.restart_after > 0) maxeval = std::min(maxeval, o.restart_after);
    // NLopt counts its evaluation of the start, which is not simulated again.
    if (start.size() == n) ++maxeval;
    opt.set_maxeval(static_cast<int>(std::min<long>(maxeval, std::numeric_limits<int>::max())));
    if (o.initial_step > 0 && algorithm != nlopt::GN_DIRECT_L && algorithm != nlopt::GN_CRS2_LM &&
        algorithm != nlopt::GN_ISRES && algorithm != nlopt::G_MLSL_LDS)
      opt.set_initial_step(o.initial_step);
    // A shaped value <= 0 need not be a violation: stop() decides then.
    opt.set_stopval(o.keep_going || o.saturation_weight > 0 ? -HUGE_VAL : 0.0);
    opt.set_xtol_rel(1e-4);
    if (algorithm == nlopt::G_MLSL_LDS) {
      nlopt::opt local(nlopt::LN_BOBYQA, m);
      local.set_xtol_rel(1e-3);
      local.set_maxeval(std::max(2 * m + 2, 50));
      opt.set_local_optimizer(local);
    }
    Eigen::VectorXd x0e = start.size() == n ? start : UniformSample(m, seed);
    if (start.size() != n && mapping.searches_start()) {  // a start inside the safe set
      const Eigen::VectorXd s = stream.Next();
      x0e.tail(mapping.start_dim()) = s.tail(mapping.start_dim());
    }
    known_x = start;
    known_value = start_value;
    std::vector<double> x0(x0e.data(), x0e.data() + m);
    const long before = out.simulations;
    double f = 0;
    try {
      opt.optimize(x0, f);
    } catch (const nlopt::forced_stop&) {
    } catch (const nlopt::roundoff_limited&) {
    } catch (const std::invalid_argument& e) {  // NLOPT_INVALID_ARGS: a setting it rejects
      throw std::invalid_argument("optimizer " + o.optimizer + " rejected its settings " +
                                  "(initial_step = " + std::to_string(o.initial_step) +
                                  ", box_margin = " + std::to_string(o.box_margin) + "): " +
                                  e.what());
    } catch (const std::runtime_error&) {
      // NLOPT_FAILURE: counted, restarted from another point.
    }
    if (rejections_exhausted)
      throw std::invalid_argument(
          "search_start: " + std::to_string(out.rejected_starts) +
          " proposed starts outside the safe start set (d* > d_end, V_A < E_A_max); the "
          "optimizer keeps leaving it");
    if (coarse && (best_coarse.size() == 0 || out.best.robustness.rho < best_coarse_rho)) {
      best_coarse = out.best.x;  // the best so far, found by this or an earlier run
      best_coarse_rho = out.best.robustness.rho;
      best_coarse_sat = out.best.max_saturation_ratio;
    }
    // No progress: the next (finer) run may make some; a full run without
    // init samples would repeat itself.
    if (out.simulations == before && !coarse && o.init_samples == 0) break;
    // DIRECT ignores the start: a fine restart would repeat itself.
    if (algorithm == nlopt::GN_DIRECT_L && !coarse) break;
  }
  out.rejected_starts += stream.rejected();
  out.falsified = out.violations > 0;
  out.classification = out.falsified ? out.best.classification : "none";
  // The uniform part is unbiased unless a violation in it stopped the search.
  if (out.uniform_samples > 0 && (o.keep_going || out.uniform_violations == 0))
    out.violation_probability_upper = ClopperPearsonUpper(
        out.uniform_samples, out.uniform_violations + out.uniform_incomplete);
  return out;
}

}  // namespace

FalsifierResult Falsify(const Scenario& scenario, const FalsifierOptions& options) {
  const auto& names = FalsifierOptimizers();
  if (std::find(names.begin(), names.end(), options.optimizer) == names.end())
    throw std::invalid_argument("optimizer = " + options.optimizer +
                                " is not one of crs2, isres, direct-l, mlsl, bobyqa, sbplx, "
                                "neldermead, random");
  if (options.budget < 1)
    throw std::invalid_argument("budget = " + std::to_string(options.budget) +
                                " violates budget >= 1");
  const InputMapping mapping(scenario, *scenario.model, options.space);
  if (options.optimizer == "random") return RandomSearch(scenario, mapping, options);
  return NloptSearch(scenario, mapping, options);
}

Counterexample MakeCounterexample(const Scenario& scenario, const FalsifierOptions& options,
                                  const FalsifierResult& result) {
  const InputMapping mapping(scenario, *scenario.model, options.space);
  Counterexample c;
  c.scenario_path = scenario.source;
  c.scenario_name = scenario.name;
  c.method = ToString(scenario.method);
  c.params = scenario.params;
  c.duration = scenario.duration;
  c.control_rate = scenario.control_rate;
  c.integrator_accuracy = scenario.integrator.accuracy;
  c.integrator_type = ToString(scenario.integrator.type);
  c.optimizer = options.optimizer;
  c.seed = options.seed;
  c.budget = options.budget;
  c.simulation_index = result.best_index;
  c.space = options.space;
  // What was searched: a reference keeps the scenario's waypoint count and
  // interpolation, whatever the torque settings said.
  c.space.control_points = mapping.control_points();
  c.space.interpolation = mapping.interpolation();
  c.x = result.best.x;
  c.times = mapping.times();
  if (c.x.size() == mapping.dim()) c.torques = mapping.ControlPoints(c.x);
  c.lower = mapping.lower();
  c.upper = mapping.upper();
  c.q0 = result.best.q0;
  c.qdot0 = result.best.qdot0;
  c.expected_rho = result.best.robustness.rho;
  c.energy_margin = result.best.robustness.energy_margin;
  c.distance_margin = result.best.robustness.distance_margin;
  c.classification = result.best.classification;
  return c;
}

}  // namespace apverify::analysis
