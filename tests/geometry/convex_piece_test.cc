// ConvexPiece: hulls, bounding spheres and input errors (mesh files are read by
// model::ReadMesh: tests/model/mesh_io_test.cc).
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "geometry/collision_world.h"
#include "geometry/convex_piece.h"
#include "tests/geometry/test_util.h"

namespace apverify::geometry {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;
using ::testing::HasSubstr;
using ::testing::StartsWith;

const char kWhat[] = "bodies[3] (shovel) collision[1]";

// Returns the message of the GeometryError thrown by f, or fails.
template <typename F>
std::string GeometryErrorMessage(F f) {
  try {
    f();
  } catch (const GeometryError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no GeometryError thrown";
  return "";
}

// A cube with interior and face points: only the 8 corners remain, 12
// triangles, each seen counter-clockwise from outside.
TEST(ConvexPiece, HullKeepsExtremePointsWithOutwardTriangles) {
  std::vector<Vector3d> pts = test::BoxPoints(Vector3d(1, 2, 3));
  pts.emplace_back(0, 0, 0);
  pts.emplace_back(0.2, -0.3, 0.1);
  const ConvexPiece p = ConvexPiece::FromPoints(pts, kWhat);
  EXPECT_EQ(p.vertices().size(), 8u);
  EXPECT_EQ(p.triangles().size(), 12u);
  Vector3d centroid = Vector3d::Zero();
  for (const Vector3d& v : p.vertices()) centroid += v / 8.0;
  for (const Eigen::Vector3i& t : p.triangles()) {
    const Vector3d& a = p.vertices()[t[0]];
    const Vector3d n = (p.vertices()[t[1]] - a).cross(p.vertices()[t[2]] - a);
    EXPECT_GT(n.dot(a - centroid), 0) << "triangle " << t.transpose() << " faces inwards";
  }
  EXPECT_LE(test::MaxFacePlaneExcess(p, Vector3d::Zero()), -0.99);
}

// The bounding sphere contains every vertex of random hulls, and the hull
// contains every input point.
TEST(ConvexPiece, BoundingSphereContainsHull) {
  const std::uint64_t seed = 5;
  std::mt19937_64 rng(seed);
  for (int trial = 0; trial < 200; ++trial) {
    const std::vector<Vector3d> cloud = test::RandomCloud(rng, 4 + trial % 30);
    const ConvexPiece p = ConvexPiece::FromPoints(cloud, kWhat);
    for (const Vector3d& v : p.vertices()) {
      EXPECT_LE((v - p.bounding_center()).norm(), p.bounding_radius())
          << "seed " << seed << " trial " << trial;
    }
    // Every input point is inside the hull.
    for (const Vector3d& q : cloud) {
      EXPECT_LE(test::MaxFacePlaneExcess(p, q), 1e-12) << "seed " << seed << " trial " << trial;
    }
  }
}

// A piece depends on its points alone: in any input order and any heap
// state (CGAL returns the hull in the order of its handles' addresses) the
// vertices come out the same, bit for bit, in lexicographic order, and so do
// the bounding sphere and the support points the fast tier finds. A 16-sided
// prism (coplanar caps, many ties in a support direction) and random clouds.
TEST(ConvexPiece, VerticesDependOnThePointsAlone) {
  std::mt19937_64 rng(11);
  std::vector<std::vector<Vector3d>> clouds = {test::BoxPoints(Vector3d(1, 2, 3))};
  std::vector<Vector3d> prism;
  for (int k = 0; k < 16; ++k) {
    const double a = 2 * M_PI * k / 16;
    for (double z : {-0.25, 0.25}) prism.emplace_back(0.53 * std::cos(a), 0.53 * std::sin(a), z);
  }
  clouds.push_back(prism);
  for (int i = 0; i < 5; ++i) clouds.push_back(test::RandomCloud(rng, 30));
  for (const std::vector<Vector3d>& cloud : clouds) {
    const ConvexPiece ref = ConvexPiece::FromPoints(cloud, kWhat);
    EXPECT_TRUE(std::is_sorted(ref.vertices().begin(), ref.vertices().end(),
                               [](const Vector3d& a, const Vector3d& b) {
                                 return std::lexicographical_compare(a.data(), a.data() + 3,
                                                                     b.data(), b.data() + 3);
                               }));
    std::vector<Vector3d> shuffled = cloud;
    for (int trial = 0; trial < 20; ++trial) {
      std::shuffle(shuffled.begin(), shuffled.end(), rng);
      // Churn the heap between builds, so CGAL's handles land elsewhere.
      std::vector<std::vector<char>> churn;
      for (int j = 0; j < 1 + trial; ++j) churn.emplace_back(16 + 48 * ((trial * 7 + j) % 13));
      const ConvexPiece p = ConvexPiece::FromPoints(shuffled, kWhat);
      ASSERT_EQ(p.vertices().size(), ref.vertices().size());
      for (size_t v = 0; v < p.vertices().size(); ++v)
        ASSERT_EQ(p.vertices()[v], ref.vertices()[v]) << "vertex " << v << ", trial " << trial;
      EXPECT_EQ(p.bounding_center(), ref.bounding_center());
      EXPECT_EQ(p.bounding_radius(), ref.bounding_radius());
      const Isometry3d X = test::RandomPose(rng, 1.0);
      const PairResult a = FastPieceDistance(p, Isometry3d::Identity(), test::Box(Vector3d(0.2, 0.2, 0.2)), X);
      const PairResult b = FastPieceDistance(ref, Isometry3d::Identity(), test::Box(Vector3d(0.2, 0.2, 0.2)), X);
      EXPECT_EQ(a.distance, b.distance);
      EXPECT_EQ(a.p_WA, b.p_WA);
    }
  }
}

// No points at all -> GeometryError naming the piece and the rule.
TEST(ConvexPieceErrors, Empty) {
  const std::string m = GeometryErrorMessage([] { ConvexPiece::FromPoints({}, kWhat); });
  EXPECT_THAT(m, StartsWith(kWhat));
  EXPECT_THAT(m, HasSubstr("at least four points"));
  EXPECT_THAT(m, HasSubstr("no points"));
}

// Three points -> GeometryError naming the piece and the count.
TEST(ConvexPieceErrors, ThreePoints) {
  const std::string m = GeometryErrorMessage([] {
    ConvexPiece::FromPoints({Vector3d(0, 0, 0), Vector3d(1, 0, 0), Vector3d(0, 1, 0)}, kWhat);
  });
  EXPECT_THAT(m, StartsWith(kWhat));
  EXPECT_THAT(m, HasSubstr("at least four points"));
  EXPECT_THAT(m, HasSubstr("only 3 point"));
}

// Many coplanar points, and collinear ones -> "fewer than four non-coplanar points".
TEST(ConvexPieceErrors, CoplanarAndCollinear) {
  std::vector<Vector3d> plane, line;
  for (int i = 0; i < 20; ++i) {
    plane.emplace_back(std::cos(i), std::sin(3 * i), 0.5);
    line.emplace_back(i, 2 * i, -i);
  }
  for (const auto& pts : {plane, line}) {
    const std::string m = GeometryErrorMessage([&] { ConvexPiece::FromPoints(pts, kWhat); });
    EXPECT_THAT(m, StartsWith(kWhat));
    EXPECT_THAT(m, HasSubstr("fewer than four non-coplanar points"));
  }
  // Duplicates of one point.
  const std::string m = GeometryErrorMessage(
      [] { ConvexPiece::FromPoints(std::vector<Vector3d>(6, Vector3d(1, 2, 3)), kWhat); });
  EXPECT_THAT(m, HasSubstr("fewer than four non-coplanar points"));
}

// A NaN or infinite coordinate -> GeometryError naming the index and the value.
TEST(ConvexPieceErrors, NonFinite) {
  std::vector<Vector3d> pts = test::BoxPoints(Vector3d(1, 1, 1));
  pts[5].y() = std::numeric_limits<double>::quiet_NaN();
  std::string m = GeometryErrorMessage([&] { ConvexPiece::FromPoints(pts, kWhat); });
  EXPECT_THAT(m, StartsWith(kWhat));
  EXPECT_THAT(m, HasSubstr("point 5"));
  EXPECT_THAT(m, HasSubstr("nan"));
  EXPECT_THAT(m, HasSubstr("non-finite"));
  pts[5].y() = 1;
  pts[2].z() = -std::numeric_limits<double>::infinity();
  m = GeometryErrorMessage([&] { ConvexPiece::FromPoints(pts, kWhat); });
  EXPECT_THAT(m, HasSubstr("point 2"));
  EXPECT_THAT(m, HasSubstr("-inf"));
}

// The hull's volume: a 1 x 2 x 3 box (interior points ignored) is 6 m^3; the
// tetrahedron of the unit axes 1/6 m^3.
TEST(ConvexPiece, Volume) {
  std::vector<Vector3d> pts = test::BoxPoints(Vector3d(0.5, 1, 1.5));  // half sides
  pts.emplace_back(0.1, 0.2, -0.3);
  EXPECT_NEAR(ConvexPiece::FromPoints(pts, kWhat).volume(), 6, 1e-14);
  const ConvexPiece tet = ConvexPiece::FromPoints(
      {Vector3d(0, 0, 0), Vector3d(1, 0, 0), Vector3d(0, 1, 0), Vector3d(0, 0, 1)}, kWhat);
  EXPECT_NEAR(tet.volume(), 1.0 / 6, 1e-15);
}

// A coordinate beyond the physical bound (1e154 m made CGAL's
// Polytope_distance_d overflow and read out of bounds) -> GeometryError
// naming the point and the limit; 1e4 m itself is accepted.
TEST(ConvexPieceErrors, CoordinatesAreBounded) {
  std::vector<Vector3d> pts = test::BoxPoints(Vector3d(0.5, 0.5, 0.5));
  pts[3] = Vector3d(1e154, 0, 0);
  const std::string m = GeometryErrorMessage([&] { ConvexPiece::FromPoints(pts, kWhat); });
  EXPECT_THAT(m, StartsWith(kWhat));
  EXPECT_THAT(m, HasSubstr("point 3"));
  EXPECT_THAT(m, HasSubstr("10000"));
  pts = test::BoxPoints(Vector3d(kMaxCoordinate, kMaxCoordinate, kMaxCoordinate));
  EXPECT_NO_THROW(ConvexPiece::FromPoints(pts, kWhat));
}

}  // namespace
}  // namespace apverify::geometry
