#include "sabci/kinematics/cga_ik.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "sabci/cga/entities.hpp"
#include "sabci/kinematics/table2.hpp"

namespace sabci::kinematics {

using namespace sabci::cga;

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

std::string mm3(const Eigen::Vector3d& v) {
  char b[96];
  std::snprintf(b, sizeof b, "[%.1f, %.1f, %.1f] mm", v.x(), v.y(), v.z());
  return b;
}

}  // namespace

Result<IkSolution> CgaIk::solve(const Eigen::Vector3d& x_e, Elbow elbow, Base base) const {
  return solveImpl(x_e, elbow, base, false);
}

Result<IkSolution> CgaIk::solveAny(const Eigen::Vector3d& x_e) const {
  auto facing = solveImpl(x_e, Elbow::kUp, Base::kFacing, true);
  if (facing.ok() || !x_e.allFinite()) return facing;
  if (auto away = solveImpl(x_e, Elbow::kUp, Base::kTurnedAway, true); away.ok()) return away;
  return facing;
}

Result<IkSolution> CgaIk::solveImpl(const Eigen::Vector3d& x_e, Elbow elbow, Base base, bool other_elbow_allowed) const {
  const CgaParameters& g = model_->cga();
  if (!x_e.allFinite()) return makeError(ErrorCode::kRefused, "target is not a finite point");
  const double horizontal = x_e.head<2>().norm();
  if (horizontal < 1e-6)
    return makeError(ErrorCode::kUnreachable, "target " + mm3(x_e) + " is on the z axis: the plane π_e is undefined");

  const Point xe = point(x_e);
  const auto pi_e = wedge(wedge(wedge(e0, e3), xe), eInf);  // eq. (4)
  const auto pi_b = wedge(wedge(wedge(e0, e1), e2), eInf);  // eq. (5)
  const auto pi_e_dual = grade<1>(dual(pi_e));
  const auto pi_b_dual = grade<1>(dual(pi_b));

  // x_h: s0 = sphere(origin, L_a) (eq. 6) -> c0 = (π_e* ∧ s0*)* (eq. 8) -> Pp0 = (c0* ∧ π_b*)* (eq. 9).
  const auto s0 = e0 - (0.5 * g.la_mm * g.la_mm) * eInf;
  const auto c0 = grade<3>(dual(wedge(pi_e_dual, s0)));
  const auto pp0 = grade<2>(dual(wedge(grade<2>(dual(c0)), pi_b_dual)));
  const PointPairSplit h = split(pp0);  // eq. (10)
  if (!h.real()) return makeError(ErrorCode::kUnreachable, "no x_h for target " + mm3(x_e));
  const bool away = base == Base::kTurnedAway;
  const Eigen::Vector2d toward = x_e.head<2>() / horizontal;
  // facing: the point on the target's side; turned away (θ0 + π): the other one
  const bool plus_toward = h.plus.head<2>().dot(toward) >= h.minus.head<2>().dot(toward);
  const Eigen::Vector3d x_h = plus_toward != away ? h.plus : h.minus;
  // the arm's own forward direction in π_e: towards the target, or away from it
  const Eigen::Vector2d forward = away ? Eigen::Vector2d(-toward) : toward;

  // J2: s1 = sphere(J1, L_2), s_h = sphere(x_h, L_b) -> c2 (eq. 7) -> Pp2 = c2 ∩ π_e (eq. 9).
  const Vector s1 = sphere(g.x1_mm, g.l2_mm);
  const Vector sh = sphere(x_h, g.lb_mm);
  const auto c2 = grade<3>(dual(wedge(s1, sh)));
  const auto pp2 = grade<2>(dual(wedge(grade<2>(dual(c2)), pi_e_dual)));
  const PointPairSplit j2s = split(pp2);
  if (!j2s.real()) return makeError(ErrorCode::kUnreachable, "no J2 for target " + mm3(x_e));
  const Eigen::Vector3d j2 = j2s.plus.z() >= j2s.minus.z() ? j2s.plus : j2s.minus;

  // J3: s2 = sphere(J2, L_3), s_e = sphere(x_e, L_4) -> c3 (eq. 7) -> Pp3 = c3 ∩ π_e (eq. 9).
  const Vector s2 = sphere(j2, g.l3_mm);
  const Vector se = sphere(x_e, g.l4_mm);
  const auto c3 = grade<3>(dual(wedge(s2, se)));
  const auto pp3 = grade<2>(dual(wedge(grade<2>(dual(c3)), pi_e_dual)));
  const PointPairSplit j3s = split(pp3);
  if (!j3s.real()) {
    const double d = (x_e - j2).norm();
    char b[200];
    std::snprintf(b, sizeof b, "target %s is out of reach: %.1f mm from J2, the arm reaches %.1f to %.1f mm",
                  mm3(x_e).c_str(), d, std::abs(g.l3_mm - g.l4_mm), g.l3_mm + g.l4_mm);
    return makeError(ErrorCode::kUnreachable, b);
  }
  // In-plane "up" side of J2 -> x_e: d rotated +90° in the (horizontal, z) coordinates of π_e.
  const Eigen::Vector3d u(forward.x(), forward.y(), 0.0);
  const Eigen::Vector3d d = x_e - j2;
  const Eigen::Vector3d up_side = -d.z() * u + d.dot(u) * Eigen::Vector3d::UnitZ();
  const bool plus_is_up = (j3s.plus - j2).dot(up_side) >= (j3s.minus - j2).dot(up_side);
  // eq. (18), orients Table II's angles; reversed with the base turned by π
  const Eigen::Vector3d normal = (away ? -1.0 : 1.0) * planeNormal(pi_e).normalized();

  // Table II angles and limits for one choice of J3; returns the index of a joint out of limits,
  // or -1. θ0 does not depend on the elbow; θ3 (the one most often out of limits) comes first.
  IkSolution s;
  s.target_mm = x_e;
  s.base = base;
  const auto& ref = model_->cga();
  auto urdfAngle = [&](int k) { return ref.sign[k] * wrapAngle(s.theta[k] - ref.theta_ref[k]); };
  auto outside = [&](int k) {
    const auto& j = model_->solvedJoint(static_cast<JointIndex>(k));
    return !(s.urdf_q[k] >= j.lower_rad - 1e-12 && s.urdf_q[k] <= j.upper_rad + 1e-12);
  };
  s.theta[kJ0] = angle(Eigen::Vector3d::UnitY(), normal, Eigen::Vector3d::UnitZ());  // Table II, k = 0
  s.urdf_q[kJ0] = urdfAngle(kJ0);
  const Point p1 = point(g.x1_mm), p2 = point(j2), pe = xe;
  const Eigen::Vector3d d12 = lineDirection(line(p1, p2));  // eqs. (14), (17)
  auto finish = [&](Elbow which) {
    s.elbow = which;
    s.points = ArmPoints{g.x1_mm, j2, (plus_is_up == (which == Elbow::kUp)) ? j3s.plus : j3s.minus, x_e};
    if (outside(kJ0)) return static_cast<int>(kJ0);
    const Point p3 = point(s.points.j3);
    const Eigen::Vector3d d23 = lineDirection(line(p2, p3));  // eqs. (15), (17)
    const Eigen::Vector3d d3e = lineDirection(line(p3, pe));  // eqs. (16), (17)
    s.theta[kJ3] = angle(d23, d3e, normal);                    // Table II, k = 3
    s.urdf_q[kJ3] = urdfAngle(kJ3);
    if (outside(kJ3)) return static_cast<int>(kJ3);
    s.theta[kJ2] = angle(d12, d23, normal);  // Table II, k = 2
    s.urdf_q[kJ2] = urdfAngle(kJ2);
    return outside(kJ2) ? static_cast<int>(kJ2) : -1;
  };
  const int bad = finish(elbow);
  if (bad < 0) return s;
  const IkSolution first = s;
  if (other_elbow_allowed && finish(elbow == Elbow::kUp ? Elbow::kDown : Elbow::kUp) < 0) return s;
  const auto& j = model_->solvedJoint(static_cast<JointIndex>(bad));
  char b[240];
  std::snprintf(b, sizeof b, "target %s needs %s = %.1f°, outside its limits [%.1f, %.1f]° (elbow %s%s)",
                mm3(x_e).c_str(), j.name.c_str(), first.urdf_q[bad] * kDeg, j.lower_rad * kDeg, j.upper_rad * kDeg,
                elbow == Elbow::kUp ? "up" : "down", away ? ", base turned away" : "");
  return makeError(ErrorCode::kRefused, b);
}

}  // namespace sabci::kinematics
