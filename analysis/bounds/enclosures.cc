// The branch and bound of enclosures.h.
#include "analysis/bounds/enclosures.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

#include "analysis/bounds/box_terms.h"
#include "model/number_format.h"

namespace apverify::analysis::bounds {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxCornerDofs = 10;  // the joint box's corners sampled up to here
constexpr long kGiveUpBoxes = 20000;  // box evaluations before a hopeless enclosure stops
// The weight of a dof's relative width beside the samples' change along it
// in the split score (1: the UR5 in a joint box 0.5 rad wide converges in
// 11,439 boxes, where the samples alone left it unresolved past 32,767; the
// M545 takes 35,933 instead of 31,965).
constexpr double kWidthWeight = 1.0;  // box evaluations before a hopeless enclosure stops

struct Node {
  std::vector<double> lo, hi;
  std::vector<double> upper;   // per quantity
  std::vector<char> active;    // quantities still open in this box
  std::vector<double> score;   // per dof: how much splitting there may help
};

// Runs f(i) for i in [0, count) on `threads` threads; each i touches only
// its own results, so the outcome does not depend on the schedule.
template <class F>
void ParallelFor(long count, int threads, const F& f) {
  if (threads <= 1 || count < 2) {
    for (long i = 0; i < count; ++i) f(i);
    return;
  }
  std::atomic<long> next{0};
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t)
    pool.emplace_back([&] {
      for (long i = next++; i < count; i = next++) f(i);
    });
  for (auto& th : pool) th.join();
}

struct Sample {
  bool ok{false};
  std::vector<double> values;
  BoxTerms::Estimates estimates;
};

Sample SampleAt(const BoxTerms& terms, const Eigen::VectorXd& q, bool with_points = true) {
  Sample s;
  s.ok = terms.EvaluatePoint(q, &s.values, &s.estimates, with_points);
  if (!s.ok) s.values.assign(terms.num_objectives(), 0);
  return s;
}

// Evaluates a node: its centre as a sample, its box's bounds, and each dof's
// split score: the active quantities' change across the box along that dof
// (from samples at its quarter points), relative to their best samples, and
// its relative width (below).
void Evaluate(const BoxTerms& terms, const std::vector<double>& root_width,
              const std::vector<double>& best, Node* node, Sample* centre) {
  const int n = terms.num_dofs();
  Eigen::VectorXd q(n);
  for (int k = 0; k < n; ++k) q[k] = 0.5 * (node->lo[k] + node->hi[k]);
  *centre = SampleAt(terms, q);
  terms.EvaluateBox(node->lo.data(), node->hi.data(), node->active, centre->estimates,
                    &node->upper);
  node->score.assign(n, 0);
  // A box too wide to bound anything yet is scored without its bodies'
  // vertices (the dearest part of a sample on a meshed robot).
  const bool bounded = std::isfinite(node->upper[BoxTerms::kVq]);
  for (int k = 0; k < n; ++k) {
    const double w = node->hi[k] - node->lo[k];
    if (!(w > 0)) continue;
    Eigen::VectorXd a = q, b = q;
    a[k] -= 0.25 * w;
    b[k] += 0.25 * w;
    const Sample sa = SampleAt(terms, a, bounded), sb = SampleAt(terms, b, bounded);
    double s = 0;
    for (int j = 0; j < terms.num_objectives(); ++j) {
      if (!node->active[j] || (!bounded && j >= BoxTerms::kNumFixed)) continue;
      const double scale = std::max(best[j], 1e-300);
      s += (std::abs(sb.values[j] - sa.values[j]) +
            std::abs(sa.values[j] + sb.values[j] - 2 * centre->values[j])) /
           scale;
    }
    node->score[k] = s;
  }
  // Normalised, the samples' change along a dof and its relative width: a
  // dof is split where the quantities change most or where the box is
  // widest. The width counts because the interval evaluation's spread grows
  // with every wide angle, also one the samples barely see (a wrist's own
  // rotation, under which M changes little); a dof that changes nothing at
  // all (a slew about gravity) is never split. Unbounded (M not shown
  // positive definite): the widest of the dofs that change anything.
  double top = 0, widest = 0;
  for (int k = 0; k < n; ++k) {
    top = std::max(top, node->score[k]);
    if (node->score[k] > 0) widest = std::max(widest, (node->hi[k] - node->lo[k]) / root_width[k]);
  }
  for (int k = 0; k < n; ++k) {
    const double s = node->score[k];
    if (!(top > 0)) {  // nothing changes anywhere: the widest dof
      node->score[k] = (node->hi[k] - node->lo[k]) / root_width[k];
      continue;
    }
    if (!(s > 1e-12 * top)) {
      node->score[k] = 0;
      continue;
    }
    const double rel = (node->hi[k] - node->lo[k]) / root_width[k] / widest;
    node->score[k] = bounded ? s / top + kWidthWeight * rel : rel;
  }
}

}  // namespace

