// Algebra identities of G(4,1) and the paper's Table I entities, checked numerically.
#include <gtest/gtest.h>

#include <random>

#include "sabci/cga/entities.hpp"

using namespace sabci::cga;
using Eigen::Vector3d;

namespace {
template <Mask A>
double maxAbsOf(const Mv<A>& a) { return maxAbs(a); }
Vector3d randomPoint(std::mt19937& rng, double range = 500.0) {
  std::uniform_real_distribution<double> u(-range, range);
  return {u(rng), u(rng), u(rng)};
}
}  // namespace

TEST(Multivector, NullBasisOfThePaper) {
  EXPECT_DOUBLE_EQ(scalarProduct(e0, e0), 0.0);
  EXPECT_DOUBLE_EQ(scalarProduct(eInf, eInf), 0.0);
  EXPECT_DOUBLE_EQ(scalarProduct(e0, eInf), -1.0);
  EXPECT_DOUBLE_EQ(scalarProduct(e1, e1), 1.0);
  EXPECT_DOUBLE_EQ(scalarProduct(ePlus, ePlus), 1.0);
  EXPECT_DOUBLE_EQ(scalarProduct(eMinus, eMinus), -1.0);
  EXPECT_DOUBLE_EQ(scalarProduct(e1, e0), 0.0);
}

TEST(Multivector, PseudoscalarOfEquation2) {
  // I_c^-1 = e0 ∧ e3 ∧ e2 ∧ e1 ∧ e∞, built from the null vectors, equals the constant used by dual().
  const auto ic_inv = wedge(wedge(wedge(wedge(e0, e3), e2), e1), eInf);
  EXPECT_NEAR(ic_inv.get<31>(), kPseudoscalarInverse.get<31>(), 1e-15);
  EXPECT_EQ(decltype(ic_inv)::kMask, 1u << 31);
  const auto ic = wedge(wedge(wedge(wedge(e0, e1), e2), e3), eInf);
  EXPECT_NEAR(gp(ic, ic_inv).get<0>(), 1.0, 1e-15);
}

TEST(Multivector, GeometricProductOfVectorsIsInnerPlusOuter) {  // eq. (1)
  std::mt19937 rng(3);
  const Vector a = point(randomPoint(rng)) + 0.3 * e1, b = point(randomPoint(rng)) - 2.0 * eInf;
  const auto ab = gp(a, b);
  const auto sum = inner(a, b) + wedge(a, b);
  EXPECT_LT(maxAbs(ab - sum), 1e-9 * maxAbs(ab));
}

TEST(Multivector, ProductsAreAssociativeAndReverseReversesOrder) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  Multivector a, b, c;
  for (auto* m : {&a, &b, &c})
    for (auto& v : m->c) v = u(rng);
  EXPECT_LT(maxAbs(gp(gp(a, b), c) - gp(a, gp(b, c))), 1e-12);
  EXPECT_LT(maxAbs(reverse(gp(a, b)) - gp(reverse(b), reverse(a))), 1e-12);
  // the outer product is the grade-raising part of the geometric product for vectors
  const Vector x = a.as<kVector>(), y = b.as<kVector>();
  EXPECT_LT(maxAbs(wedge(x, y) + wedge(y, x)), 1e-15);
}

TEST(Multivector, ProductTypesHoldOnlyPossibleBlades) {
  // vector ∧ vector is a bivector (10 blades), vector · vector a scalar: sparsity is in the type
  EXPECT_EQ((decltype(wedge(Vector{}, Vector{}))::kMask), kBivector);
  EXPECT_EQ((decltype(inner(Vector{}, Vector{}))::kMask), kScalar);
  EXPECT_EQ((decltype(wedge(e1, e2))::kSize), 1);
  EXPECT_EQ((decltype(wedge(e0, eInf))::kSize), 1);  // e0 ∧ e∞ = -e+ ∧ e-... one blade, e45
}

TEST(Entities, ConformalPointDistances) {
  std::mt19937 rng(7);
  for (int i = 0; i < 1000; ++i) {
    const Vector3d p = randomPoint(rng), q = randomPoint(rng);
    const Point P = point(p), Q = point(q);
    EXPECT_NEAR(scalarProduct(P, P), 0.0, 1e-9 * p.squaredNorm() + 1e-12);    // P·P = 0
    EXPECT_NEAR(scalarProduct(P, Q), -0.5 * (p - q).squaredNorm(), 1e-9 * (p.squaredNorm() + q.squaredNorm()));
    EXPECT_NEAR(weight(P), 1.0, 1e-15);
    EXPECT_LT((position(3.7 * P) - p).norm(), 1e-9);
  }
}

