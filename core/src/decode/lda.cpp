#include "sabci/decode/lda.hpp"

#include <Eigen/Cholesky>
#include <algorithm>

namespace sabci::decode {

double ledoitWolfShrinkage(const Eigen::MatrixXd& Xc) {
  const double n = static_cast<double>(Xc.rows());
  const Eigen::Index p = Xc.cols();
  const Eigen::MatrixXd S = Xc.transpose() * Xc / n;
  const double nu = S.trace() / static_cast<double>(p);
  const double d2 = (S - nu * Eigen::MatrixXd::Identity(p, p)).squaredNorm();
  if (d2 <= 0) return 0.0;
  double b2 = 0;
  for (Eigen::Index i = 0; i < Xc.rows(); ++i) {
    const Eigen::VectorXd x = Xc.row(i).transpose();
    b2 += (x * x.transpose() - S).squaredNorm();
  }
  b2 /= n * n;
  return std::clamp(b2 / d2, 0.0, 1.0);
}

namespace {

// Shrinkage LDA through the n x n Gram matrix when there are more features than samples
// (tangent-space vectors of 64 channels have 2080): the Ledoit-Wolf factor and the solve with
// (1-γ)S + γνI by the Woodbury identity cost O(n² p) instead of O(p³).
Lda fitShrunkDual(const Eigen::MatrixXd& Xc, const Eigen::VectorXd& diff, double dof) {
  const double n = static_cast<double>(Xc.rows());
  const auto p = static_cast<double>(Xc.cols());
  const Eigen::MatrixXd G = Xc * Xc.transpose();  // n x n
  // Ledoit-Wolf with S = Xcᵀ Xc / n: ||S||² = ||G||²/n², xᵢᵀ S xᵢ = Σⱼ Gᵢⱼ² / n, tr S = tr G / n.
  const double s2 = G.squaredNorm() / (n * n), nu = G.trace() / n / p;
  double b2 = 0;
  for (Eigen::Index i = 0; i < G.rows(); ++i) b2 += G(i, i) * G(i, i) - 2.0 * G.row(i).squaredNorm() / n + s2;
  b2 /= n * n;
  const double d2 = s2 - nu * nu * p;
  Lda m;
  m.shrinkage = d2 > 0 ? std::clamp(b2 / d2, 0.0, 1.0) : 1.0;
  // Σ = (1-γ) Xcᵀ Xc / dof + γ ν' I with ν' the mean variance of the unbiased S.
  const double nu_u = G.trace() / dof / p;
  const double g = m.shrinkage, lam = g * nu_u, c = (1 - g) / dof;
  if (c <= 0) {
    m.w = diff / lam;
    return m;
  }
  // (λI + c XᵀX)⁻¹ v = (v - c Xᵀ (I + c X Xᵀ/λ)⁻¹ X v / λ) / λ
  const Eigen::MatrixXd inner = Eigen::MatrixXd::Identity(G.rows(), G.cols()) + (c / lam) * G;
  const Eigen::VectorXd xv = Xc * diff;
  m.w = (diff - (c / lam) * Xc.transpose() * inner.ldlt().solve(xv)) / lam;
  return m;
}

}  // namespace

Lda fitLda(const Eigen::MatrixXd& X, const std::vector<int>& y, bool shrink) {
  const Eigen::Index p = X.cols();
  Eigen::VectorXd mu[2] = {Eigen::VectorXd::Zero(p), Eigen::VectorXd::Zero(p)};
  int n[2] = {0, 0};
  for (Eigen::Index i = 0; i < X.rows(); ++i) {
    mu[y[static_cast<std::size_t>(i)]] += X.row(i).transpose();
    ++n[y[static_cast<std::size_t>(i)]];
  }
  for (int c = 0; c < 2; ++c) mu[c] /= std::max(1, n[c]);
  Eigen::MatrixXd Xc(X.rows(), p);
  for (Eigen::Index i = 0; i < X.rows(); ++i) Xc.row(i) = X.row(i) - mu[y[static_cast<std::size_t>(i)]].transpose();
  const double dof = static_cast<double>(std::max<Eigen::Index>(1, X.rows() - 2));
  if (shrink && p > X.rows()) {
    Lda d = fitShrunkDual(Xc, mu[1] - mu[0], dof);
    d.b = -d.w.dot(mu[0] + mu[1]) / 2.0;
    return d;
  }
  Eigen::MatrixXd S = Xc.transpose() * Xc / dof;
  Lda m;
  if (shrink) {
    m.shrinkage = ledoitWolfShrinkage(Xc);
    const double nu = S.trace() / static_cast<double>(p);
    S = (1 - m.shrinkage) * S + m.shrinkage * nu * Eigen::MatrixXd::Identity(p, p);
  } else {
    S += 1e-10 * (S.trace() / static_cast<double>(p) + 1e-12) * Eigen::MatrixXd::Identity(p, p);  // numerically safe
  }
  m.w = S.ldlt().solve(mu[1] - mu[0]);
  m.b = -m.w.dot(mu[0] + mu[1]) / 2.0;
  return m;
}

}  // namespace sabci::decode