bool JointBox(const model::RobotModel& model, std::vector<double>* lower,
              std::vector<double>* upper, std::string* why) {
  const int n = model.num_dofs();
  lower->assign(n, 0);
  upper->assign(n, 0);
  for (int k = 0; k < n; ++k) {
    const model::Dof& d = model.dofs()[k];
    double a = d.lower, b = d.upper;
    const bool finite = std::isfinite(a) && std::isfinite(b) && a <= b;
    if (d.type == model::JointType::kRevolute && (!finite || b - a >= 2 * kPi)) {
      a = -kPi;
      b = kPi;
    } else if (!finite) {
      *why = "dof " + d.name + " has no finite range [" + model::FormatNumber(d.lower) + ", " +
             model::FormatNumber(d.upper) + "] to enclose";
      return false;
    }
    (*lower)[k] = a;
    (*upper)[k] = b;
  }
  return true;
}

std::string DescribeEnclosure(const ModelEnclosure& e) {
  if (!e.computed) return "enclosure not computed: " + e.why_not;
  std::string s = "the model's quantities enclosed over the whole joint box: " +
                  std::to_string(e.boxes) + " boxes in " + model::FormatSignificant(e.seconds, 3) +
                  " s, every bound at most " + model::FormatSignificant(100 * e.largest_gap, 3) +
                  " % above its largest sample";
  if (e.gave_up)
    s += " (stopped: after " + std::to_string(e.boxes) + " boxes most of the " +
         std::to_string(e.open_boxes) +
         " open ones were still too wide to show M positive definite; the quantities they "
         "hold are not bounded)";
  else if (e.open_boxes > 0)
    s += " (the box budget ran out with " + std::to_string(e.open_boxes) +
         " boxes open: their bounds stand, looser)";
  if (!e.cache_file.empty()) s += "; cached in " + e.cache_file;
  return s;
}

