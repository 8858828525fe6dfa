// The parts of the Riemannian and logistic pipelines against independent references: the
// Riemannian mean of two SPD matrices is their geodesic midpoint A^½ (A^-½ B A^-½)^½ A^½ (a
// closed form), of commuting ones the geometric mean of the eigenvalues; OAS as scikit-learn's
// formula on a case worked by hand; logistic regression at its optimum satisfies the optimality
// (KKT) conditions of scikit-learn's objective; ROC-AUC on scikit-learn's documented example.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

#include "decode/pipeline_parts.hpp"
#include "sabci/decode/classifier.hpp"
#include "sabci/decode/logistic.hpp"

using namespace sabci::decode;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {
MatrixXd randomSpd(int n, std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  MatrixXd a(n, 3 * n);
  for (int i = 0; i < a.rows(); ++i)
    for (int j = 0; j < a.cols(); ++j) a(i, j) = g(rng);
  return a * a.transpose() / (3.0 * n) + 0.1 * MatrixXd::Identity(n, n);
}
MatrixXd power(const MatrixXd& m, double p) {
  Eigen::SelfAdjointEigenSolver<MatrixXd> es(m);
  return es.eigenvectors() * es.eigenvalues().array().pow(p).matrix().asDiagonal() * es.eigenvectors().transpose();
}
}  // namespace

TEST(Riemann, MeanOfTwoIsTheGeodesicMidpoint) {
  std::mt19937_64 rng(3);
  for (int n : {2, 5, 12}) {
    const MatrixXd a = randomSpd(n, rng), b = randomSpd(n, rng);
    const MatrixXd h = power(a, 0.5), hi = power(a, -0.5);
    const MatrixXd mid = h * power(hi * b * hi, 0.5) * h;
    EXPECT_LT((parts::riemannianMean({a, b}) - mid).norm() / mid.norm(), 1e-8) << n;
    // and the distance to both is half the distance between them
    const double d = parts::riemannDistance2(power(a, -0.5), b);
    EXPECT_NEAR(parts::riemannDistance2(power(mid, -0.5), a), d / 4, 1e-8 * d);
  }
  const MatrixXd d1 = VectorXd::LinSpaced(4, 1, 4).asDiagonal(), d2 = VectorXd::LinSpaced(4, 4, 16).asDiagonal(),
                 d3 = VectorXd::Constant(4, 2).asDiagonal();
  const MatrixXd g = parts::riemannianMean({d1, d2, d3});
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(g(i, i), std::cbrt(d1(i, i) * d2(i, i) * d3(i, i)), 1e-9);
}

TEST(Riemann, TangentVectorIsTheLogMapAtTheReference) {
  std::mt19937_64 rng(5);
  const MatrixXd ref = randomSpd(4, rng), c = randomSpd(4, rng);
  const VectorXd v = parts::tangentVector(power(ref, -0.5), c);
  ASSERT_EQ(v.size(), 10);
  // ‖v‖² is the squared Riemannian distance (the √2 on off-diagonals keeps the norm)
  EXPECT_NEAR(v.squaredNorm(), parts::riemannDistance2(power(ref, -0.5), c), 1e-10);
  EXPECT_NEAR(parts::tangentVector(power(ref, -0.5), ref).norm(), 0.0, 1e-10);
}

// The accelerated mean with linearised rounds (issue 33) against the plain fixed-point iteration
// run to 1e-12: the same mean, and logs equal to the logs found by decomposition at it, both
// within the tolerance, from a start as far as a cross-validation fold's (the mean of a superset).
TEST(Riemann, TheLinearisedRoundsGiveTheMeanAndLogsOfThePlainIteration) {
  std::mt19937_64 rng(11);
  const int n = 24;
  const MatrixXd centre = randomSpd(n, rng);
  std::vector<MatrixXd> all;
  for (int i = 0; i < 30; ++i) {
    const MatrixXd h = power(centre, 0.5);
    MatrixXd dev = randomSpd(n, rng);  // a spread like EEG trials' around their mean
    all.push_back(h * power(dev, 1.5) * h);
  }
  const std::vector<MatrixXd> fold(all.begin(), all.begin() + 24);
  const MatrixXd start = parts::riemannianMean(all, all[0], 1e-12, 200);
  const double tol = 1e-6;
  const parts::MeanAndLogs r = parts::riemannianMeanAndLogs(fold, start, tol);
  const MatrixXd plain = parts::riemannianMean(fold, start, 1e-12, 200);
  EXPECT_LT(std::sqrt(parts::riemannDistance2(power(plain, -0.5), r.mean)), tol);
  EXPECT_LT((r.whiten - power(r.mean, -0.5)).norm() / r.whiten.norm(), 1e-10);
  EXPECT_LT(r.decomposed, r.iterations) << "some rounds were linearised";
  EXPECT_GE(r.decomposed, 1);
  double worst = 0;
  for (std::size_t i = 0; i < fold.size(); ++i) {
    const MatrixXd exact = parts::spdFunction(r.whiten * fold[i] * r.whiten, [](double x) { return std::log(x); });
    worst = std::max(worst, (r.logs[i] - exact).norm());
  }
  EXPECT_LT(worst, tol / 2);  // under half of it, as the .cpp says
  EXPECT_GT(worst, 0.0) << "linearised, not decomposed, in the last round";
}

