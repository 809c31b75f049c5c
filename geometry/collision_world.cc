#include "geometry/collision_world.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "geometry/geometry_internal.h"

namespace apverify::geometry {
namespace internal {

void FillPairResult(const PieceDistance& d, const Eigen::Isometry3d& X_WA,
                    const Eigen::Isometry3d& X_WB, PairResult* r) {
  r->distance = d.distance;
  r->signed_distance = d.signed_distance;
  r->p_WA = d.p_WA;
  r->p_WB = d.p_WB;
  r->p_AA = X_WA.inverse() * d.p_WA;
  r->p_BB = X_WB.inverse() * d.p_WB;
  const Eigen::Vector3d v = d.p_WA - d.p_WB;
  const double n = v.norm();
  r->e_BA_W = (d.distance > 0 && n > 0) ? Eigen::Vector3d(v / n) : Eigen::Vector3d::Zero();
  r->from_exact_fallback = d.from_exact_fallback;
}

}  // namespace internal

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Orders candidate piece distances: smaller distance first; among touching or
// overlapping pieces (distance 0) the deeper penetration first.
bool Better(const internal::PieceDistance& x, double best_distance, double best_signed) {
  if (x.distance != best_distance) return x.distance < best_distance;
  return x.signed_distance < best_signed;
}

}  // namespace

/// One pair of pieces to test: piece indices within the bodies and the index
/// of each piece in the world's flat piece list.
struct PiecePair {
  int piece_a, piece_b;
  int flat_a, flat_b;
};

struct CollisionWorld::Impl {
  std::vector<CollisionBody> bodies;
  std::vector<std::pair<int, int>> pairs;
  std::vector<int> body_piece_begin;       // flat index of a body's first piece
  std::vector<int> flat_body;              // body of each flat piece
  std::vector<const ConvexPiece*> flat_piece;
  std::vector<int> pair_begin;             // piece pairs of pair p: [pair_begin[p], pair_begin[p+1])
  std::vector<PiecePair> piece_pairs;
  int max_piece_pairs{0};
  std::vector<Eigen::Vector3d> body_center;  // body frame, contains all pieces' spheres
  std::vector<double> body_radius;

  void CheckPoses(const std::vector<Eigen::Isometry3d>& X_WB) const {
    if (X_WB.size() != bodies.size()) {
      throw std::invalid_argument("CollisionWorld: got " + std::to_string(X_WB.size()) +
                                  " body poses for " + std::to_string(bodies.size()) +
                                  " bodies");
    }
  }
  void CheckFinite(const std::vector<Eigen::Isometry3d>& X_WB) const {
    // x * 0 is (+-)0 for a finite x and NaN otherwise, so a sum of those is 0
    // iff every entry is finite: one vectorised sum per pose and one branch,
    // a search for the culprit only if there is one.
    double sum = 0;
    for (const Eigen::Isometry3d& X : X_WB) sum += (X.matrix().array() * 0.0).sum();
    if (sum == 0) return;
    for (std::size_t i = 0; i < X_WB.size(); ++i) {
      if (!X_WB[i].matrix().allFinite()) {
        std::ostringstream os;
        os << "CollisionWorld: pose X_WB[" << i << "] of body '" << bodies[i].name
           << "' is not finite:\n"
           << X_WB[i].matrix();
        throw std::invalid_argument(os.str());
      }
    }
  }
};

