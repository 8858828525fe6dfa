// The paper's CGA inverse kinematics against forward kinematics from the URDF.
#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>
#include <random>

#include "sabci/common/paths.hpp"
#include "sabci/kinematics/cga_ik.hpp"
#include "sabci/kinematics/servo_ticks.hpp"
#include "sabci/kinematics/table2.hpp"

using namespace sabci;
using namespace sabci::kinematics;
using Eigen::Vector3d;

namespace {
const ArmModel& arm() {
  static const ArmModel m = ArmModel::fromUrdfFile(paths::resourcesDir() / "robot" / "ax18a_arm.urdf");
  return m;
}
constexpr double kDeg = std::numbers::pi / 180.0;
}  // namespace

TEST(ArmModel, LengthsOfTheCgaModelComeFromTheUrdf) {
  const CgaParameters& g = arm().cga();
  EXPECT_LT((g.x1_mm - Vector3d(0, 0, 36)).norm(), 1e-9);  // J1 at [0, 0, 36] mm (section 2.2.1)
  EXPECT_NEAR(g.la_mm, 12.0, 1e-9);
  EXPECT_NEAR(g.lb_mm, 76.0, 1e-9);
  EXPECT_NEAR(g.l2_mm, std::hypot(12.0, 40.0), 1e-9);
  EXPECT_NEAR(g.l3_mm, 220.0, 1e-9);
  EXPECT_NEAR(g.l4_mm, 240.0, 1e-9);
  EXPECT_EQ(arm().effectorLink(), "tool_point");
  EXPECT_EQ(arm().jointName(kJ0), "J0");
  EXPECT_EQ(arm().jointName(kJ2), "J2");
  EXPECT_EQ(arm().jointName(kJ3), "J3");
  EXPECT_EQ(arm().wristJoint(), "J4");
  EXPECT_EQ(arm().gripperJoint(), "J5");
}

TEST(ArmModel, ForwardKinematicsOfTheZeroPoseIsStraightUp) {
  const ArmPoints p = arm().points({0, 0, 0});
  EXPECT_LT((p.e - Vector3d(0, 12, 36 + 40 + 220 + 240)).norm(), 1e-9);
  // J2 tips the arm forward (+y) for positive angles: the URDF axis is -x.
  const Vector3d e = arm().effector({0, std::numbers::pi / 2, 0});
  EXPECT_LT((e - Vector3d(0, 12 + 460, 76)).norm(), 1e-9);
}

TEST(ArmModel, TableTwoAnglesRoundTrip) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int i = 0; i < 1000; ++i) {
    const ArmAngles q{u(rng), u(rng), u(rng)};
    const ArmAngles back = arm().toUrdf(arm().toTable2(q));
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(back[k], q[k], 1e-12);
  }
}

TEST(CgaIk, PaperHomeAndTargetAreReachable) {
  const CgaIk ik(arm());
  for (const Vector3d t : {Vector3d(0, 155.5, 284.3), Vector3d(0, 300, -49)}) {
    const auto r = ik.solve(t);
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_LT((arm().effector(r->urdf_q) - t).norm(), 1e-6);
    EXPECT_NEAR((r->points.j3 - r->points.j2).norm(), 220.0, 1e-6);
    EXPECT_NEAR((r->points.e - r->points.j3).norm(), 240.0, 1e-6);
    EXPECT_GT(r->points.j3.z(), r->points.j2.z());  // elbow up
  }
  // Home straight ahead: J0 = 0 in the URDF, and θ0 is the Table II angle from e2 to π_e's normal.
  const auto home = ik.solve({0, 155.5, 284.3});
  EXPECT_NEAR(home->urdf_q[kJ0], 0.0, 1e-12);
  EXPECT_NEAR(std::abs(home->theta[0]), std::numbers::pi / 2, 1e-12);
}

