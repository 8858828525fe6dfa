#pragma once
// r² maps as BCI2000's offline analysis computes them (paper section 3.3): for each channel and
// frequency, the squared point-biserial correlation between the spectral power of each trial
// (Burg AR spectrum, order 16, 1-70 Hz in 1 Hz steps) and its class label; and the feature
// selection of Table III: the top (channel, frequency) cells, widened to 4 Hz bands.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "sabci/decode/epochs.hpp"

namespace sabci::decode {

struct R2Map {
  std::vector<std::string> channels;
  std::vector<double> freqs_hz;
  Eigen::MatrixXd r2;  // channels x frequencies
  Eigen::MatrixXd signed_r2;  // sign of (mean of class b - mean of class a)
};

struct R2Options {
  int ar_order = 16;
  double f_min_hz = 1, f_max_hz = 70, step_hz = 1;
  bool laplacian = true;  // the spatial filter option
};

// r between values and 0/1 labels (Pearson = point-biserial), squared. NaN for a constant input.
double r2(const std::vector<double>& values, const std::vector<int>& labels01);

// Over `trials` (indices into e; all of classes a and b when empty).
R2Map r2Map(const EpochSet& e, int class_a, int class_b, const R2Options& o = {}, const std::vector<std::size_t>& trials = {});

struct Feature {
  std::size_t channel;
  double lo_hz, hi_hz;
  double r2;
};
// Top-k cells, each widened to [f - half_width, f + half_width]; further picks on the same channel
// must not overlap an earlier band.
std::vector<Feature> selectFeatures(const R2Map& m, int k, double half_width_hz = 2.0);

// The paper's Table III rules (section 3.3, Table III): between 3 and 5 features, each a band of
// 2, 4 or 6 Hz within the search band (7-29 Hz by default). The best cell first; a cell's band is
// the run of frequencies around it on its channel where r² stays at least half the cell's, rounded
// to 2 (a run up to 3 Hz), 4 (up to 5 Hz) or 6 Hz, centred on the cell and moved inside the
// search band; further cells may not overlap an earlier band on the same channel; after the third,
// picks stop when a cell's r² is below half the first's. (The paper picked by eye from the maps:
// this is one reading of its choices, which the table's bands all satisfy.)
struct PaperSelection {
  int min_features = 3, max_features = 5;
  double search_lo_hz = 7, search_hi_hz = 29;
};
std::vector<Feature> selectPaperFeatures(const R2Map& m, const PaperSelection& s = {});

}  // namespace sabci::decode
