#include "geometry/convex_piece.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <vector>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

#include "geometry/geometry_internal.h"

namespace apverify::geometry {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;

std::string FormatPoint(const Eigen::Vector3d& p) {
  std::ostringstream os;
  os.precision(17);
  os << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return os.str();
}

// True if some four of the points are not coplanar (exact predicates).
bool SpansVolume(const std::vector<Point>& points) {
  const std::size_t n = points.size();
  std::size_t i1 = 1;
  while (i1 < n && points[i1] == points[0]) ++i1;
  if (i1 == n) return false;
  std::size_t i2 = i1 + 1;
  while (i2 < n && CGAL::collinear(points[0], points[i1], points[i2])) ++i2;
  if (i2 == n) return false;
  for (std::size_t i3 = i2 + 1; i3 < n; ++i3) {
    if (CGAL::orientation(points[0], points[i1], points[i2], points[i3]) != CGAL::COPLANAR) {
      return true;
    }
  }
  return false;
}

}  // namespace

ConvexPiece ConvexPiece::FromPoints(const std::vector<Eigen::Vector3d>& points,
                                    const std::string& what) {
  if (points.empty()) {
    throw GeometryError(what + ": a convex piece needs at least four points that are not "
                               "coplanar, but it has no points");
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) {
      throw GeometryError(what + ": point " + std::to_string(i) +
                          " has a non-finite coordinate " + FormatPoint(points[i]) +
                          "; every coordinate must be a finite number [m]");
    }
    if (points[i].cwiseAbs().maxCoeff() > kMaxCoordinate) {
      throw GeometryError(what + ": point " + std::to_string(i) + " " + FormatPoint(points[i]) +
                          " is farther than the limit |coordinate| <= " +
                          std::to_string(static_cast<int>(kMaxCoordinate)) +
                          " m from its body's origin");
    }
  }
  if (points.size() < 4) {
    throw GeometryError(what + ": a convex piece needs at least four points that are not "
                               "coplanar, but it has only " +
                        std::to_string(points.size()) + " point(s)");
  }
  std::vector<Point> cgal_points;
  cgal_points.reserve(points.size());
  for (const Eigen::Vector3d& p : points) cgal_points.emplace_back(p.x(), p.y(), p.z());
  if (!SpansVolume(cgal_points)) {
    throw GeometryError(what + ": the " + std::to_string(points.size()) +
                        " points are all coplanar or collinear; a convex piece needs at "
                        "least four points that are not coplanar (fewer than four "
                        "non-coplanar points)");
  }

  Mesh mesh;
  CGAL::convex_hull_3(cgal_points.begin(), cgal_points.end(), mesh);

  // CGAL hands the hull's vertices and faces back in an order that follows
  // the addresses of its internal handles, i.e. the heap's state: the same
  // points gave the vertices in another order in another process state, and
  // with them another vertex of a tie in the support function, another GJK
  // path and results that differ in the last bits. The vertices are put in
  // lexicographic order (x, y, z) and the triangles in a canonical order, so
  // a piece depends on its points alone.
  ConvexPiece piece;
  std::vector<Mesh::Vertex_index> hull_vertices(mesh.vertices().begin(), mesh.vertices().end());
  const auto lex_less = [&mesh](Mesh::Vertex_index a, Mesh::Vertex_index b) {
    const Point &p = mesh.point(a), &q = mesh.point(b);
    if (p.x() != q.x()) return p.x() < q.x();
    if (p.y() != q.y()) return p.y() < q.y();
    return p.z() < q.z();
  };
  std::sort(hull_vertices.begin(), hull_vertices.end(), lex_less);
  std::map<Mesh::Vertex_index, int> index;
  for (Mesh::Vertex_index v : hull_vertices) {
    const Point& p = mesh.point(v);
    index[v] = static_cast<int>(piece.vertices_.size());
    piece.vertices_.emplace_back(p.x(), p.y(), p.z());
  }
  for (Mesh::Face_index f : mesh.faces()) {
    Eigen::Vector3i tri;
    int k = 0;
    for (Mesh::Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
      if (k < 3) tri[k] = index.at(v);
      ++k;
    }
    if (k != 3) {
      throw std::logic_error(what + ": CGAL's convex hull returned a face with " +
                             std::to_string(k) + " vertices");
    }
    // The smallest index first, the orientation kept.
    while (tri[0] > tri[1] || tri[0] > tri[2]) tri = Eigen::Vector3i(tri[1], tri[2], tri[0]);
    piece.triangles_.push_back(tri);
  }
  std::sort(piece.triangles_.begin(), piece.triangles_.end(),
            [](const Eigen::Vector3i& a, const Eigen::Vector3i& b) {
              return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
            });

  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& v : piece.vertices_) center += v;
  center /= static_cast<double>(piece.vertices_.size());
  double radius = 0;
  for (const Eigen::Vector3d& v : piece.vertices_) radius = std::max(radius, (v - center).norm());
  piece.center_ = center;
  // Tetrahedra from the centre (inside the hull) to each outward face.
  double six_volume = 0;
  for (const Eigen::Vector3i& t : piece.triangles_) {
    six_volume += (piece.vertices_[t[0]] - center)
                      .dot((piece.vertices_[t[1]] - center).cross(piece.vertices_[t[2]] - center));
  }
  piece.volume_ = six_volume / 6;
  // Round the radius up by a few ulps so the sphere contains every vertex
  // despite rounding in the norm; the broad phase relies on it.
  piece.radius_ = radius * (1 + 4 * std::numeric_limits<double>::epsilon());
  internal::PieceAccess::SetFast(&piece,
                                 internal::MakeFastGeometry(piece.vertices_, piece.triangles_));
  return piece;
}

}  // namespace apverify::geometry