/// Scratch of one QueryResult: sized for one world on first use.
struct QueryResult::Scratch {
  const void* world{nullptr};  // the CollisionWorld::Impl it was sized for
  std::vector<Eigen::Vector3d> body_center_W;  // bounding-sphere centres of the bodies
  std::vector<Eigen::Vector3d> center_W;  // bounding-sphere centres of the flat pieces
  std::vector<double> piece_lb;           // lower bound of each piece pair [m]
  std::vector<double> pair_lb;            // lower bound of each pair from body spheres [m]
  std::vector<int> order;                 // candidate pairs by increasing lower bound
  std::vector<int> piece_order;           // each pair's piece pairs by lower bound
  internal::FastSolverPtr solver;
  std::string num, den;                   // exact tier's fraction of one piece pair
  // Carried from the last fast-tier query on this scratch: each body's pose
  // (its bounding sphere's centre and its rotation) and a lower bound of
  // each pair's distance there. A pair can come no closer than that bound
  // minus how far its two bodies' spheres moved since, so a pair whose
  // carried bound exceeds both the cutoff and the best distance so far is
  // skipped: it could neither be within the cutoff nor the closest.
  bool have_carried{false};
  std::vector<Eigen::Vector3d> prev_center_W;
  std::vector<Eigen::Matrix3d> prev_R;
  std::vector<double> body_move;   // per body, how far its sphere moved since [m]
  std::vector<double> carried_lb;  // per pair, at the last query [m]
  std::vector<double> carried;     // per pair, moved to this query [m]
  std::vector<double> evaluated_lb;  // per pair evaluated by this query, else NaN [m]
  // Per piece pair, the fast tier's warm start from its last separated
  // evaluation on this scratch (none yet: zero direction).
  std::vector<internal::GjkWarm> warm;
};

CollisionWorld::CollisionWorld(std::vector<CollisionBody> bodies,
                               std::vector<std::pair<int, int>> pairs)
    : impl_(std::make_unique<Impl>()) {
  Impl& w = *impl_;
  w.bodies = std::move(bodies);
  w.pairs = std::move(pairs);
  const int nb = static_cast<int>(w.bodies.size());
  for (std::size_t p = 0; p < w.pairs.size(); ++p) {
    const auto [a, b] = w.pairs[p];
    const std::string where = "CollisionWorld: pair " + std::to_string(p) + " (" +
                              std::to_string(a) + ", " + std::to_string(b) + ")";
    if (a < 0 || a >= nb || b < 0 || b >= nb) {
      throw std::invalid_argument(where + " names a body out of range [0, " +
                                  std::to_string(nb) + ")");
    }
    if (a == b) throw std::invalid_argument(where + " names body " + std::to_string(a) + " twice");
    for (int i : {a, b}) {
      if (w.bodies[i].pieces.empty()) {
        throw std::invalid_argument(where + ": body " + std::to_string(i) + " ('" +
                                    w.bodies[i].name + "') has no collision pieces");
      }
    }
  }
  for (int i = 0; i < nb; ++i) {
    w.body_piece_begin.push_back(static_cast<int>(w.flat_piece.size()));
    for (const ConvexPiece& piece : w.bodies[i].pieces) {
      w.flat_piece.push_back(&piece);
      w.flat_body.push_back(i);
    }
  }
  // A sphere around each body's piece spheres: centre at the mean of theirs.
  for (const CollisionBody& body : w.bodies) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const ConvexPiece& piece : body.pieces) c += piece.bounding_center();
    if (!body.pieces.empty()) c /= static_cast<double>(body.pieces.size());
    double r = 0;
    for (const ConvexPiece& piece : body.pieces) {
      r = std::max(r, (piece.bounding_center() - c).norm() + piece.bounding_radius());
    }
    w.body_center.push_back(c);
    w.body_radius.push_back(r * (1 + 4 * std::numeric_limits<double>::epsilon()));
  }
  for (const auto& [a, b] : w.pairs) {
    w.pair_begin.push_back(static_cast<int>(w.piece_pairs.size()));
    const int na = static_cast<int>(w.bodies[a].pieces.size());
    const int nb_pieces = static_cast<int>(w.bodies[b].pieces.size());
    for (int i = 0; i < na; ++i) {
      for (int j = 0; j < nb_pieces; ++j) {
        w.piece_pairs.push_back(
            {i, j, w.body_piece_begin[a] + i, w.body_piece_begin[b] + j});
      }
    }
    w.max_piece_pairs = std::max(w.max_piece_pairs, na * nb_pieces);
  }
  w.pair_begin.push_back(static_cast<int>(w.piece_pairs.size()));
}

