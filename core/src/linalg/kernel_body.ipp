// The body of a kernel (kernels.hpp), compiled once per instruction set: spd_baseline.cpp and
// avx2/spd_avx2.cpp include it inside their own namespace, SABCI_KERNEL_NS.
#include <Eigen/Dense>

namespace sabci::linalg::SABCI_KERNEL_NS {

namespace {

using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic>;
using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1>;

void eigen(long n, const double* a, double* values, double* vectors) {
  const Eigen::Map<const Mat> A(a, n, n);
  const Eigen::SelfAdjointEigenSolver<Mat> es(A, vectors ? Eigen::ComputeEigenvectors : Eigen::EigenvaluesOnly);
  Eigen::Map<Vec>(values, n) = es.eigenvalues();
  if (vectors) Eigen::Map<Mat>(vectors, n, n) = es.eigenvectors();
}

void fromEigen(long n, const double* u, const double* d, double* out) {
  const Eigen::Map<const Mat> U(u, n, n);
  const Eigen::Map<const Vec> D(d, n);
  const Mat ud = U * D.asDiagonal();
  Mat r;
  r.noalias() = ud * U.transpose();
  Eigen::Map<Mat>(out, n, n) = (r + r.transpose()) * 0.5;  // symmetric to the last bit
}

void congruence(long n, const double* w, const double* c, double* out) {
  const Eigen::Map<const Mat> W(w, n, n), C(c, n, n);
  const Mat wc = W * C;
  Mat r;
  r.noalias() = wc * W;
  Eigen::Map<Mat>(out, n, n) = (r + r.transpose()) * 0.5;
}

void inBasis(long n, const double* u, const double* x, double* out) {
  const Eigen::Map<const Mat> U(u, n, n), X(x, n, n);
  const Mat xu = X * U;
  Eigen::Map<Mat>(out, n, n).noalias() = U.transpose() * xu;
}

void fromBasis(long n, const double* u, const double* x, double* out) {
  const Eigen::Map<const Mat> U(u, n, n), X(x, n, n);
  const Mat ux = U * X;
  Eigen::Map<Mat>(out, n, n).noalias() = ux * U.transpose();
}

void product(long n, const double* a, const double* b, double* out) {
  const Eigen::Map<const Mat> A(a, n, n), B(b, n, n);
  Eigen::Map<Mat>(out, n, n).noalias() = A * B;
}

}  // namespace

extern const Kernel kKernel;
const Kernel kKernel{SABCI_KERNEL_NAME, &eigen, &fromEigen, &congruence, &inBasis, &fromBasis, &product};

}  // namespace sabci::linalg::SABCI_KERNEL_NS
