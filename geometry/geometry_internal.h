#pragma once
// Internal to apverify_geometry: the narrow phases of both tiers, shared by
// the free functions and CollisionWorld. No CGAL or FCL types appear here.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "geometry/collision_world.h"
#include "geometry/convex_piece.h"

namespace apverify::geometry::internal {

/// Grants the distance code access to a piece's fast-tier shape.
struct PieceAccess {
  static const FastGeometry& Fast(const ConvexPiece& piece) { return *piece.fast_; }
  static void SetFast(ConvexPiece* piece, std::shared_ptr<const FastGeometry> fast) {
    piece->fast_ = std::move(fast);
  }
};

/// Builds the fast tier's shape of a hull (vertices [m], outward CCW triangles).
std::shared_ptr<const FastGeometry> MakeFastGeometry(
    const std::vector<Eigen::Vector3d>& vertices,
    const std::vector<Eigen::Vector3i>& triangles);

/// The fast tier's solver state (FCL's GJK solver and request). One per
/// thread: the solver has mutable members. Defined in fast_distance.cc.
struct FastSolver;
struct FastSolverDeleter {
  void operator()(FastSolver* solver) const;
};
using FastSolverPtr = std::unique_ptr<FastSolver, FastSolverDeleter>;
FastSolverPtr MakeFastSolver();
/// Whether the solver computes penetration depths of overlapping hulls (EPA).
void SetPenetrationDepth(FastSolver* solver, bool on);

/// True while this thread is inside an FCL call of FastDistance (lets the
/// allocation test tell FCL's heap use from ours).
bool InsideFclCall();

/// The fast tier's warm start of one piece pair, from its last separated
/// result: the separation direction p_B - p_A (zero: none), and the vertex
/// pairs (a[k] of A, b[k] of B) whose differences made GJK's final simplex
/// (n = 0: not kept). At the next poses GJK starts from that simplex, which a
/// small step leaves near the optimum; failing that, along the direction.
struct GjkWarm {
  Eigen::Vector3d dir{Eigen::Vector3d::Zero()};
  int n{0};
  int a[3]{0, 0, 0}, b[3]{0, 0, 0};
};

/// Distance of two placed pieces, in the world frame.
struct PieceDistance {
  double distance{0};         ///< [m] >= 0
  double signed_distance{0};  ///< [m]; < 0 is minus a penetration depth
  Eigen::Vector3d p_WA{Eigen::Vector3d::Zero()};
  Eigen::Vector3d p_WB{Eigen::Vector3d::Zero()};
  bool from_exact_fallback{false};
  bool from_warm_start{false};  ///< the warm start certified the separation
  int support_calls{0};  ///< support-function evaluations (both pieces; fast tier)
};

/// Fast tier (FCL). Falls back to the exact tier if FCL throws. Allocates
/// nothing itself (FCL may; see fast_distance.cc). `warm`, if given, is the
/// pair's warm start: GJK begins from its simplex, or along its direction,
/// and it receives those of a separated result (cleared otherwise). The
/// distance is the same to GJK's tolerance either way; where the closest
/// points are not unique (parallel faces) a warm start may return other ones.
void FastDistance(const ConvexPiece& a, const Eigen::Isometry3d& X_WA, const ConvexPiece& b,
                  const Eigen::Isometry3d& X_WB, FastSolver* solver, PieceDistance* out,
                  GjkWarm* warm = nullptr);

/// The same through stock fcl::distance() (GST_LIBCCD, signed, nearest
/// points), without fallback; for tests that compare against FCL's own path
/// and count its heap use.
PieceDistance StockFclDistance(const ConvexPiece& a, const Eigen::Isometry3d& X_WA,
                               const ConvexPiece& b, const Eigen::Isometry3d& X_WB);

/// Exact tier (CGAL Polytope_distance_d, exact arithmetic on the placed
/// double vertices). If `sq_numerator`/`sq_denominator` are given they receive
/// the exact squared distance as decimal integers in lowest terms.
void ExactDistance(const ConvexPiece& a, const Eigen::Isometry3d& X_WA, const ConvexPiece& b,
                   const Eigen::Isometry3d& X_WB, PieceDistance* out,
                   std::string* sq_numerator, std::string* sq_denominator);

}  // namespace apverify::geometry::internal

namespace apverify::geometry::internal {

/// Copies a piece distance into a PairResult: world points, body-frame points
/// and the unit direction e_BA_W (zero when the distance is zero).
void FillPairResult(const PieceDistance& d, const Eigen::Isometry3d& X_WA,
                    const Eigen::Isometry3d& X_WB, PairResult* r);

}  // namespace apverify::geometry::internal