TEST(Riemann, OasShrinksAsScikitLearnDoes) {
  // 2 channels, 4 samples: S = [[1, 0.5], [0.5, 1]] (1/n, centred); mu = 1, alpha = (1 + 0.25 + 0.25 + 1) / 4 = 0.625,
  // shrinkage = (0.625 + 1) / (5 (0.625 - 1/2)) = 2.6 -> 1: fully shrunk to mu I
  MatrixXd x(2, 4);
  x << 1, -1, 1, -1, 1, -1, 0, 0;
  const MatrixXd s = parts::covariance(x);
  ASSERT_NEAR(s(0, 0), 1.0, 1e-12);
  ASSERT_NEAR(s(0, 1), 0.5, 1e-12);
  ASSERT_NEAR(s(1, 1), 0.5, 1e-12);
  // with S(1,1) = 0.5: mu = 0.75, alpha = (1 + 0.25 + 0.25 + 0.25) / 4 = 0.4375,
  // shrinkage = (0.4375 + 0.5625) / (5 (0.4375 - 0.28125)) = 1.28 -> 1
  const MatrixXd o = parts::oasCovariance(x);
  EXPECT_NEAR(o(0, 0), 0.75, 1e-12);
  EXPECT_NEAR(o(0, 1), 0.0, 1e-12);
  // many samples: hardly shrunk
  std::mt19937_64 rng(1);
  std::normal_distribution<double> g;
  MatrixXd y(3, 20000);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < y.cols(); ++j) y(i, j) = g(rng) * (i + 1);
  const MatrixXd oy = parts::oasCovariance(y), sy = parts::covariance(y);
  EXPECT_LT((oy - sy).norm() / sy.norm(), 0.01);
  EXPECT_GT((oy - sy).norm(), 0.0);
}

TEST(Logistic, TheL2SolutionMeetsItsOptimalityConditions) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g;
  for (const auto [n, d] : {std::pair{40, 3}, std::pair{20, 300}}) {  // more features than trials, as tangent vectors
    MatrixXd x(n, d);
    std::vector<int> y(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      y[static_cast<std::size_t>(i)] = i % 2;
      for (int j = 0; j < d; ++j) x(i, j) = g(rng) + (j == 0 ? 1.5 * (i % 2) : 0.0);
    }
    const Logistic f = fitLogistic(x, y, {.c = 1.0});
    // ∇ = w - C Σ tᵢ (1 - σ(tᵢ zᵢ)) xᵢ = 0 and Σ tᵢ (1 - σ) = 0 (the intercept is not penalised)
    VectorXd gw = f.w;
    double gb = 0;
    for (int i = 0; i < n; ++i) {
      const double t = y[static_cast<std::size_t>(i)] ? 1 : -1, z = f.decision(x.row(i).transpose());
      const double e = t * (1 - 1 / (1 + std::exp(-t * z)));
      gw -= e * x.row(i).transpose();
      gb -= e;
    }
    EXPECT_LT(gw.cwiseAbs().maxCoeff(), 1e-8) << n << "x" << d;
    EXPECT_LT(std::abs(gb), 1e-8);
    EXPECT_GT(f.w(0), 0) << "the informative feature";
  }
}

TEST(Logistic, TheElasticNetSolutionMeetsItsSubgradientConditions) {
  std::mt19937_64 rng(9);
  std::normal_distribution<double> g;
  const int n = 30, d = 50;
  MatrixXd x(n, d);
  std::vector<int> y(n);
  for (int i = 0; i < n; ++i) {
    y[static_cast<std::size_t>(i)] = i % 2;
    for (int j = 0; j < d; ++j) x(i, j) = g(rng) + (j < 2 ? 1.2 * (i % 2) : 0.0);
  }
  const double rho = 0.5, c = 0.1;
  const Logistic f = fitLogistic(x, y, {.c = c, .l1_ratio = rho});
  // smooth gradient: (1 - ρ) w - C Σ tᵢ (1 - σ) xᵢ; at the optimum it is -ρ sign(w) where w ≠ 0, within [-ρ, ρ] where 0
  VectorXd gw = (1 - rho) * f.w;
  for (int i = 0; i < n; ++i) {
    const double t = y[static_cast<std::size_t>(i)] ? 1 : -1, z = f.decision(x.row(i).transpose());
    gw -= c * t * (1 - 1 / (1 + std::exp(-t * z))) * x.row(i).transpose();
  }
  int zeros = 0;
  for (int j = 0; j < d; ++j) {
    if (f.w(j) != 0) {
      EXPECT_NEAR(gw(j), -rho * (f.w(j) > 0 ? 1 : -1), 1e-6) << j;
    } else {
      EXPECT_LE(std::abs(gw(j)), rho + 1e-6) << j;
      ++zeros;
    }
  }
  EXPECT_GT(zeros, 10) << "the L1 part makes it sparse";
  EXPECT_GT(f.w(0), 0);
}

TEST(Cv, RocAucOnScikitLearnsExample) {
  EXPECT_DOUBLE_EQ(rocAuc({0.1, 0.4, 0.35, 0.8}, {0, 0, 1, 1}), 0.75);  // sklearn.metrics.roc_auc_score's docstring
  EXPECT_DOUBLE_EQ(rocAuc({1, 1, 1, 1}, {0, 1, 0, 1}), 0.5);            // ties count a half
  EXPECT_TRUE(std::isnan(rocAuc({1, 2}, {1, 1})));
  const auto [m, s] = meanSd({1, 2, 3, 4});
  EXPECT_DOUBLE_EQ(m, 2.5);
  EXPECT_NEAR(s, std::sqrt(5.0 / 3.0), 1e-12);
}
