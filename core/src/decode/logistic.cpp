#include "sabci/decode/logistic.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace sabci::decode {

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

double softplus(double m) { return m > 0 ? std::log1p(std::exp(-m)) : -m + std::log1p(std::exp(m)); }  // log(1 + e^-m)
double sigmoid(double m) { return m >= 0 ? 1.0 / (1.0 + std::exp(-m)) : std::exp(m) / (1.0 + std::exp(m)); }

struct Problem {
  const MatrixXd& x;
  VectorXd t;  // ±1
  double c, l2;
  // the smooth part: C Σ log(1 + exp(-t z)) + l2/2 ‖w‖²
  double value(const VectorXd& w, double b) const {
    const VectorXd z = x * w;
    double v = 0;
    for (Eigen::Index i = 0; i < z.size(); ++i) v += softplus(t(i) * (z(i) + b));
    return c * v + 0.5 * l2 * w.squaredNorm();
  }
  // gradient (gw, gb) and the weights r = C σ(m)(1 - σ(m)) of the Hessian
  void gradient(const VectorXd& w, double b, VectorXd& gw, double& gb, VectorXd* r = nullptr) const {
    const VectorXd z = x * w;
    VectorXd e(z.size());  // d loss / d z
    if (r) r->resize(z.size());
    for (Eigen::Index i = 0; i < z.size(); ++i) {
      const double m = t(i) * (z(i) + b), s = sigmoid(m);
      e(i) = -c * t(i) * (1 - s);
      if (r) (*r)(i) = c * s * (1 - s);
    }
    gw = x.transpose() * e + l2 * w;
    gb = e.sum();
  }
};

Logistic newton(const Problem& p, int max_iterations) {
  const auto n = p.x.rows(), d = p.x.cols();
  const MatrixXd k = p.x * p.x.transpose();
  Logistic f;
  f.w = VectorXd::Zero(d);
  VectorXd gw, r;
  double gb = 0;
  const double lambda = p.l2;
  for (f.iterations = 0; f.iterations < max_iterations; ++f.iterations) {
    p.gradient(f.w, f.b, gw, gb, &r);
    if (std::max(gw.cwiseAbs().maxCoeff(), std::abs(gb)) < 1e-9) break;
    // A = λI + Xᵀ R X, solved through (λI + S K S) with S = R^½ (Woodbury)
    const VectorXd s = r.cwiseSqrt();
    const MatrixXd inner = lambda * MatrixXd::Identity(n, n) + s.asDiagonal() * k * s.asDiagonal();
    const Eigen::LDLT<MatrixXd> ldlt(inner);
    auto solveA = [&](const VectorXd& v) -> VectorXd {
      const VectorXd sxv = s.cwiseProduct(p.x * v);
      return (v - p.x.transpose() * s.cwiseProduct(ldlt.solve(sxv))) / lambda;
    };
    const VectorXd u = p.x.transpose() * r;  // Xᵀ R 1
    const VectorXd ag = solveA(gw), au = solveA(u);
    const double hbb = r.sum(), den = hbb - u.dot(au);
    const double db = den > 1e-300 ? (gb - u.dot(ag)) / den : 0.0;
    const VectorXd dw = ag - au * db;
    // backtracking: the objective must decrease
    const double before = p.value(f.w, f.b), slope = gw.dot(dw) + gb * db;
    double step = 1.0;
    for (int k2 = 0; k2 < 40; ++k2, step /= 2)
      if (p.value(f.w - step * dw, f.b - step * db) <= before - 1e-4 * step * slope) break;
    f.w -= step * dw;
    f.b -= step * db;
  }
  return f;
}

Logistic proximal(const Problem& p, double l1, int max_iterations) {
  const auto n = p.x.rows(), d = p.x.cols();
  MatrixXd xa(n, d + 1);
  xa << p.x, VectorXd::Ones(n);
  const double top = Eigen::SelfAdjointEigenSolver<MatrixXd>(xa * xa.transpose(), Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
  const double lip = p.c * top / 4 + p.l2;
  Logistic f;
  f.w = VectorXd::Zero(d);
  VectorXd yw = f.w, gw, prev_w = f.w;
  double yb = 0, gb = 0, prev_b = 0, tk = 1;
  for (f.iterations = 0; f.iterations < max_iterations; ++f.iterations) {
    p.gradient(yw, yb, gw, gb);
    prev_w = f.w;
    prev_b = f.b;
    f.w = yw - gw / lip;
    const double thr = l1 / lip;
    for (Eigen::Index i = 0; i < d; ++i) f.w(i) = std::copysign(std::max(std::abs(f.w(i)) - thr, 0.0), f.w(i));
    f.b = yb - gb / lip;
    const double change = std::max((f.w - prev_w).cwiseAbs().maxCoeff(), std::abs(f.b - prev_b));
    const double scale = std::max({1.0, f.w.cwiseAbs().maxCoeff(), std::abs(f.b)});
    if (f.iterations > 0 && change < 1e-10 * scale) break;
    // momentum, restarted when it points uphill (O'Donoghue and Candès 2015)
    if ((yw - f.w).dot(f.w - prev_w) + (yb - f.b) * (f.b - prev_b) > 0) tk = 1;
    const double tn = (1 + std::sqrt(1 + 4 * tk * tk)) / 2;
    yw = f.w + ((tk - 1) / tn) * (f.w - prev_w);
    yb = f.b + ((tk - 1) / tn) * (f.b - prev_b);
    tk = tn;
  }
  return f;
}

}  // namespace

Logistic fitLogistic(const MatrixXd& X, const std::vector<int>& y, const LogisticOptions& o) {
  Problem p{X, VectorXd(X.rows()), o.c, 1.0 - o.l1_ratio};
  for (Eigen::Index i = 0; i < X.rows(); ++i) p.t(i) = y[static_cast<std::size_t>(i)] ? 1.0 : -1.0;
  if (o.l1_ratio <= 0) return newton(p, o.max_iterations > 0 ? o.max_iterations : 100);
  return proximal(p, o.l1_ratio, o.max_iterations > 0 ? o.max_iterations : 20000);
}

}  // namespace sabci::decode
