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

// Every replaceable allocation function, so that new and delete always pair (also under ASan).
namespace {
void* counted(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(n ? n : 1);
}
void* countedAligned(std::size_t n, std::align_val_t a) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  const auto al = static_cast<std::size_t>(a);
  return std::aligned_alloc(al, (n + al - 1) / al * al);
}
}  // namespace
void* operator new(std::size_t n) {
  if (void* p = counted(n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  if (void* p = counted(n)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return counted(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return counted(n); }
void* operator new(std::size_t n, std::align_val_t a) {
  if (void* p = countedAligned(n, a)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) {
  if (void* p = countedAligned(n, a)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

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
