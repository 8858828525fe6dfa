// "A solve must not allocate": count heap allocations made while solving.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "sabci/common/paths.hpp"
#include "sabci/kinematics/cga_ik.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

TEST(CgaIk, SolveDoesNotAllocate) {
  using namespace sabci::kinematics;
  const ArmModel model = ArmModel::fromUrdfFile(sabci::paths::resourcesDir() / "robot" / "ax18a_arm.urdf");
  const CgaIk ik(model);
  double sink = 0;
  const long before = g_allocations.load();
  for (int i = 0; i < 1000; ++i) {
    const auto r = ik.solve(Eigen::Vector3d(-150 + 0.3 * i, 250, -49));
    sink += r.ok() ? r->urdf_q[0] : 0.0;
  }
  const long after = g_allocations.load();
  EXPECT_EQ(after - before, 0);
  EXPECT_NE(sink, 0.0);
}