CollisionWorld::~CollisionWorld() = default;
CollisionWorld::CollisionWorld(CollisionWorld&&) noexcept = default;
CollisionWorld& CollisionWorld::operator=(CollisionWorld&&) noexcept = default;

int CollisionWorld::num_bodies() const { return static_cast<int>(impl_->bodies.size()); }

const CollisionBody& CollisionWorld::body(int i) const {
  if (i < 0 || i >= num_bodies()) {
    throw std::invalid_argument("CollisionWorld::body: index " + std::to_string(i) +
                                " out of range [0, " + std::to_string(num_bodies()) + ")");
  }
  return impl_->bodies[i];
}

const std::vector<std::pair<int, int>>& CollisionWorld::pairs() const { return impl_->pairs; }

namespace {

// Narrow phase of one piece pair by the given tier; `warm` is the fast
// tier's warm start of the piece pair (may be null).
void NarrowPhase(const ConvexPiece& a, const Eigen::Isometry3d& X_WA, const ConvexPiece& b,
                 const Eigen::Isometry3d& X_WB, Backend backend, QueryResult::Scratch* s,
                 internal::PieceDistance* d, internal::GjkWarm* warm = nullptr);

}  // namespace

void CollisionWorld::Query(const std::vector<Eigen::Isometry3d>& X_WB, double cutoff,
                           Backend backend, QueryResult* out) const {
  const Impl& w = *impl_;
  if (out == nullptr) throw std::invalid_argument("CollisionWorld::Query: out is null");
  w.CheckPoses(X_WB);
  if (w.pairs.empty()) throw std::invalid_argument("CollisionWorld::Query: the world has no pairs");
  if (std::isnan(cutoff)) throw std::invalid_argument("CollisionWorld::Query: cutoff is NaN");
  w.CheckFinite(X_WB);

  // Size the scratch on first use (or for a different world).
  if (!out->scratch || out->scratch->world != &w ||
      out->scratch->piece_lb.size() != w.piece_pairs.size() ||
      out->scratch->center_W.size() != w.flat_piece.size() ||
      out->scratch->body_center_W.size() != w.bodies.size()) {
    auto s = std::make_shared<QueryResult::Scratch>();
    s->world = &w;
    s->body_center_W.resize(w.bodies.size());
    s->center_W.resize(w.flat_piece.size());
    s->piece_lb.resize(w.piece_pairs.size());
    s->pair_lb.resize(w.pairs.size());
    s->order.reserve(w.pairs.size());
    s->piece_order.resize(w.piece_pairs.size());
    s->prev_center_W.resize(w.bodies.size());
    s->prev_R.resize(w.bodies.size());
    s->body_move.resize(w.bodies.size());
    s->carried_lb.resize(w.pairs.size());
    s->carried.resize(w.pairs.size());
    s->evaluated_lb.resize(w.pairs.size());
    s->warm.assign(w.piece_pairs.size(), internal::GjkWarm{});
    s->solver = internal::MakeFastSolver();
    out->scratch = std::move(s);
  }
  out->within.reserve(w.pairs.size());
  QueryResult::Scratch& s = *out->scratch;
  internal::SetPenetrationDepth(s.solver.get(), out->penetration_depth);

  // Broad phase, level 1: a sphere around each body (its pieces' spheres),
  // its centre moved with the body, bounds every pair's distance from below.
  for (std::size_t i = 0; i < w.bodies.size(); ++i) {
    s.body_center_W[i] = X_WB[i] * w.body_center[i];
  }
  const int np = static_cast<int>(w.pairs.size());
  int first = 0;
  double first_lb = kInf;  // s.pair_lb[first], kept out of memory
  for (int p = 0; p < np; ++p) {
    const auto [a, b] = w.pairs[p];
    const double lb =
        (s.body_center_W[a] - s.body_center_W[b]).norm() - w.body_radius[a] - w.body_radius[b];
    s.pair_lb[p] = lb;
    if (p == 0 || lb < first_lb) {
      first = p;
      first_lb = lb;
    }
  }
  for (std::size_t k = 0; k < w.flat_piece.size(); ++k) {
    s.center_W[k] = X_WB[w.flat_body[k]] * w.flat_piece[k]->bounding_center();
  }
  // The carried bounds, moved to these poses: a point of body i's sphere
  // (centre c, radius r) moves by at most |X c - X' c| + |R - R'|_F r, and a
  // pair's distance falls by at most its two bodies' moves. Fast tier only
  // (the exact tier's callers ask for every pair's exact value).
  const bool carry = backend == Backend::kFast;
  const bool use_carried = carry && s.have_carried;
  if (use_carried) {
    for (std::size_t i = 0; i < w.bodies.size(); ++i) {
      // A body that has not moved (the fixed base's) moves by exactly 0,
      // without the two square roots.
      const double dc = (s.body_center_W[i] - s.prev_center_W[i]).squaredNorm();
      const double dR = (X_WB[i].linear() - s.prev_R[i]).squaredNorm();
      s.body_move[i] =
          dc == 0 && dR == 0 ? 0.0 : std::sqrt(dc) + std::sqrt(dR) * w.body_radius[i];
    }
    for (int p = 0; p < np; ++p) {
      const auto [a, b] = w.pairs[p];
      s.carried[p] = s.carried_lb[p] - s.body_move[a] - s.body_move[b];
    }
  }
  for (int p = 0; p < np; ++p) s.evaluated_lb[p] = NAN;

  out->within.clear();
  out->narrow_phase_calls = 0;
  out->warm_answers = 0;
  out->support_calls = 0;
  double best = kInf, best_signed = kInf;
  bool have_best = false;
  internal::PieceDistance d, pair_d;

  // The distance of pair p, unless the bounds show it can neither be within
  // the cutoff nor improve d*. A piece pair's bound never exceeds its
  // distance, so piece pairs are tried nearest bound first, and stop once the
  // bound exceeds the pair's best so far, or both the cutoff and d*.
  // Level 2: a sphere around each piece. Bounds of pair p's piece pairs,
  // sorted into s.piece_order[pair_begin[p]...]; returns their minimum.
  auto piece_bounds = [&](int p) {
    const int begin = w.pair_begin[p], n = w.pair_begin[p + 1] - begin;
    int* order = &s.piece_order[begin];
    for (int i = 0; i < n; ++i) {
      const int k = begin + i;
      const PiecePair& pp = w.piece_pairs[k];
      s.piece_lb[k] = (s.center_W[pp.flat_a] - s.center_W[pp.flat_b]).norm() -
                      w.flat_piece[pp.flat_a]->bounding_radius() -
                      w.flat_piece[pp.flat_b]->bounding_radius();
      int j = i;  // insertion sort by bound (n <= 16)
      while (j > 0 && s.piece_lb[order[j - 1]] > s.piece_lb[k]) {
        order[j] = order[j - 1];
        --j;
      }
      order[j] = k;
    }
    return s.piece_lb[order[0]];
  };

  auto evaluate_pair = [&](int p) {
    const auto [a, b] = w.pairs[p];
    const int begin = w.pair_begin[p], n = w.pair_begin[p + 1] - begin;
    const int* order = &s.piece_order[begin];
    double pair_best = kInf, pair_signed = kInf;
    int pair_k = -1;
    std::string pair_num, pair_den;  // stay empty (no allocation) on the fast tier
    double rest_lb = kInf;  // the smallest bound of the piece pairs not evaluated
    for (int i = 0; i < n; ++i) {
      const int k = order[i];
      const double lb = s.piece_lb[k];
      if (lb > pair_best || (lb > cutoff && lb > best)) {
        rest_lb = lb;
        break;
      }
      const PiecePair& pp = w.piece_pairs[k];
      NarrowPhase(*w.flat_piece[pp.flat_a], X_WB[a], *w.flat_piece[pp.flat_b], X_WB[b], backend,
                  &s, &d, out->warm_start ? &s.warm[k] : nullptr);
      ++out->narrow_phase_calls;
      out->support_calls += d.support_calls;
      if (d.from_warm_start) ++out->warm_answers;
      if (pair_k < 0 || Better(d, pair_best, pair_signed)) {
        pair_best = d.distance;
        pair_signed = d.signed_distance;
        pair_k = k;
        pair_d = d;
        if (backend == Backend::kExact) {
          pair_num.swap(s.num);
          pair_den.swap(s.den);
        }
      }
    }
    if (pair_k < 0) return;
    // The pair's distance is at least its best piece pair's, up to the fast
    // tier's duality gap (at most 1e-10 m, else the exact tier answered), and
    // at least the bound of the piece pairs left out; none in contact.
    s.evaluated_lb[p] = pair_signed > 0 ? std::min(pair_best - 1e-10, rest_lb) : -kInf;
    const bool is_within = pair_best <= cutoff;
    const bool is_best = !have_best || Better(pair_d, best, best_signed);
    if (!is_within && !is_best) return;
    PairResult* r = is_within ? &out->within.emplace_back() : &out->closest;
    r->pair = p;
    r->body_a = a;
    r->body_b = b;
    r->piece_a = w.piece_pairs[pair_k].piece_a;
    r->piece_b = w.piece_pairs[pair_k].piece_b;
    internal::FillPairResult(pair_d, X_WB[a], X_WB[b], r);
    r->exact_sq_numerator = std::move(pair_num);
    r->exact_sq_denominator = std::move(pair_den);
    if (is_best) {
      best = pair_best;
      best_signed = pair_signed;
      have_best = true;
      if (is_within) out->closest = *r;  // copy-assignment reuses the strings' storage
    }
  };

  // The pair of the nearest body spheres first: its distance bounds d* from
  // above, so only pairs whose body bound is below that or the cutoff remain.
  // Those are taken in the order of their (tighter) piece bounds.
  piece_bounds(first);
  evaluate_pair(first);
  const double threshold = std::max(cutoff, best);
  s.order.clear();
  for (int p = 0; p < np; ++p) {
    if (p != first && s.pair_lb[p] <= threshold) {
      s.pair_lb[p] = std::max(s.pair_lb[p], piece_bounds(p));
      s.order.push_back(p);
    }
  }
  std::sort(s.order.begin(), s.order.end(),
            [&s](int x, int y) { return s.pair_lb[x] < s.pair_lb[y]; });
  for (int p : s.order) {
    // Bounds increase and d* only decreases: no later pair can matter.
    if (s.pair_lb[p] > cutoff && s.pair_lb[p] > best) break;
    // Its carried bound shows it can matter neither: its distance would be
    // above best, so the result is the same without it (bit for bit without
    // the warm start; with it, the pair's warm direction is not renewed).
    if (use_carried && s.carried[p] > cutoff && s.carried[p] > best) continue;
    evaluate_pair(p);
  }
  // Carry this query's bounds to the next one: an evaluated pair's own, else
  // the better of the moved carried bound and this query's sphere bound;
  // 1e-9 m below, for the rounding of the moves and the bounds.
  if (carry) {
    for (int p = 0; p < np; ++p) {
      double lb = s.evaluated_lb[p];
      if (std::isnan(lb)) lb = use_carried ? std::max(s.carried[p], s.pair_lb[p]) : s.pair_lb[p];
      s.carried_lb[p] = lb - 1e-9;
    }
    for (std::size_t i = 0; i < w.bodies.size(); ++i) {
      s.prev_center_W[i] = s.body_center_W[i];
      s.prev_R[i] = X_WB[i].linear();
    }
  }
  s.have_carried = carry;
  // Report `within` in pair order, independent of the broad phase's order.
  std::sort(out->within.begin(), out->within.end(),
            [](const PairResult& x, const PairResult& y) { return x.pair < y.pair; });
}