ModelEnclosure EncloseModel(const model::RobotModel& model, double energy,
                            const EnclosureOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  ModelEnclosure out;
  out.energy = energy;
  out.tolerance = options.tolerance;
  const int n = model.num_dofs();
  if (n == 0) {
    out.why_not = "the robot has no dofs";
    return out;
  }
  if (!JointBox(model, &out.lower, &out.upper, &out.why_not)) return out;
  const BoxTerms terms(model, energy);
  const int nq = terms.num_objectives();
  const int threads = options.threads > 0
                          ? options.threads
                          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  out.collision_bodies = terms.collision_bodies();
  std::vector<double> best(nq, 0), closed(nq, 0);
  std::vector<double> root_width(n);
  for (int k = 0; k < n; ++k) root_width[k] = std::max(out.upper[k] - out.lower[k], 1e-300);

  // First samples: the box's corners (few dofs) and its centre.
  if (n <= kMaxCornerDofs) {
    const long corners = 1L << n;
    std::vector<Sample> s(corners);
    ParallelFor(corners, threads, [&](long c) {
      Eigen::VectorXd q(n);
      for (int k = 0; k < n; ++k) q[k] = (c >> k) & 1 ? out.upper[k] : out.lower[k];
      s[c] = SampleAt(terms, q);
    });
    for (const Sample& x : s)
      for (int j = 0; j < nq; ++j) best[j] = std::max(best[j], x.values[j]);
  }
  std::vector<Node> live(1);
  live[0].lo = out.lower;
  live[0].hi = out.upper;
  live[0].upper.assign(nq, INFINITY);
  live[0].active.assign(nq, 1);
  {
    Sample c;
    Evaluate(terms, root_width, best, &live[0], &c);
    for (int j = 0; j < nq; ++j) best[j] = std::max(best[j], c.values[j]);
    out.boxes = 1;
  }
  std::vector<double> tol(nq, 10 * options.tolerance);
  tol[BoxTerms::kPower] = tol[BoxTerms::kVq] = options.tolerance;
  for (int b = 0; b < static_cast<int>(terms.collision_bodies().size()); ++b)
    tol[terms.BodyObjective(b, BoxTerms::kSpeed)] = 5 * options.tolerance;
  while (!live.empty()) {
    // Close what is done; split the rest along its best-scored dof.
    std::vector<Node> next;
    for (Node& node : live) {
      bool open = false;
      for (int j = 0; j < nq; ++j) {
        if (!node.active[j]) continue;
        if (node.upper[j] <= best[j] * (1 + tol[j]) + 1e-12 * (1 + best[j]))
          node.active[j] = 0;
        else
          open = true;
      }
      if (!open) {
        for (int j = 0; j < nq; ++j) closed[j] = std::max(closed[j], node.upper[j]);
        continue;
      }
      const int k = static_cast<int>(std::max_element(node.score.begin(), node.score.end()) -
                                     node.score.begin());
      const double mid = 0.5 * (node.lo[k] + node.hi[k]);
      Node a = node, b = std::move(node);
      a.hi[k] = mid;
      b.lo[k] = mid;
      next.push_back(std::move(a));
      next.push_back(std::move(b));
    }
    if (next.empty()) break;
    if (out.boxes + static_cast<long>(next.size()) > options.max_boxes) {
      // The budget is spent: the open boxes' (parents') bounds stand.
      for (size_t i = 0; i < next.size(); i += 2)
        for (int j = 0; j < nq; ++j) closed[j] = std::max(closed[j], next[i].upper[j]);
      out.open_boxes = static_cast<long>(next.size() / 2);
      break;
    }
    std::vector<Sample> centres(next.size());
    ParallelFor(static_cast<long>(next.size()), threads, [&](long i) {
      Evaluate(terms, root_width, best, &next[i], &centres[i]);
    });
    out.boxes += static_cast<long>(next.size());
    for (const Sample& c : centres)
      for (int j = 0; j < nq; ++j) best[j] = std::max(best[j], c.values[j]);
    live = std::move(next);
    // Past kGiveUpBoxes evaluations, a generation in which most boxes are
    // still too wide to show M positive definite will not resolve within
    // the budget: the enclosure stops there (its bounds infinite, said so).
    long unbounded = 0;
    for (const Node& node : live) unbounded += !std::isfinite(node.upper[BoxTerms::kVq]);
    if (out.boxes > kGiveUpBoxes && 2 * unbounded > static_cast<long>(live.size())) {
      for (const Node& node : live)
        for (int j = 0; j < nq; ++j) closed[j] = std::max(closed[j], node.upper[j]);
      out.open_boxes = static_cast<long>(live.size());
      out.gave_up = true;
      break;
    }
  }
  out.quantities.resize(nq);
  for (int j = 0; j < nq; ++j) {
    EnclosedQuantity& e = out.quantities[j];
    e.name = terms.ObjectiveName(j);
    e.sampled = best[j];
    e.bound = std::max(closed[j], best[j]);
    if (best[j] > 0) out.largest_gap = std::max(out.largest_gap, e.bound / best[j] - 1);
  }
  out.computed = true;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace apverify::analysis::bounds
