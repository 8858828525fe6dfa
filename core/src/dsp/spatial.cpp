#include "sabci/dsp/spatial.hpp"

namespace sabci::dsp {

eeg::montage::Laplacian laplacianFor(const std::vector<std::string>& labels, std::size_t c) {
  using eeg::montage::Laplacian;
  return eeg::montage::neighbours(labels, c, Laplacian::kSmall).size() >= 2 ? Laplacian::kSmall : Laplacian::kLarge;
}

Eigen::MatrixXd laplacianMatrix(const std::vector<std::string>& labels, eeg::montage::Laplacian kind) {
  const auto n = static_cast<Eigen::Index>(labels.size());
  Eigen::MatrixXd m = Eigen::MatrixXd::Identity(n, n);
  for (Eigen::Index c = 0; c < n; ++c) {
    const auto nb = eeg::montage::neighbours(labels, static_cast<std::size_t>(c), kind);
    for (auto j : nb) m(c, static_cast<Eigen::Index>(j)) -= 1.0 / static_cast<double>(nb.size());
  }
  return m;
}

Eigen::MatrixXd carMatrix(std::size_t channels) {
  const auto n = static_cast<Eigen::Index>(channels);
  return Eigen::MatrixXd::Identity(n, n) - Eigen::MatrixXd::Constant(n, n, 1.0 / static_cast<double>(n));
}

}  // namespace sabci::dsp