PairResult CollisionWorld::QueryPair(int pair, const std::vector<Eigen::Isometry3d>& X_WB,
                                     Backend backend) const {
  const Impl& w = *impl_;
  if (pair < 0 || pair >= static_cast<int>(w.pairs.size())) {
    throw std::invalid_argument("CollisionWorld::QueryPair: pair " + std::to_string(pair) +
                                " out of range [0, " + std::to_string(w.pairs.size()) + ")");
  }
  w.CheckPoses(X_WB);
  w.CheckFinite(X_WB);
  QueryResult::Scratch s;
  s.solver = internal::MakeFastSolver();
  internal::SetPenetrationDepth(s.solver.get(), false);
  const auto [a, b] = w.pairs[pair];
  PairResult r;
  r.pair = pair;
  r.body_a = a;
  r.body_b = b;
  internal::PieceDistance d, best_d;
  int best_k = -1;
  for (int k = w.pair_begin[pair]; k < w.pair_begin[pair + 1]; ++k) {
    const PiecePair& pp = w.piece_pairs[k];
    NarrowPhase(*w.flat_piece[pp.flat_a], X_WB[a], *w.flat_piece[pp.flat_b], X_WB[b], backend,
                &s, &d);
    if (best_k < 0 || Better(d, best_d.distance, best_d.signed_distance)) {
      best_d = d;
      best_k = k;
      r.exact_sq_numerator.swap(s.num);
      r.exact_sq_denominator.swap(s.den);
    }
  }
  r.piece_a = w.piece_pairs[best_k].piece_a;
  r.piece_b = w.piece_pairs[best_k].piece_b;
  internal::FillPairResult(best_d, X_WB[a], X_WB[b], &r);
  return r;
}

