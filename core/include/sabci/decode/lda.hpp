#pragma once
// Two-class linear discriminant analysis (paper section 3.3, after Lotte et al. 2007):
// w = Σ⁻¹ (μ1 - μ0), b = -w·(μ0 + μ1)/2, with the pooled covariance optionally shrunk towards
// a scaled identity by the Ledoit-Wolf analytic factor.
#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>
#include <vector>

namespace sabci::decode {

struct Lda {
  Eigen::VectorXd w;
  double b = 0;
  double shrinkage = 0;  // the γ used
  double decision(const Eigen::VectorXd& x) const { return w.dot(x) + b; }  // > 0: class 1
  int predict(const Eigen::VectorXd& x) const { return decision(x) > 0 ? 1 : 0; }
};

// rows of X are samples; y in {0, 1}. shrink: false = plain LDA, true = Ledoit-Wolf.
Lda fitLda(const Eigen::MatrixXd& X, const std::vector<int>& y, bool shrink);
double ledoitWolfShrinkage(const Eigen::MatrixXd& centred);  // rows: samples, already centred

}  // namespace sabci::decode
