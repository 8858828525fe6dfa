#pragma once
// Spatial filters as channel-mixing matrices (rows: output channels): the small and large
// surface Laplacian (paper section 3.3: "Laplacian filter on the selected channels") and the
// common average reference.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "sabci/eeg/montage.hpp"

namespace sabci::dsp {

// Row c: channel c minus the mean of its neighbours (montage::neighbours); a channel without
// neighbours at that distance is passed through unchanged.
Eigen::MatrixXd laplacianMatrix(const std::vector<std::string>& labels, eeg::montage::Laplacian kind);
// Row c: channel c minus the mean of all channels.
Eigen::MatrixXd carMatrix(std::size_t channels);
// The Laplacian of the paper's 19-channel cap is the large one (its nearest neighbours are 20 % apart).
eeg::montage::Laplacian laplacianFor(const std::vector<std::string>& labels, std::size_t channel);

}  // namespace sabci::dsp