namespace {

void NarrowPhase(const ConvexPiece& a, const Eigen::Isometry3d& X_WA, const ConvexPiece& b,
                 const Eigen::Isometry3d& X_WB, Backend backend, QueryResult::Scratch* s,
                 internal::PieceDistance* d, internal::GjkWarm* warm) {
  if (backend == Backend::kFast) {
    internal::FastDistance(a, X_WA, b, X_WB, s->solver.get(), d, warm);
  } else {
    internal::ExactDistance(a, X_WA, b, X_WB, d, &s->num, &s->den);
  }
}

PairResult SinglePair(const ConvexPiece& a, const Eigen::Isometry3d& X_WA, const ConvexPiece& b,
                      const Eigen::Isometry3d& X_WB, Backend backend) {
  QueryResult::Scratch s;
  if (backend == Backend::kFast) s.solver = internal::MakeFastSolver();
  internal::PieceDistance d;
  NarrowPhase(a, X_WA, b, X_WB, backend, &s, &d);
  PairResult r;
  r.piece_a = 0;
  r.piece_b = 0;
  internal::FillPairResult(d, X_WA, X_WB, &r);
  r.exact_sq_numerator = std::move(s.num);
  r.exact_sq_denominator = std::move(s.den);
  return r;
}

}  // namespace

PairResult FastPieceDistance(const ConvexPiece& a, const Eigen::Isometry3d& X_WA,
                             const ConvexPiece& b, const Eigen::Isometry3d& X_WB) {
  return SinglePair(a, X_WA, b, X_WB, Backend::kFast);
}

PairResult ExactPieceDistance(const ConvexPiece& a, const Eigen::Isometry3d& X_WA,
                              const ConvexPiece& b, const Eigen::Isometry3d& X_WB) {
  return SinglePair(a, X_WA, b, X_WB, Backend::kExact);
}

}  // namespace apverify::geometry
