#include "sabci/linalg/spd.hpp"

#include <cstdlib>
#include <cstring>

#include "kernels.hpp"

namespace sabci::linalg {

namespace {

const Kernel& chooseKernel() {
#if defined(SABCI_HAVE_AVX2_KERNEL)
  const char* forced = std::getenv("SABCI_KERNELS");
  const bool baseline_forced = forced && std::strcmp(forced, "baseline") == 0;
  __builtin_cpu_init();
  if (!baseline_forced && __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return avx2::kKernel;
#endif
  return baseline::kKernel;
}

const Kernel& kernel() {
  static const Kernel& k = chooseKernel();
  return k;
}

}  // namespace

void eigenSymmetric(const MatrixXd& a, VectorXd& values, MatrixXd& vectors) {
  const auto n = a.rows();
  values.resize(n);
  vectors.resize(n, n);
  kernel().eigen(n, a.data(), values.data(), vectors.data());
}

VectorXd eigenvaluesSymmetric(const MatrixXd& a) {
  VectorXd values(a.rows());
  kernel().eigen(a.rows(), a.data(), values.data(), nullptr);
  return values;
}

MatrixXd fromEigen(const MatrixXd& u, const VectorXd& d) {
  MatrixXd out(u.rows(), u.rows());
  kernel().from_eigen(u.rows(), u.data(), d.data(), out.data());
  return out;
}

void congruence(const MatrixXd& w, const MatrixXd& c, MatrixXd& out) {
  out.resize(w.rows(), w.rows());
  kernel().congruence(w.rows(), w.data(), c.data(), out.data());
}

MatrixXd congruence(const MatrixXd& w, const MatrixXd& c) {
  MatrixXd out;
  congruence(w, c, out);
  return out;
}

MatrixXd inBasis(const MatrixXd& u, const MatrixXd& x) {
  MatrixXd out(u.rows(), u.rows());
  kernel().in_basis(u.rows(), u.data(), x.data(), out.data());
  return out;
}

MatrixXd fromBasis(const MatrixXd& u, const MatrixXd& x) {
  MatrixXd out(u.rows(), u.rows());
  kernel().from_basis(u.rows(), u.data(), x.data(), out.data());
  return out;
}

MatrixXd product(const MatrixXd& a, const MatrixXd& b) {
  MatrixXd out(a.rows(), a.rows());
  kernel().product(a.rows(), a.data(), b.data(), out.data());
  return out;
}

const char* kernelName() { return kernel().name; }

}  // namespace sabci::linalg