TEST(Entities, PointsOnSpheresAndPlanesThroughThem) {
  std::mt19937 rng(11);
  for (int i = 0; i < 200; ++i) {
    const Vector3d c = randomPoint(rng);
    const double r = 10.0 + 100.0 * std::uniform_real_distribution<double>(0, 1)(rng);
    Vector3d dir = randomPoint(rng).normalized();
    const Vector3d on = c + r * dir;
    const Vector s = sphere(c, r);  // eq. (6)
    EXPECT_NEAR(scalarProduct(point(on), s), 0.0, 1e-7 * (c.squaredNorm() + r * r));
    EXPECT_GT(std::abs(scalarProduct(point(c), s)), 1.0);  // the centre is not on it
    // dual forms: a fifth point on the sphere makes the outer product vanish
    const Point a = point(c + r * randomPoint(rng).normalized()), b = point(c + r * randomPoint(rng).normalized());
    const Point d = point(c + r * randomPoint(rng).normalized()), f = point(c + r * randomPoint(rng).normalized());
    const auto s_star = sphereThrough(a, b, d, f);  // s* = x1∧x2∧x3∧x4
    const double scale = maxAbs(s_star);
    EXPECT_LT(maxAbs(wedge(s_star, point(on))), 1e-9 * scale * (on.squaredNorm() + 1));
    // the dual of the 4-point sphere is proportional to s
    const Vector s2 = grade<1>(dual(s_star));
    EXPECT_LT((position(s2) - c).norm(), 1e-6 * (c.norm() + r));
    // a plane through three points contains them, and not a point off it
    const auto pl = planeThrough(a, b, d);
    EXPECT_LT(maxAbs(wedge(pl, b)), 1e-9 * maxAbs(pl) * (1 + b.c[4]));
    EXPECT_GT(maxAbs(wedge(pl, point(c))), 1e-6 * maxAbs(pl));
  }
}

TEST(Entities, DualOfTheDual) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(-1, 1);
  Multivector a;
  for (auto& v : a.c) v = u(rng);
  // (A*)* = A I_c^-2 = -A, and undual inverts dual.
  EXPECT_LT(maxAbs(dual(dual(a)) + a), 1e-15);
  EXPECT_LT(maxAbs(undual(dual(a)) - a), 1e-15);
}

TEST(Entities, IntersectionsOfEquations7To10) {
  // Spheres |x| = 5 and |x - (6,0,0)| = 5 meet in the circle x = 3, y² + z² = 16; with the
  // plane z = 0 that gives the point pair (3, ±4, 0).
  const Vector s_j = sphere({0, 0, 0}, 5), s_k = sphere({6, 0, 0}, 5);
  const auto c = grade<3>(dual(wedge(s_j, s_k)));  // eq. (7), c = (s_j* ∧ s_k*)*
  const auto pi_z = wedge(wedge(wedge(e0, e1), e2), eInf);  // eq. (5), π_b
  const auto pp = meet(c, pi_z);                              // eq. (9)
  const PointPairSplit s = split(pp);                         // eq. (10)
  ASSERT_TRUE(s.real());
  const Vector3d lo = s.plus.y() < s.minus.y() ? s.plus : s.minus, hi = s.plus.y() < s.minus.y() ? s.minus : s.plus;
  EXPECT_LT((lo - Vector3d(3, -4, 0)).norm(), 1e-12);
  EXPECT_LT((hi - Vector3d(3, 4, 0)).norm(), 1e-12);
  // plane ∩ sphere (eq. 8): the sphere |x| = 5 and the plane z = 3 give the circle of radius 4
  const Vector plane3 = planeDual({0, 0, 1}, 3);
  const auto c8 = dual(wedge(plane3, s_j));
  const auto pp2 = meet(grade<3>(c8), wedge(wedge(wedge(e0, e1), e3), eInf));  // with the plane y = 0
  const PointPairSplit s2 = split(pp2);
  ASSERT_TRUE(s2.real());
  EXPECT_NEAR(std::abs(s2.plus.x()), 4.0, 1e-12);
  EXPECT_NEAR(s2.plus.z(), 3.0, 1e-12);
  EXPECT_NEAR(s2.plus.x(), -s2.minus.x(), 1e-12);
  // spheres too far apart: an imaginary pair
  const auto far = grade<3>(dual(wedge(sphere({0, 0, 0}, 1), sphere({5, 0, 0}, 1))));
  EXPECT_FALSE(split(meet(far, pi_z)).real());
}

TEST(Entities, PointPairSplitRecoversBothPoints) {
  std::mt19937 rng(17);
  for (int i = 0; i < 500; ++i) {
    const Vector3d a = randomPoint(rng), b = randomPoint(rng);
    const PointPairSplit s = split(pointPair(point(a), point(b)));  // Pp* = x1 ∧ x2
    ASSERT_TRUE(s.real());
    const bool order = (s.plus - a).norm() < (s.plus - b).norm();
    EXPECT_LT(((order ? s.plus : s.minus) - a).norm(), 1e-9);
    EXPECT_LT(((order ? s.minus : s.plus) - b).norm(), 1e-9);
  }
}

TEST(Entities, DirectionsAndAngles) {
  const Vector3d a(10, 20, 30), b(-5, 2, 7);
  EXPECT_LT((lineDirection(line(point(a), point(b))) - (a - b)).norm(), 1e-9);  // eq. (17)
  const Vector3d n = planeNormal(wedge(wedge(wedge(e0, e1), e2), eInf));        // eq. (18)
  EXPECT_NEAR(std::abs(n.normalized().z()), 1.0, 1e-15);
  EXPECT_NEAR(angle(Vector3d::UnitX(), Vector3d::UnitY(), Vector3d::UnitZ()), M_PI / 2, 1e-15);   // eq. (12)
  EXPECT_NEAR(angle(Vector3d::UnitY(), Vector3d::UnitX(), Vector3d::UnitZ()), -M_PI / 2, 1e-15);
  EXPECT_NEAR(angle(Vector3d(1, 0, 0), Vector3d(-1, 1e-9, 0), Vector3d::UnitZ()), M_PI, 1e-8);
  EXPECT_NEAR(angle(Vector3d(1, 1, 0), Vector3d(1, 0, 0), Vector3d::UnitZ()), -M_PI / 4, 1e-15);
}
