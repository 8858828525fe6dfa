// CGA inverse kinematics (paper section 2.2) side by side with Orocos KDL's
// ChainIkSolverPos_LMA (position-only weights), both on the chain of the same URDF, over the
// same random reachable targets (FK of random joint values within limits). Reports time per
// solve and success rate (effector within 1e-3 mm of the target).
#include <benchmark/benchmark.h>

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <random>

#include "sabci/common/paths.hpp"
#include "sabci/kinematics/cga_ik.hpp"

using namespace sabci::kinematics;

namespace {

const ArmModel& model() {
  static const ArmModel m = ArmModel::fromUrdfFile(sabci::paths::resourcesDir() / "robot" / "ax18a_arm.urdf");
  return m;
}

// The same chain for KDL, in metres: per URDF joint a fixed segment to the joint origin, then
// the joint's rotation about its axis.
KDL::Chain kdlChain() {
  KDL::Chain chain;
  for (const ChainJoint& j : model().chain()) {
    const Eigen::Matrix3d r = j.origin.linear();
    const Eigen::Vector3d t = j.origin.translation() / 1000.0;
    const KDL::Frame origin(KDL::Rotation(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2)),
                            KDL::Vector(t.x(), t.y(), t.z()));
    chain.addSegment(KDL::Segment(j.name + "_origin", KDL::Joint(KDL::Joint::None), origin));
    if (j.type == ChainJoint::Type::kRevolute)
      chain.addSegment(KDL::Segment(j.name, KDL::Joint(j.name, KDL::Vector(0, 0, 0),
                                                       KDL::Vector(j.axis.x(), j.axis.y(), j.axis.z()), KDL::Joint::RotAxis),
                                    KDL::Frame::Identity()));
  }
  return chain;
}

const std::vector<Eigen::Vector3d>& targets() {
  static const std::vector<Eigen::Vector3d> t = [] {
    std::vector<Eigen::Vector3d> out;
    std::mt19937_64 rng(99);
    auto uni = [&](JointIndex k) {
      const auto& j = model().solvedJoint(k);
      return std::uniform_real_distribution<double>(j.lower_rad, j.upper_rad)(rng);
    };
    while (out.size() < 2000) {
      const ArmAngles q{uni(kJ0), uni(kJ2), uni(kJ3)};
      const ArmPoints p = model().points(q);
      if (p.e.head<2>().norm() < 1.0 || p.e.head<2>().dot(p.j2.head<2>()) <= 0) continue;
      out.push_back(p.e);
    }
    return out;
  }();
  return t;
}

void BM_CgaIk(benchmark::State& state) {
  const CgaIk ik(model());
  const auto& ts = targets();
  std::size_t i = 0, ok = 0, n = 0;
  for (auto _ : state) {
    const auto& t = ts[i++ % ts.size()];
    auto r = ik.solveAny(t);
    benchmark::DoNotOptimize(r);
    ++n;
    ok += r.ok();
  }
  // success checked outside the timed loop, on every target
  std::size_t good = 0;
  for (const auto& t : ts) {
    const auto r = ik.solveAny(t);
    good += r.ok() && (model().effector(r->urdf_q) - t).norm() < 1e-3;
  }
  state.counters["success_rate"] = double(good) / ts.size();
  state.counters["solved_in_loop"] = double(ok) / n;
}
BENCHMARK(BM_CgaIk);

void BM_KdlLmaIk(benchmark::State& state) {
  const KDL::Chain chain = kdlChain();
  Eigen::Matrix<double, 6, 1> weights;
  weights << 1, 1, 1, 0, 0, 0;  // position only
  KDL::ChainIkSolverPos_LMA solver(chain, weights);
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::JntArray seed(chain.getNrOfJoints()), out(chain.getNrOfJoints());
  seed(0) = 0.0;
  seed(1) = 0.5;
  seed(2) = 1.0;
  seed(3) = 0.0;
  const auto& ts = targets();
  std::size_t i = 0, good = 0, n = 0;
  for (auto _ : state) {
    const auto& t = ts[i++ % ts.size()];
    const KDL::Frame goal(KDL::Vector(t.x() / 1000.0, t.y() / 1000.0, t.z() / 1000.0));
    const int rc = solver.CartToJnt(seed, goal, out);
    benchmark::DoNotOptimize(rc);
    state.PauseTiming();
    KDL::Frame f;
    fk.JntToCart(out, f);
    const double err_mm = 1000.0 * (f.p - goal.p).Norm();
    good += rc >= 0 && err_mm < 1e-3;
    ++n;
    state.ResumeTiming();
  }
  state.counters["success_rate"] = double(good) / n;
}
BENCHMARK(BM_KdlLmaIk);

}  // namespace

BENCHMARK_MAIN();
