// The linear-algebra kernels (core/src/linalg) against plain references: the eigendecomposition
// reconstructs its matrix with orthonormal vectors and the eigenvalues of a matrix built from known
// ones; U diag(d) Uᵀ, W C W, Uᵀ X U, U X Uᵀ and A B against Eigen's own products written out; and
// the AVX2 + FMA kernel gives the baseline's numbers to rounding on the same inputs (where this
// processor has AVX2; the kernel chosen at start-up is named).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstring>
#include <random>

#include "linalg/kernels.hpp"
#include "sabci/linalg/spd.hpp"

using Eigen::MatrixXd;
using Eigen::VectorXd;
namespace linalg = sabci::linalg;

namespace {
MatrixXd randomSpd(int n, std::mt19937_64& rng, int samples) {
  std::normal_distribution<double> g;
  MatrixXd a(n, samples);
  for (int i = 0; i < a.rows(); ++i)
    for (int j = 0; j < a.cols(); ++j) a(i, j) = g(rng);
  return a * a.transpose() / samples;
}
MatrixXd randomMatrix(int n, std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  MatrixXd a(n, n);
  for (int i = 0; i < a.size(); ++i) a.data()[i] = g(rng);
  return a;
}
// The kernels this processor can run: the baseline, and AVX2 where it has it.
std::vector<const linalg::Kernel*> runnableKernels() {
  std::vector<const linalg::Kernel*> k{&linalg::baseline::kKernel};
#if defined(__x86_64__)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) k.push_back(&linalg::avx2::kKernel);
#endif
  return k;
}
}  // namespace

TEST(Linalg, TheEigendecompositionReconstructsItsMatrix) {
  std::mt19937_64 rng(1);
  for (const auto* k : runnableKernels())
    for (int n : {1, 3, 16, 64}) {
      const MatrixXd a = randomSpd(n, rng, 5 * n);
      VectorXd w(n);
      MatrixXd u(n, n);
      k->eigen(n, a.data(), w.data(), u.data());
      EXPECT_LT((u * w.asDiagonal() * u.transpose() - a).norm() / a.norm(), 1e-13) << k->name << " n=" << n;
      EXPECT_LT((u.transpose() * u - MatrixXd::Identity(n, n)).norm(), 1e-13) << k->name << " n=" << n;
      for (int i = 1; i < n; ++i) EXPECT_LE(w(i - 1), w(i)) << "ascending";
    }
}

TEST(Linalg, EigenvaluesOfAMatrixBuiltFromKnownOnes) {
  std::mt19937_64 rng(2);
  const int n = 64;
  const MatrixXd q = randomMatrix(n, rng).householderQr().householderQ();  // a random rotation
  VectorXd known = VectorXd::LinSpaced(n, -3, 3).array().exp();            // e^-3 .. e^3
  known(10) = known(11);                                                   // and a double one
  const MatrixXd a = q * known.asDiagonal() * q.transpose();
  for (const auto* k : runnableKernels()) {
    VectorXd w(n);
    k->eigen(n, a.data(), w.data(), nullptr);
    VectorXd sorted = known;
    std::sort(sorted.data(), sorted.data() + n);
    EXPECT_LT((w - sorted).cwiseAbs().maxCoeff(), 1e-13 * known.maxCoeff()) << k->name;
  }
}

TEST(Linalg, ProductsAreTheWrittenOutProducts) {
  std::mt19937_64 rng(3);
  for (const auto* k : runnableKernels())
    for (int n : {2, 7, 64}) {
      const MatrixXd u = randomMatrix(n, rng), x = randomMatrix(n, rng), s = randomSpd(n, rng, 2 * n),
                     w = randomSpd(n, rng, 3 * n);
      const VectorXd d = VectorXd::LinSpaced(n, 0.5, 2);
      MatrixXd out(n, n);
      const double tol = 1e-13 * n;
      k->from_eigen(n, u.data(), d.data(), out.data());
      EXPECT_LT((out - u * d.asDiagonal() * u.transpose()).norm() / out.norm(), tol) << k->name;
      EXPECT_EQ(out, out.transpose()) << "symmetric by construction";
      k->congruence(n, w.data(), s.data(), out.data());
      EXPECT_LT((out - w * s * w).norm() / out.norm(), tol) << k->name;
      EXPECT_EQ(out, out.transpose());
      k->in_basis(n, u.data(), x.data(), out.data());
      EXPECT_LT((out - u.transpose() * x * u).norm() / out.norm(), tol) << k->name;
      k->from_basis(n, u.data(), x.data(), out.data());
      EXPECT_LT((out - u * x * u.transpose()).norm() / out.norm(), tol) << k->name;
      k->product(n, u.data(), x.data(), out.data());
      EXPECT_LT((out - u * x).norm() / out.norm(), tol) << k->name;
    }
}

TEST(Linalg, TheAvx2KernelGivesTheBaselinesNumbers) {
  const auto kernels = runnableKernels();
  if (kernels.size() < 2) {
    // no AVX2 here: the baseline is the one chosen, and that is what is checked
    EXPECT_STREQ(linalg::kernelName(), "baseline");
    return;
  }
  std::mt19937_64 rng(4);
  const int n = 64;
  const MatrixXd a = randomSpd(n, rng, 320);
  VectorXd w0(n), w1(n);
  MatrixXd u0(n, n), u1(n, n);
  kernels[0]->eigen(n, a.data(), w0.data(), u0.data());
  kernels[1]->eigen(n, a.data(), w1.data(), u1.data());
  EXPECT_LT((w0 - w1).norm() / w0.norm(), 1e-14);
  // eigenvectors up to sign: the functions of A they make agree
  const VectorXd lw0 = w0.array().log(), lw1 = w1.array().log();
  MatrixXd l0(n, n), l1(n, n);
  kernels[0]->from_eigen(n, u0.data(), lw0.data(), l0.data());
  kernels[1]->from_eigen(n, u1.data(), lw1.data(), l1.data());
  EXPECT_LT((l0 - l1).norm() / l0.norm(), 1e-12);
  // the one chosen: AVX2, unless SABCI_KERNELS=baseline
  const char* forced = std::getenv("SABCI_KERNELS");
  EXPECT_STREQ(linalg::kernelName(), forced && std::strcmp(forced, "baseline") == 0 ? "baseline" : "avx2+fma");
}
