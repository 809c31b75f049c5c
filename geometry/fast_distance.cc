// Fast tier: FCL 0.7's libccd-based GJK (distance) and EPA (penetration depth)
// on fcl::Convexd shapes.
//
// Why GST_LIBCCD: FCL 0.7's GST_INDEP solver has no signed distance for
// Convex (shapeSignedDistance just runs the positive-distance GJK, and
// fcl::distance() then falls back to a contact-based workaround whose points
// are not on the surfaces), while GST_LIBCCD computes the signed distance with
// GJK + EPA and returns nearest points on the surfaces in the world frame.
// (Chosen from reading FCL 0.7's source.) The libccd results are checked
// against the exact tier in tests/geometry: on 1000 random separated pairs
// the distances agree to ~5e-16 m and the witnesses lie on the hulls.
//
// Heap use: fcl::distance() allocates on every call of Convex against Convex
// (measured: ~20 allocations per call on random hulls):
//  * fcl::distance() without a solver argument does `new NarrowPhaseSolver`;
//  * GJKInitializer<Convex>::createGJKObject does `new ccd_convex_t` for each
//    shape (2 per call);
//  * Convex::findExtremeVertex constructs a std::vector<int8_t> `visited` on
//    every support-function evaluation (2 per GJK iteration);
//  * EPA (overlapping hulls only) allocates its polytope.
// So we drive FCL's libccd GJK/EPA (libccd_extension::ccdGJKSignedDist, the
// function GJKSolver_libccd::shapeSignedDistance ends in) directly, with the
// GJK objects on the stack and our own allocation-free support function over
// the fcl::Convexd's vertices. Separated pairs then allocate nothing;
// overlapping pairs still allocate in EPA.
//
// Assertions: the Debian libfcl.so is built with assert() enabled, and
// FCL's EPA asserts (aborting the process, uncatchable) on some degenerate
// polytopes near contact: seen in tests with random overlapping hulls when
// calling through GJKSolver_libccd. Compiling the call here avoids that (our
// Release build has NDEBUG); FCL's own failure signals (exceptions, -1) are
// answered by the exact tier.
#include <cmath>
#include <cstring>
#include <exception>
#include <limits>
#include <memory>
#include <vector>

#include <fcl/geometry/shape/convex.h>
#include <fcl/narrowphase/detail/convexity_based_algorithm/gjk_libccd.h>
#include <fcl/narrowphase/distance.h>

#include "geometry/geometry_internal.h"

namespace apverify::geometry::internal {

struct FastGeometry {
  std::shared_ptr<const fcl::Convexd> convex;
};

struct FastSolver {
  unsigned long max_iterations{1000};
  // GJK also stops when an iteration improves the distance by less than
  // this [m] (no progress: rounding).
  double distance_tolerance{1e-15};
  // EPA stops when its bounds on the penetration depth are this close [m].
  double epa_tolerance{1e-10};
  // GJK stops when the distance is certified to within this [m] ...
  double gap_tolerance{1e-13};
  // ... and if it stalls with a larger gap than this [m], the exact tier answers.
  double max_gap{1e-10};
  // Overlapping hulls: whether EPA computes the penetration depth. libccd's
  // EPA loop has no iteration cap and can run for minutes on degenerate
  // polytopes, so the control loop does without it.
  bool penetration_depth{true};
};

namespace {
thread_local int fcl_call_depth = 0;
struct FclCallGuard {
  FclCallGuard() { ++fcl_call_depth; }
  ~FclCallGuard() { --fcl_call_depth; }
  FclCallGuard(const FclCallGuard&) = delete;
  FclCallGuard& operator=(const FclCallGuard&) = delete;
};
}  // namespace

bool InsideFclCall() { return fcl_call_depth > 0; }

namespace {

// A convex placed in the world, as the libccd support function sees it.
struct PlacedConvex {
  const std::vector<fcl::Vector3d>* vertices;  // in the convex's frame C
  Eigen::Matrix3d R_WC;
  Eigen::Vector3d p_WC;
  // GJK's first search direction, world (the first object's only).
  Eigen::Vector3d first_dir{Eigen::Vector3d::UnitX()};
  // Written by the support function: the vertex it returned last, and how
  // often it ran.
  mutable int last{0};
  mutable int calls{0};

