#pragma once
// The dense symmetric linear algebra the decoders spend their time in (issue 33's profile: about
// 70 % of a tangent-space fold is symmetric eigendecompositions of 64 x 64 covariances, 20 %
// matrix products): eigendecomposition, U diag(d) Uᵀ, congruence and products, through a kernel
// chosen once at start-up for the processor (kernels.hpp): the baseline x86-64 build, or the same
// code compiled for AVX2 + FMA where the processor has them (about twice as fast). SABCI_KERNELS=
// baseline in the environment forces the baseline (tests compare the two).
#include <Eigen/Core>

namespace sabci::linalg {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// A = U diag(values) Uᵀ for symmetric A (its lower triangle read), eigenvalues ascending, U
// orthonormal (Eigen's SelfAdjointEigenSolver: Householder tridiagonalisation, implicit QR).
void eigenSymmetric(const MatrixXd& a, VectorXd& values, MatrixXd& vectors);
VectorXd eigenvaluesSymmetric(const MatrixXd& a);
// U diag(d) Uᵀ, symmetric by construction
MatrixXd fromEigen(const MatrixXd& u, const VectorXd& d);
// W C W for symmetric W and C (a whitening: W = M^-½), symmetric by construction
void congruence(const MatrixXd& w, const MatrixXd& c, MatrixXd& out);
MatrixXd congruence(const MatrixXd& w, const MatrixXd& c);
// Uᵀ X U and U X Uᵀ (X in and out of the basis U's columns), and A B, all n x n
MatrixXd inBasis(const MatrixXd& u, const MatrixXd& x);
MatrixXd fromBasis(const MatrixXd& u, const MatrixXd& x);
MatrixXd product(const MatrixXd& a, const MatrixXd& b);

// The kernel in use: "avx2+fma" or "baseline".
const char* kernelName();

}  // namespace sabci::linalg
