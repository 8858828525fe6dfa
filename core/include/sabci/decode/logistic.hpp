#pragma once
// Logistic regression as scikit-learn's LogisticRegression defines it (the classifier of
// MOABB's TS+LR and TS+EN pipelines):
//   min over w, b of  C Σᵢ log(1 + exp(-yᵢ (w·xᵢ + b))) + (1 - ρ)/2 ‖w‖² + ρ ‖w‖₁,   yᵢ ∈ {-1, 1},
// the intercept b not penalised. ρ = 0 (L2): Newton's method, each step solved through the
// Woodbury identity in the n x n space of the trials (tangent vectors have thousands of entries,
// a session tens of trials), with a backtracking line search, to a gradient below 1e-9. ρ > 0
// (elastic net): accelerated proximal gradient (FISTA, soft-thresholding) with the step 1/L,
// L = C λmax([X 1]ᵀ[X 1]) / 4 + (1 - ρ), to a change below 1e-10 relative.
#include <Eigen/Core>
#include <vector>

namespace sabci::decode {

struct Logistic {
  Eigen::VectorXd w;
  double b = 0;
  int iterations = 0;
  double decision(const Eigen::VectorXd& x) const { return w.dot(x) + b; }  // > 0: class 1
};

struct LogisticOptions {
  double c = 1.0;         // inverse regularisation strength
  double l1_ratio = 0.0;  // ρ
  int max_iterations = 0;  // 0: 100 Newton steps or 20000 proximal steps
};

// Rows of X are samples; y in {0, 1}.
Logistic fitLogistic(const Eigen::MatrixXd& X, const std::vector<int>& y, const LogisticOptions& o = {});

}  // namespace sabci::decode
