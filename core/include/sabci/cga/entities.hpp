#pragma once
// The conformal entities of the paper's Table I and the operations of section 2.2 on them.
// Equation numbers are those of the paper's LaTeX source, in order: (2) dual, (4)-(5) planes
// π_e and π_b, (6) sphere, (7)-(8) circles, (9) point pair, (10) point from a point pair,
// (11)-(12) angle, (13)-(16) lines, (17) line direction, (18) plane normal.
//
// "Standard" forms below are outer-product (OPNS) blades: a circle is P1∧P2∧P3, a line
// P1∧P2∧e∞. Their duals (A* = A I_c^-1) are the inner-product forms; the sphere vector of
// Table I, s = P - ½r²e∞, is such a dual. Intersections follow M* = A* ∧ B*.
#include <Eigen/Core>
#include <cmath>

#include "sabci/cga/multivector.hpp"

namespace sabci::cga {

using Point = Vector;  // a conformal point is a null vector

// Table I: P = x + ½x²e∞ + e0.
inline Point point(const Eigen::Vector3d& x) {
  // blades in order e1, e2, e3, e0, e∞
  return Point{{x.x(), x.y(), x.z(), 1.0, 0.5 * x.squaredNorm()}};
}
// Euclidean 3-vector of any multivector's e1, e2, e3 part.
template <Mask A>
inline Eigen::Vector3d euclideanPart(const Mv<A>& v) {
  return {v.template get<1>(), v.template get<2>(), v.template get<4>()};
}
inline Mv<kEuclidVector> euclideanVector(const Eigen::Vector3d& v) { return {{v.x(), v.y(), v.z()}}; }
// Weight -e∞·P (1 for a normalised point).
template <Mask A>
inline double weight(const Mv<A>& p) { return -scalarProduct(p, eInf); }
// The Euclidean position of a (possibly unnormalised) conformal point.
template <Mask A>
inline Eigen::Vector3d position(const Mv<A>& p) { return euclideanPart(p) * (1.0 / weight(p)); }

// Eq. (6): sphere of centre c and radius r, s = P - ½r²e∞ (a vector; s·X = 0 on the sphere).
inline Vector sphere(const Eigen::Vector3d& centre, double radius) {
  return (point(centre) - (0.5 * radius * radius) * eInf).as<kVector>();
}
// Plane with unit normal n at distance d from the origin: π = n + d e∞ (inner-product form).
inline Vector planeDual(const Eigen::Vector3d& n, double d) { return (euclideanVector(n) + d * eInf).as<kVector>(); }

// Table I, standard forms.
inline auto line(const Point& a, const Point& b) { return wedge(wedge(a, b), eInf); }           // l* = x1∧x2∧e∞
inline auto circle(const Point& a, const Point& b, const Point& c) { return wedge(wedge(a, b), c); }  // c* = x1∧x2∧x3
inline auto pointPair(const Point& a, const Point& b) { return wedge(a, b); }                     // Pp* = x1∧x2
inline auto sphereThrough(const Point& a, const Point& b, const Point& c, const Point& d) {
  return wedge(wedge(wedge(a, b), c), d);  // s* = x1∧x2∧x3∧x4
}
inline auto planeThrough(const Point& a, const Point& b, const Point& c) {
  return wedge(wedge(wedge(a, b), c), eInf);
}

// Eqs. (7)-(9): intersection M = (A* ∧ B*)* of two standard (outer-product) entities.
template <Mask A, Mask B>
constexpr auto meet(const Mv<A>& a, const Mv<B>& b) { return dual(wedge(dual(a), dual(b))); }

// Eq. (10): the two points of a point pair Pp (a 2-blade), P = (Pp ± sqrt(Pp²)) / (-e∞·Pp).
// Pp² < 0 means the pair is imaginary: the intersected objects do not meet.
struct PointPairSplit {
  double discriminant;  // Pp², scaled: > 0 real pair, 0 tangent, < 0 no intersection
  Eigen::Vector3d plus;   // from +sqrt
  Eigen::Vector3d minus;  // from -sqrt
  bool real() const { return discriminant >= 0.0; }
};
template <Mask A>
inline PointPairSplit split(const Mv<A>& pp) {
  const auto b = grade<2>(pp);
  const double b2 = scalarProduct(b, b);
  PointPairSplit out{b2, Eigen::Vector3d::Constant(NAN), Eigen::Vector3d::Constant(NAN)};
  if (b2 < 0.0) return out;
  const auto v = -lc(eInf, b);  // -e∞·Pp, a vector
  const double vv = scalarProduct(v, v);
  if (vv == 0.0) {
    out.discriminant = -1.0;
    return out;
  }
  const auto vinv = v / vv;
  // <(Pp ± r) v^-1>_1 = <Pp v^-1>_1 ± r v^-1, r = sqrt(Pp²) a scalar: one product serves both.
  const auto bv = gpGrade<1>(b, vinv);
  const double root = std::sqrt(b2);
  out.plus = position(bv + root * vinv);
  out.minus = position(bv - root * vinv);
  return out;
}

// Eq. (17): the direction of a line l, (l·e0)·e∞. For l = A∧B∧e∞ it is a - b.
template <Mask A>
inline Eigen::Vector3d lineDirection(const Mv<A>& l) {
  return euclideanPart(inner(inner(grade<3>(l), e0), eInf));
}
// Eq. (18): the normal of a plane π (a standard 4-blade), (π* ∧ e∞)·e0.
template <Mask A>
inline Eigen::Vector3d planeNormal(const Mv<A>& pi) {
  return euclideanPart(inner(wedge(grade<1>(dual(grade<4>(pi))), eInf), e0));
}

// Eqs. (11)-(12): θ = Atan2[(α∧β)/N̂, α·β], the signed angle from α to β, counter-clockwise
// about the unit bivector N̂ = n I3 of the plane with unit normal n (I3 = e1e2e3).
inline double angle(const Eigen::Vector3d& alpha, const Eigen::Vector3d& beta, const Eigen::Vector3d& unit_normal) {
  const auto a = euclideanVector(alpha);
  const auto b = euclideanVector(beta);
  constexpr Mv<(1u << 7)> kI3{{1.0}};
  const auto n_hat = gp(euclideanVector(unit_normal), kI3);  // N̂, a unit bivector
  const double sin_part = scalarProduct(wedge(a, b), reverse(n_hat));  // N̂^-1 = ~N̂ for a unit blade
  const double cos_part = scalarProduct(a, b);
  return std::atan2(sin_part, cos_part);
}

}  // namespace sabci::cga