TEST(CgaIk, ForwardOfInverseIsTheTargetFor100kRandomReachableTargets) {
  // Targets are sampled through FK of random joint values within limits. The paper's
  // construction faces the target (x_h on the target's side of the base axis), so every
  // sample whose arm faces its effector must be solved, and one of its two elbow solutions
  // must be q itself. Samples that reach over the top to behind the base are solved too where
  // a facing configuration exists within limits, and then checked the same way.
  const CgaIk ik(arm());
  std::mt19937_64 rng(2024);
  auto uniform = [&](const ChainJoint& j) { return std::uniform_real_distribution<double>(j.lower_rad, j.upper_rad)(rng); };
  int facing = 0, matched_q = 0, overhead = 0, overhead_solved = 0;
  double worst = 0.0;
  while (facing < 100000) {
    const ArmAngles q{uniform(arm().solvedJoint(kJ0)), uniform(arm().solvedJoint(kJ2)), uniform(arm().solvedJoint(kJ3))};
    const ArmPoints pts = arm().points(q);
    const Vector3d p = pts.e;
    if (p.head<2>().norm() < 1.0) continue;  // on the z axis: refused by design (π_e undefined)
    const bool faces = p.head<2>().dot(pts.j2.head<2>()) > 0;
    const auto up = ik.solve(p, Elbow::kUp), down = ik.solve(p, Elbow::kDown);
    for (const auto* r : {&up, &down}) {
      if (!r->ok()) continue;
      const double err = (arm().effector((*r)->urdf_q) - p).norm();
      worst = std::max(worst, err);
      ASSERT_LT(err, 1e-6) << "target " << p.transpose();
    }
    if (!faces) {
      ++overhead;
      overhead_solved += up.ok() || down.ok();
      continue;
    }
    ++facing;
    ASSERT_TRUE(up.ok() || down.ok()) << "target from FK not solved: " << p.transpose() << ": "
                                      << up.error().message;
    bool same = false;
    for (const auto* r : {&up, &down})
      if (r->ok()) {
        double d = 0;
        for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(wrapAngle((*r)->urdf_q[k] - q[k])));
        same = same || d < 1e-7;
      }
    matched_q += same;
  }
  EXPECT_EQ(matched_q, facing);
  RecordProperty("worst_fk_ik_error_mm", std::to_string(worst));
  RecordProperty("overhead_samples_solved", std::to_string(overhead_solved) + "/" + std::to_string(overhead));
  std::printf("worst |FK(IK(p)) - p| = %.3g mm over %d facing samples; %d/%d overhead samples solved facing\n", worst,
              facing, overhead_solved, overhead);
}

TEST(CgaIk, RefusesWithAReasonInsteadOfNaN) {
  const CgaIk ik(arm());
  const auto on_axis = ik.solve({0, 0, 200});
  ASSERT_FALSE(on_axis.ok());
  EXPECT_EQ(on_axis.error().code, ErrorCode::kUnreachable);
  EXPECT_NE(on_axis.error().message.find("z axis"), std::string::npos);

  const auto far = ik.solve({0, 600, -49});
  ASSERT_FALSE(far.ok());
  EXPECT_NE(far.error().message.find("out of reach"), std::string::npos) << far.error().message;

  const auto close = ik.solve({0, 12, 70});  // a few mm from J2: closer than |L3 - L4| allows
  ASSERT_FALSE(close.ok());

  const auto behind = ik.solve({0, -300, -49});  // needs J0 = 180°, beyond the servo's range
  ASSERT_FALSE(behind.ok());
  EXPECT_EQ(behind.error().code, ErrorCode::kRefused);
  EXPECT_NE(behind.error().message.find("J0"), std::string::npos) << behind.error().message;

  EXPECT_FALSE(ik.solve({NAN, 1, 1}).ok());
}