  // Vertex i placed in the world, as the support function places it.
  void Place(int i, ccd_vec3_t* v) const {
    const Eigen::Vector3d p_WV = R_WC * (*vertices)[i] + p_WC;
    ccdVec3Set(v, p_WV.x(), p_WV.y(), p_WV.z());
  }
};

// The supports one FastDistance call made through Support(): each Minkowski
// point with its two vertices, so that GJK's final simplex can be kept as
// vertex pairs (GjkWarm).
struct SupportLog {
  static constexpr int kSize = 64;
  struct Entry {
    ccd_vec3_t v;
    int a, b;
  };
  Entry entries[kSize];
  int n{0};
  void Add(const ccd_vec3_t& v, int a, int b) {
    if (n < kSize) entries[n++] = {v, a, b};
  }
  // The entry of a simplex point (its bits), or null.
  const Entry* Find(const ccd_vec3_t& v) const {
    for (int k = n - 1; k >= 0; --k)
      if (std::memcmp(&entries[k].v, &v, sizeof v) == 0) return &entries[k];
    return nullptr;
  }
};

// libccd's first direction: the warm start's (libccd's own is +x).
void FirstDirection(const void* obj1, const void* /*obj2*/, ccd_vec3_t* dir) {
  const Eigen::Vector3d& d = static_cast<const PlacedConvex*>(obj1)->first_dir;
  ccdVec3Set(dir, d.x(), d.y(), d.z());
}

// libccd support function of a placed fcl::Convexd: the vertex farthest
// along the query direction. The same as FCL's supportConvex except that
// (1) the pose is a rotation matrix instead of a quaternion (cheaper), and
// (2) the search is a linear scan: Convex::findExtremeVertex constructs a
// std::vector (`visited`) on every call, and collision hulls are small (tens
// to a few hundred vertices).
void SupportConvexNoAlloc(const void* obj, const ccd_vec3_t* dir_W, ccd_vec3_t* v) {
  const auto* c = static_cast<const PlacedConvex*>(obj);
  const Eigen::Vector3d dir_C =
      c->R_WC.transpose() * Eigen::Vector3d(dir_W->v[0], dir_W->v[1], dir_W->v[2]);
  const std::vector<fcl::Vector3d>& vertices = *c->vertices;
  std::size_t best = 0;
  double best_value = dir_C.dot(vertices[0]);
  for (std::size_t i = 1; i < vertices.size(); ++i) {
    const double value = dir_C.dot(vertices[i]);
    if (value > best_value) {
      best_value = value;
      best = i;
    }
  }
  c->last = static_cast<int>(best);
  ++c->calls;
  c->Place(c->last, v);
}

// libccd's __ccdSupport (the support point of the Minkowski difference A - B
// along dir: A's along dir less B's along -dir), the same operations, with
// the vertices logged.
void Support(const PlacedConvex& A, const PlacedConvex& B, const ccd_vec3_t* dir_in,
             ccd_support_t* s, SupportLog* log) {
  ccd_vec3_t dir;
  ccdVec3Copy(&dir, dir_in);
  SupportConvexNoAlloc(&A, &dir, &s->v1);
  ccdVec3Scale(&dir, -CCD_ONE);
  SupportConvexNoAlloc(&B, &dir, &s->v2);
  ccdVec3Sub2(&s->v, &s->v1, &s->v2);
  log->Add(s->v, A.last, B.last);
}

// GJK distance of two separated objects, from the simplex that FCL's GJK
// intersection test (__ccdGJK) left, or a warm start's. This is FCL 0.7's
// libccd_extension::_ccdDist with its termination test replaced: _ccdDist
// stops when the new support point's norm is within the tolerance of the
// current distance, which also happens far from the optimum on symmetric
// configurations (measured with _ccdDist and the support function below:
// 1.0198 m instead of 1.0 m for two boxes face to face, 90 deg apart). Here GJK stops on the duality gap instead: with v the simplex point
// nearest the origin and w the support point of the Minkowski difference
// along -v, |v| - (v.w)/|v| bounds the error of |v| from above. Returns the
// distance and sets *gap to that bound at exit [m].
double GjkDistance(const PlacedConvex& obj1, const PlacedConvex& obj2, const ccd_t* ccd,
                   ccd_simplex_t* simplex, double gap_tolerance, SupportLog* log, ccd_vec3_t* p1,
                   ccd_vec3_t* p2, double* gap) {
  namespace le = fcl::detail::libccd_extension;
  double last_dist = CCD_REAL_MAX;
  ccd_vec3_t closest_p;
  ccdVec3Copy(&closest_p, &ccdSimplexPoint(simplex, 0)->v);
  *gap = std::numeric_limits<double>::infinity();
  for (unsigned long iterations = 0; iterations < ccd->max_iterations; ++iterations) {
    double dist;
    const int size = ccdSimplexSize(simplex);
    if (size == 1) {
      ccdVec3Copy(&closest_p, &ccdSimplexPoint(simplex, 0)->v);
      dist = CCD_SQRT(ccdVec3Len2(&closest_p));
    } else if (size == 2) {
      dist = CCD_SQRT(ccdVec3PointSegmentDist2(ccd_vec3_origin, &ccdSimplexPoint(simplex, 0)->v,
                                               &ccdSimplexPoint(simplex, 1)->v, &closest_p));
    } else if (size == 3) {
      dist = CCD_SQRT(ccdVec3PointTriDist2(ccd_vec3_origin, &ccdSimplexPoint(simplex, 0)->v,
                                           &ccdSimplexPoint(simplex, 1)->v,
                                           &ccdSimplexPoint(simplex, 2)->v, &closest_p));
    } else {
      // Keeps closest_p (the previous one) if no triangle with the new point
      // is nearer.
      dist = le::simplexReduceToTriangle(simplex, last_dist, &closest_p);
    }
    if (std::isnan(dist)) {  // a degenerate simplex: no distance from it
      *gap = dist;
      return dist;
    }
    if (dist <= 1e-15) {  // touching
      *gap = 0;
      le::extractClosestPoints(simplex, p1, p2, &closest_p);
      return dist;
    }
    ccd_vec3_t dir;
    ccdVec3Copy(&dir, &closest_p);
    ccdVec3Scale(&dir, -CCD_ONE);
    ccdVec3Normalize(&dir);
    ccd_support_t last;
    Support(obj1, obj2, &dir, &last, log);
    // Every point x of the Minkowski difference has |x| >= -dir.x >= -dir.w.
    *gap = dist + ccdVec3Dot(&dir, &last.v);
    if (*gap <= gap_tolerance || last_dist - dist < ccd->dist_tolerance) {
      // Converged, or no more progress (the caller checks the gap).
      le::extractClosestPoints(simplex, p1, p2, &closest_p);
      return dist;
    }
    last_dist = dist;
    ccdSimplexAdd(simplex, &last);
  }
  le::extractClosestPoints(simplex, p1, p2, &closest_p);
  return last_dist;
}

}  // namespace

void FastSolverDeleter::operator()(FastSolver* solver) const { delete solver; }

FastSolverPtr MakeFastSolver() {
  return FastSolverPtr(new FastSolver);
}

void SetPenetrationDepth(FastSolver* solver, bool on) { solver->penetration_depth = on; }

std::shared_ptr<const FastGeometry> MakeFastGeometry(
    const std::vector<Eigen::Vector3d>& vertices,
    const std::vector<Eigen::Vector3i>& triangles) {
  auto v = std::make_shared<std::vector<fcl::Vector3d>>(vertices.begin(), vertices.end());
  auto f = std::make_shared<std::vector<int>>();
  f->reserve(4 * triangles.size());
  for (const Eigen::Vector3i& t : triangles) {
    f->push_back(3);
    f->push_back(t[0]);
    f->push_back(t[1]);
    f->push_back(t[2]);
  }
  auto g = std::make_shared<FastGeometry>();
  g->convex = std::make_shared<fcl::Convexd>(v, static_cast<int>(triangles.size()), f);
  return g;
}

void FastDistance(const ConvexPiece& a, const Eigen::Isometry3d& X_WA, const ConvexPiece& b,
                  const Eigen::Isometry3d& X_WB, FastSolver* solver, PieceDistance* out,
                  GjkWarm* warm) {
  namespace fd = fcl::detail;
  const fcl::Convexd& ca = *PieceAccess::Fast(a).convex;
  const fcl::Convexd& cb = *PieceAccess::Fast(b).convex;
  double d = std::numeric_limits<double>::quiet_NaN();
  ccd_vec3_t p1, p2;
  ccdVec3Set(&p1, 0.0, 0.0, 0.0);
  ccdVec3Set(&p2, 0.0, 0.0, 0.0);
  bool threw = false;
  bool warm_done = false;
  bool by_gjk = false;  // d, p1, p2 from GjkDistance: its simplex can be kept
  double gap = 0;
  PlacedConvex oa{&ca.getVertices(), X_WA.linear(), X_WA.translation()};
  const PlacedConvex ob{&cb.getVertices(), X_WB.linear(), X_WB.translation()};
  ccd_simplex_t simplex;
  SupportLog log;
  try {
    const FclCallGuard guard;
    // What GJKSolver_libccd::shapeSignedDistance does, spelled out so that it
    // is compiled here: the GJK objects live on the stack instead of FCL's
    // `new ccd_convex_t`, and the solver's sanity assertions (which
    // libfcl.so is built with: an abort, not an exception, in degenerate EPA
    // polytopes) follow this library's NDEBUG.
    ccd_t ccd;
    CCD_INIT(&ccd);
    ccd.support1 = &SupportConvexNoAlloc;
    ccd.support2 = &SupportConvexNoAlloc;
    ccd.max_iterations = solver->max_iterations;
    ccd.dist_tolerance = solver->distance_tolerance;
    ccd.epa_tolerance = solver->epa_tolerance;
    // Warm start, from the last separation of this piece pair: its final
    // simplex, the same vertex pairs at these poses (points of the Minkowski
    // difference A - B, near its point nearest the origin after a small
    // step), or else the support point along its direction p_B - p_A. The
    // intersection test is needed only if the distance loop does not certify
    // a separation: a distance d within a gap g < d shows |x| >= d - g > 0
    // for every point x of A - B. (The intersection test, if it runs,
    // starts along the same direction.)
    if (warm && warm->dir.squaredNorm() > 0) {
      oa.first_dir = warm->dir;
      ccd.first_dir = &FirstDirection;
      ccdSimplexInit(&simplex);
      if (warm->n > 0) {
        for (int k = 0; k < warm->n; ++k) {
          ccd_support_t sk;
          oa.Place(warm->a[k], &sk.v1);
          ob.Place(warm->b[k], &sk.v2);
          ccdVec3Sub2(&sk.v, &sk.v1, &sk.v2);
          log.Add(sk.v, warm->a[k], warm->b[k]);
          ccdSimplexAdd(&simplex, &sk);
        }
      } else {
        ccd_vec3_t dir;
        ccdVec3Set(&dir, warm->dir.x(), warm->dir.y(), warm->dir.z());
        ccd_support_t first;
        Support(oa, ob, &dir, &first, &log);
        ccdSimplexAdd(&simplex, &first);
      }
      d = GjkDistance(oa, ob, &ccd, &simplex, solver->gap_tolerance, &log, &p1, &p2, &gap);
      warm_done = std::isfinite(d) && gap <= solver->max_gap && d > gap && d > 1e-15;
    }
    if (warm_done) {
      // Separated, from the warm start: d, p1 and p2 are set.
      by_gjk = true;
    } else if (fd::libccd_extension::__ccdGJK(&oa, &ob, &ccd, &simplex) != 0) {
      // Separated: the distance and the nearest points (world).
      d = GjkDistance(oa, ob, &ccd, &simplex, solver->gap_tolerance, &log, &p1, &p2, &gap);
      by_gjk = true;
    } else if (solver->penetration_depth) {
      // Overlapping: minus the penetration depth from EPA, or -1 if it
      // failed. (Repeats the GJK intersection test, then runs EPA.)
      d = fd::libccd_extension::ccdGJKSignedDist(&oa, &ob, &ccd, &p1, &p2);
      gap = 0;
    } else {
      // Overlapping, no depth asked for: distance 0, and the pieces' centres
      // stand in for the (undefined) closest points.
      d = 0;
      gap = 0;
      const Eigen::Vector3d ca_W = X_WA * a.bounding_center(), cb_W = X_WB * b.bounding_center();
      ccdVec3Set(&p1, ca_W.x(), ca_W.y(), ca_W.z());
      ccdVec3Set(&p2, cb_W.x(), cb_W.y(), cb_W.z());
    }
  } catch (const std::exception&) {
    threw = true;
  }
  out->support_calls = oa.calls + ob.calls;
  const Eigen::Vector3d p_WA(ccdVec3X(&p1), ccdVec3Y(&p1), ccdVec3Z(&p1));
  const Eigen::Vector3d p_WB(ccdVec3X(&p2), ccdVec3Y(&p2), ccdVec3Z(&p2));
  // d == -1 exactly is FCL's failure value, not a depth; a large gap means GJK
  // stalled short of the optimum: ask the exact tier.
  if (threw || !std::isfinite(d) || d == -1.0 || !(gap <= solver->max_gap) ||
      !p_WA.allFinite() || !p_WB.allFinite()) {
    ExactDistance(a, X_WA, b, X_WB, out, nullptr, nullptr);  // keeps support_calls
    out->from_exact_fallback = true;
    out->from_warm_start = false;
    if (warm) *warm = GjkWarm{};
    return;
  }
  if (warm) {
    *warm = GjkWarm{};
    if (d > 0) {
      warm->dir = p_WB - p_WA;
      // The final simplex as vertex pairs, if every point of it came from a
      // logged support (the intersection test's do not).
      const int size = by_gjk ? ccdSimplexSize(&simplex) : 0;
      int kept = 0;
      for (int k = 0; k < size && k < 3; ++k) {
        const SupportLog::Entry* e = log.Find(ccdSimplexPoint(&simplex, k)->v);
        if (!e) break;
        warm->a[k] = e->a;
        warm->b[k] = e->b;
        ++kept;
      }
      warm->n = kept == size && size <= 3 ? kept : 0;
    }
  }
  out->signed_distance = d;
  out->distance = d > 0 ? d : 0.0;
  out->p_WA = p_WA;
  out->p_WB = p_WB;
  out->from_exact_fallback = false;
  out->from_warm_start = warm_done;
}

PieceDistance StockFclDistance(const ConvexPiece& a, const Eigen::Isometry3d& X_WA,
                               const ConvexPiece& b, const Eigen::Isometry3d& X_WB) {
  fcl::DistanceRequestd request(/*enable_nearest_points=*/true, /*enable_signed_distance=*/true,
                                0.0, 0.0, /*distance_tolerance=*/1e-14, fcl::GST_LIBCCD);
  fcl::DistanceResultd result;
  const FclCallGuard guard;
  fcl::distance(PieceAccess::Fast(a).convex.get(), X_WA, PieceAccess::Fast(b).convex.get(), X_WB,
                request, result);
  PieceDistance d;
  d.signed_distance = result.min_distance;
  d.distance = std::max(0.0, result.min_distance);
  d.p_WA = result.nearest_points[0];
  d.p_WB = result.nearest_points[1];
  return d;
}

}  // namespace apverify::geometry::internal
