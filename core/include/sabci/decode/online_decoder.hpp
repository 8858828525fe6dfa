#pragma once
// The paper's decoder on the live stream (section 3.3 online): the acquisition chain (1-100 Hz
// band-pass, 60 Hz notch) on every channel, then per feature of each pairwise classifier its
// Laplacian and 4th-order Butterworth band-pass, sample by sample; the band power of the last
// 2 s is evaluated every 62.5 ms inside a classification epoch, each pairwise LDA votes, and
// at the epoch's end the mode of each classifier's votes and the 2-of-3 rule give the decision.
// Loaded from a `paper` model file (what `sabci-cli train --pipeline paper --out` writes).
#include <deque>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sabci/common/result.hpp"
#include "sabci/common/vocabulary.hpp"
#include "sabci/decode/lda.hpp"
#include "sabci/dsp/iir.hpp"

namespace sabci::decode {

struct OnlineDecision {
  Decision decision;  // NONE without a 2-of-3 winner
  using Pair = PairVotes;  // per pair: classes, votes for the second class, sub-epochs, winner
  std::vector<Pair> pairs;
};

class OnlineDecoder {
 public:
  // Every field is checked (kBadInput naming the field): classes LHIM, RHIM, REST, pairs of
  // them, kMaxFeatures features a pair, sub-epochs of at most kMaxWindow_s, designable bands.
  static constexpr std::size_t kMaxClasses = kMiClasses.size(), kMaxFeatures = 256;
  static constexpr double kMaxWindow_s = 30.0;
  static Result<OnlineDecoder> fromModel(const nlohmann::json& model, const std::vector<std::string>& stream_channels,
                                         double fs, double mains_hz = 60.0);
  // Feed samples (sample-major, all stream channels). Allocation-free after construction.
  void process(const float* data, std::size_t samples);
  // The epoch during which sub-epochs are classified, in stream samples (e.g. the 4 s stimulus).
  void beginEpoch(std::int64_t first_sample, std::int64_t end_sample);
  bool decisionReady() const { return ready_; }
  OnlineDecision takeDecision();
  std::int64_t samplesSeen() const { return n_; }

 private:
  struct FeatureState {
    Eigen::VectorXd laplacian;  // weights over stream channels
    dsp::SosFilter band;
    std::vector<double> squares;  // ring of the last window's squared samples
    double sum = 0;
    std::size_t at = 0;
  };
  struct PairState {
    MiClass a{}, b{};
    std::vector<FeatureState> features;
    Lda lda;
    int votes_b = 0, n = 0;
    Eigen::VectorXd x;
  };
  std::vector<MiClass> classes_;
  std::size_t channels_ = 0;
  dsp::SosFilter chain_;
  std::vector<double> frame_;
  std::vector<PairState> pairs_;
  std::size_t window_ = 0, step_ = 0;
  bool ending_ = false;  // sub-epochs end every step in the epoch (else: they start at its start and lie inside it)
  std::int64_t n_ = 0, epoch_start_ = -1, epoch_end_ = -1;
  bool ready_ = false;
};

}  // namespace sabci::decode