TEST(CgaIk, MostOfTheTableSquareIsReachable) {
  const CgaIk ik(arm());
  int reachable = 0, total = 0;
  for (int x = -200; x <= 200; x += 10)
    for (int y = 0; y <= 400; y += 10) {
      ++total;
      reachable += ik.solveAny(Vector3d(x, y, -49)).ok();
    }
  EXPECT_GT(reachable, total * 3 / 4);
  RecordProperty("table_reachable_fraction", std::to_string(double(reachable) / total));
}

TEST(ServoTicks, CentreAndRangeOfTheAx18a) {
  const rig::Servo s{"J0", 1, 1, 0.0};
  EXPECT_EQ(angleToTicks(0.0, s), 512);
  EXPECT_EQ(angleToTicks(90 * kDeg, s), 512 + 307);     // 90 / 0.29297 = 307.2
  EXPECT_EQ(angleToTicks(-90 * kDeg, s), 512 - 307);
  EXPECT_FALSE(angleToTicks(151 * kDeg, s).has_value());
  const rig::Servo flipped{"J2", 2, -1, 10.0};
  EXPECT_EQ(angleToTicks(-10 * kDeg, flipped), 512);
  EXPECT_EQ(angleToTicks(20 * kDeg, flipped), 512 - 102);  // -(20+10)/0.29297 = -102.4
  EXPECT_NEAR(ticksToAngle(*angleToTicks(33 * kDeg, flipped), flipped), 33 * kDeg, 0.3 * kDeg);
}

// Issue 19 (item 6): with the turned-away branch (θ0 + π, over the top), FK(IK(p)) = p for
// (nearly) every target FK reaches within the limits; the facing solution is still preferred.
TEST(CgaIk, TheTurnedAwayBranchSolvesWhatTheArmReachesOverTheTop) {
  const CgaIk ik(arm());
  std::mt19937_64 rng(7);
  auto uniform = [&](const ChainJoint& j) { return std::uniform_real_distribution<double>(j.lower_rad, j.upper_rad)(rng); };
  int samples = 0, solved = 0, away = 0, overhead = 0, overhead_q = 0;
  double worst = 0;
  std::vector<std::string> unsolved;
  while (samples < 100000) {
    const ArmAngles q{uniform(arm().solvedJoint(kJ0)), uniform(arm().solvedJoint(kJ2)), uniform(arm().solvedJoint(kJ3))};
    const ArmPoints pts = arm().points(q);
    const Vector3d p = pts.e;
    if (p.head<2>().norm() < 1.0) continue;
    ++samples;
    const auto r = ik.solveAny(p);
    if (!r.ok()) {
      if (unsolved.size() < 5) unsolved.push_back(r.error().message);
      continue;
    }
    const double err = (arm().effector(r->urdf_q) - p).norm();
    worst = std::max(worst, err);
    ASSERT_LT(err, 1e-6) << "target " << p.transpose() << (r->base == Base::kTurnedAway ? " (turned away)" : "");
    ++solved;
    away += r->base == Base::kTurnedAway;
    if (p.head<2>().dot(pts.j2.head<2>()) <= 0) {  // the sample reached over the top
      ++overhead;
      bool same = false;
      for (Elbow e : {Elbow::kUp, Elbow::kDown})
        for (Base b : {Base::kFacing, Base::kTurnedAway})
          if (auto s = ik.solve(p, e, b); s.ok()) {
            double d = 0;
            for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(wrapAngle(s->urdf_q[k] - q[k])));
            same = same || d < 1e-7;
          }
      overhead_q += same;
    }
  }
  std::printf("%d/%d FK-sampled targets solved (%d turned away), worst %.3g mm; %d/%d over-the-top samples' q found\n",
              solved, samples, away, worst, overhead_q, overhead);
  for (const auto& u : unsolved) std::printf("  unsolved: %s\n", u.c_str());
  EXPECT_GE(solved, 99 * samples / 100);
  EXPECT_GT(away, 0);
  EXPECT_EQ(overhead_q, overhead) << "every over-the-top sample's own joint values are one of the branches";
}
