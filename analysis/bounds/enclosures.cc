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

Sample SampleAt(const BoxTerms& terms, const Eigen::VectorXd& q) {
  Sample s;
  s.ok = terms.EvaluatePoint(q, &s.values, &s.estimates);
  if (!s.ok) s.values.assign(terms.num_objectives(), 0);
  return s;
}

// Evaluates a node: its centre as a sample, its box's bounds, and each dof's
// split score: the active quantities' change across the box along that dof
// (from samples at its quarter points), relative to their best samples, plus
// a little of its relative width so that no dof is starved.
void Evaluate(const BoxTerms& terms, const std::vector<double>& root_width,
              const std::vector<double>& best, Node* node, Sample* centre) {
  const int n = terms.num_dofs();
  Eigen::VectorXd q(n);
  for (int k = 0; k < n; ++k) q[k] = 0.5 * (node->lo[k] + node->hi[k]);
  *centre = SampleAt(terms, q);
  terms.EvaluateBox(node->lo.data(), node->hi.data(), node->active, centre->estimates,
                    &node->upper);
  node->score.assign(n, 0);
  for (int k = 0; k < n; ++k) {
    const double w = node->hi[k] - node->lo[k];
    if (!(w > 0)) continue;
    Eigen::VectorXd a = q, b = q;
    a[k] -= 0.25 * w;
    b[k] += 0.25 * w;
    const Sample sa = SampleAt(terms, a), sb = SampleAt(terms, b);
    double s = 0;
    for (int j = 0; j < terms.num_objectives(); ++j) {
      if (!node->active[j]) continue;
      const double scale = std::max(best[j], 1e-300);
      s += (std::abs(sb.values[j] - sa.values[j]) +
            std::abs(sa.values[j] + sb.values[j] - 2 * centre->values[j])) /
           scale;
    }
    node->score[k] = s + 1e-3 * w / root_width[k];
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
    ParallelFor(static_cast<long>(next.size()), threads,
                [&](long i) { Evaluate(terms, root_width, best, &next[i], &centres[i]); });
    out.boxes += static_cast<long>(next.size());
    for (const Sample& c : centres)
      for (int j = 0; j < nq; ++j) best[j] = std::max(best[j], c.values[j]);
    live = std::move(next);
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
