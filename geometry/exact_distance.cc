// Exact tier: CGAL's Polytope_distance_d solves the distance of the convex
// hulls of two point sets as a quadratic program in exact arithmetic (Gmpzf)
// on the double-precision input points. The poses are applied in double; the
// distance of the resulting points is then exact.
#include <cmath>
#include <string>
#include <vector>

#include <CGAL/Gmpzf.h>
#include <CGAL/Homogeneous.h>
#include <CGAL/Polytope_distance_d.h>
#include <CGAL/Polytope_distance_d_traits_3.h>
#include <gmp.h>

#include "geometry/collision_world.h"
#include "geometry/geometry_internal.h"

namespace apverify::geometry {
namespace internal {
namespace {

// An inexact kernel for the input points with the exact traits: the QP
// solver computes in ET, filtering with double where that is safe.
using Kernel = CGAL::Homogeneous<double>;
using Point = Kernel::Point_3;
using ET = CGAL::Gmpzf;
using Traits = CGAL::Polytope_distance_d_traits_3<Kernel, ET, double>;
using PolytopeDistance = CGAL::Polytope_distance_d<Traits>;

// RAII mpq_t.
class Rational {
 public:
  Rational() { mpq_init(q_); }
  ~Rational() { mpq_clear(q_); }
  Rational(const Rational&) = delete;
  Rational& operator=(const Rational&) = delete;
  mpq_t& get() { return q_; }

  // Sets q_ = x exactly (x = mantissa * 2^exponent).
  void Set(const ET& x) {
    mpq_set_z(q_, x.man());
    const long e = x.exp();
    if (e > 0) {
      mpq_mul_2exp(q_, q_, static_cast<mp_bitcnt_t>(e));
    } else if (e < 0) {
      mpq_div_2exp(q_, q_, static_cast<mp_bitcnt_t>(-e));
    }
    mpq_canonicalize(q_);
  }
  // Sets q_ = num / den exactly, in lowest terms.
  void SetRatio(const ET& num, const ET& den) {
    Rational d;
    Set(num);
    d.Set(den);
    mpq_div(q_, q_, d.get());
  }
  double ToDouble() const { return mpq_get_d(q_); }

 private:
  mpq_t q_;
};

std::string ToDecimal(const mpz_t z) {
  std::string s(mpz_sizeinbase(z, 10) + 2, '\0');
  mpz_get_str(s.data(), 10, z);
  s.resize(std::char_traits<char>::length(s.c_str()));
  return s;
}

void PlacePoints(const ConvexPiece& piece, const Eigen::Isometry3d& X_WP,
                 std::vector<Point>* points) {
  points->clear();
  points->reserve(piece.vertices().size());
  for (const Eigen::Vector3d& p_PV : piece.vertices()) {
    const Eigen::Vector3d p_WV = X_WP * p_PV;
    points->emplace_back(p_WV.x(), p_WV.y(), p_WV.z(), 1.0);
  }
}

// The realizing point from its homogeneous coordinates (x, y, z, w).
Eigen::Vector3d RealizingPoint(PolytopeDistance::Coordinate_iterator begin) {
  const ET& w = begin[3];
  Eigen::Vector3d p;
  Rational q;
  for (int i = 0; i < 3; ++i) {
    q.SetRatio(begin[i], w);
    p[i] = q.ToDouble();
  }
  return p;
}

}  // namespace

void ExactDistance(const ConvexPiece& a, const Eigen::Isometry3d& X_WA, const ConvexPiece& b,
                   const Eigen::Isometry3d& X_WB, PieceDistance* out,
                   std::string* sq_numerator, std::string* sq_denominator) {
  std::vector<Point> points_a, points_b;
  PlacePoints(a, X_WA, &points_a);
  PlacePoints(b, X_WB, &points_b);
  const PolytopeDistance pd(points_a.begin(), points_a.end(), points_b.begin(),
                            points_b.end());
  Rational sq;
  sq.SetRatio(pd.squared_distance_numerator(), pd.squared_distance_denominator());
  out->distance = std::sqrt(sq.ToDouble());
  out->signed_distance = out->distance;
  out->p_WA = RealizingPoint(pd.realizing_point_p_coordinates_begin());
  out->p_WB = RealizingPoint(pd.realizing_point_q_coordinates_begin());
  out->from_exact_fallback = false;
  if (sq_numerator != nullptr) *sq_numerator = ToDecimal(mpq_numref(sq.get()));
  if (sq_denominator != nullptr) *sq_denominator = ToDecimal(mpq_denref(sq.get()));
}

}  // namespace internal
}  // namespace apverify::geometry
