#pragma once
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "geometry/convex_piece.h"

namespace apverify::geometry {

/// A rigid body's collision geometry: the union of convex pieces in its frame.
struct CollisionBody {
  std::string name;
  std::vector<ConvexPiece> pieces;
};

/// Which distance tier answers a query.
enum class Backend {
  kFast,   ///< FCL GJK/EPA in double precision (the control loop)
  kExact,  ///< CGAL Polytope_distance_d with an exact number type (certification)
};

/// Distance between two bodies at one configuration.
struct PairResult {
  int pair{-1};              ///< index into CollisionWorld::pairs()
  int body_a{-1}, body_b{-1};
  double distance{0};        ///< [m] >= 0; 0 when the hulls touch or overlap
  /// [m] distance, or minus the penetration depth where the fast tier gives
  /// one for overlapping hulls.
  double signed_distance{0};
  Eigen::Vector3d p_WA{Eigen::Vector3d::Zero()};  ///< closest point on A, world
  Eigen::Vector3d p_WB{Eigen::Vector3d::Zero()};  ///< closest point on B, world
  Eigen::Vector3d p_AA{Eigen::Vector3d::Zero()};  ///< the same point on A, in A's frame
  Eigen::Vector3d p_BB{Eigen::Vector3d::Zero()};  ///< the same point on B, in B's frame
  /// Unit vector (p_WA - p_WB) / distance: paper eq. (4) e_ij with i = A.
  /// Zero when distance == 0.
  Eigen::Vector3d e_BA_W{Eigen::Vector3d::Zero()};
  int piece_a{-1}, piece_b{-1};  ///< which pieces realise the distance
  /// Exact tier only: the squared distance as an exact fraction (decimal
  /// integers), of the double-precision vertices placed by the given poses.
  std::string exact_sq_numerator, exact_sq_denominator;
  bool from_exact_fallback{false};  ///< fast tier threw and the exact tier answered
};

/// Result of one query, reusable: after the first query of a world it is sized
/// and later queries do not allocate (fast tier).
struct QueryResult {
  PairResult closest;                ///< d* (paper eq. 5) and its pair
  std::vector<PairResult> within;    ///< every pair with distance <= cutoff
  int narrow_phase_calls{0};         ///< piece pairs handed to the narrow phase
  /// Set before a query: whether the fast tier computes the penetration depth
  /// of overlapping hulls (signed_distance < 0) with FCL's EPA. Off by
  /// default: libccd's EPA has no iteration cap and can crawl on degenerate
  /// contacts, which a control loop cannot afford; overlapping pairs then
  /// have distance 0 and signed_distance 0.
  bool penetration_depth{false};
  /// Whether the fast tier starts each piece pair's GJK from where this
  /// result's last query of it ended: the vertex pairs of its final simplex,
  /// else its separation direction (off by default; a control loop's small
  /// steps then need few GJK iterations). The distance is the
  /// same to GJK's tolerance, not bit for bit, and where the closest points
  /// are not unique (parallel faces) other ones may be returned: a result then
  /// depends on its query history, so only a simulation's own control loop,
  /// which owns its result from the first tick, turns it on.
  bool warm_start{false};
  /// Narrow-phase calls of the last query that the warm start answered
  /// (the intersection test skipped).
  int warm_answers{0};
  /// Support-function evaluations of the last query's fast-tier narrow
  /// phase (both pieces of every piece pair).
  int support_calls{0};
  /// Scratch of the broad phase and the fast tier; owned here so that a const
  /// CollisionWorld can serve several threads, each with its own result.
  struct Scratch;
  std::shared_ptr<Scratch> scratch;
};

/// Collision bodies and the collision pairs P_c between them. Immutable and
/// safe to share between threads; every query writes into a caller-owned
/// QueryResult.
class CollisionWorld {
 public:
  /// @throws std::invalid_argument if a pair names a body out of range, or a
  ///         body twice, or a body of a pair has no pieces.
  CollisionWorld(std::vector<CollisionBody> bodies, std::vector<std::pair<int, int>> pairs);
  ~CollisionWorld();
  CollisionWorld(CollisionWorld&&) noexcept;
  CollisionWorld& operator=(CollisionWorld&&) noexcept;

  int num_bodies() const;
  const CollisionBody& body(int i) const;
  const std::vector<std::pair<int, int>>& pairs() const;

  /// Distances at the body poses `X_WB` (one per body, world from body).
  /// Fills out->closest with the globally closest pair and out->within with
  /// every pair whose distance is <= `cutoff` [m]. Pairs whose bounding
  /// volumes are farther apart than both the cutoff and the best distance so
  /// far are skipped, and so are pairs whose distance at `out`'s previous
  /// fast-tier query, less how far their bodies have moved since, is (such a
  /// pair could be neither within the cutoff nor the closest: without the
  /// warm start the result is the same bit for bit).
  /// @throws std::invalid_argument if X_WB.size() != num_bodies() or there are no pairs.
  void Query(const std::vector<Eigen::Isometry3d>& X_WB, double cutoff, Backend backend,
             QueryResult* out) const;

  /// Distance of one pair (index into pairs()) by the given tier.
  PairResult QueryPair(int pair, const std::vector<Eigen::Isometry3d>& X_WB,
                       Backend backend) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Distance between two single convex pieces placed at X_WA, X_WB.
PairResult FastPieceDistance(const ConvexPiece& a, const Eigen::Isometry3d& X_WA,
                             const ConvexPiece& b, const Eigen::Isometry3d& X_WB);
PairResult ExactPieceDistance(const ConvexPiece& a, const Eigen::Isometry3d& X_WA,
                              const ConvexPiece& b, const Eigen::Isometry3d& X_WB);

}  // namespace apverify::geometry
