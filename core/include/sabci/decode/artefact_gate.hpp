#pragma once
// The artefact gate (docs/decoding.md, "Decisions that are brain, not eyes"): what keeps a decoder
// from deciding on the eyes or the muscles. Offline and online alike, three parts:
//  1. Only EEG channels are an epoch's channels (eeg::montage::kindOf): EOG, EMG, ECG and other
//     channels are never features.
//  2. The EOG regression (Schlögl et al. 2007, "A fully automated correction method of EOG
//     artifacts in EEG recordings", Clin. Neurophysiol. 118:98-104), when the recording or the
//     stream has EOG channels: each EEG channel less a linear combination of them,
//     y' = y - bᵀ n, b = Cov(n)⁻¹ Cov(n, y), fitted once over the training recordings' samples
//     (band-passed 0.2-5 Hz, where the eyes' signal is: EogFit) and then fixed. Online it is the same arithmetic on every
//     sample of the stream (subtractEog), after the acquisition chain when there is one.
//  3. The Riemannian potato (Barachant et al. 2013, "The Riemannian potato: an automatic and
//     adaptive artifact detection method for online experiments using Riemannian geometry"):
//     the covariance of an epoch's window (the EEG after the regression, band-passed 1-40 Hz)
//     against the Riemannian mean of the training epochs'; z the z-score of the log of the
//     Riemannian distance among the training epochs' (as pyRiemann's Potato). An epoch whose z is
//     above the threshold (3) is rejected: the decoder decides NONE (the arm does not move) and
//     the decision says why. Fitted iteratively on the training epochs: the mean and the
//     z-statistics from the epochs not rejected, until the rejected set no longer changes; the
//     training then leaves the rejected trials out and says how many.
// A model records its gate (model file "artefact_gate"); a model without one (trained with
// --no-artefact-gate, the paper's set-up, or before the gate existed) decodes as it always did.
#include <Eigen/Core>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace sabci::decode {

struct EpochSet;

struct EogRegression {
  std::vector<std::string> eog;  // the EOG channels it reads (labels, normalised)
  Eigen::MatrixXd b;             // eog x the epochs' (EEG) channels
};

// y[c] -= Σ_k b(k, c) n[k], k in order: the one arithmetic of the regression, offline and online.
void subtractEog(const Eigen::MatrixXd& b, const double* n, double* y);

// Accumulates the regression's statistics over recordings' samples: add() each recording's
// EOG and EEG samples (sample-major rows), then solve(). A recording's own mean is removed.
class EogFit {
 public:
  EogFit(std::size_t eog, std::size_t eeg);
  // `samples` rows of `stride` channels at `fs`; the EOG channels at eog_index, the EEG's at
  // eeg_index. Both are band-passed 0.2-5 Hz (2nd-order Butterworth) before the statistics: the
  // electrodes' slow drifts and the EOG channel's own EEG and mains are not the eyes'.
  void add(const std::vector<double>& signal, std::size_t stride, const std::vector<std::size_t>& eog_index,
           const std::vector<std::size_t>& eeg_index, std::size_t samples, double fs);
  // b, or nothing when the EOG channels carry no signal (a flat or linearly dependent EOG).
  std::optional<Eigen::MatrixXd> solve() const;

 private:
  Eigen::MatrixXd nn_, ny_;
  std::size_t samples_ = 0;
};

struct Potato {
  Eigen::MatrixXd whiten;   // M^-½ of the training epochs' Riemannian mean
  double mean = 0, sd = 1;  // of log δ(C, M) over the training epochs kept
  double threshold = 3;     // z above it: rejected
  double lo_hz = 1, hi_hz = 40;
};

struct ArtefactGate {
  bool on = false;
  std::optional<EogRegression> eog;  // when the inputs have EOG channels
  std::optional<Potato> potato;      // fitted by the training (fitPotato)
};

struct GateVerdict {
  bool rejected = false;
  double z = 0;
  std::string reason;  // "potato z 4.2 > 3": what the decisions TSV's `rejected` column says
};

// The potato's z of trial t of e (its window; e's own channels).
double potatoZ(const Potato& p, const EpochSet& e, std::size_t t);
GateVerdict judge(const ArtefactGate& g, const EpochSet& e, std::size_t t);

// Fits the potato on the trials of e (all of them, at least 3) and says which it rejects (ascending).
struct PotatoFit {
  Potato potato;
  std::vector<std::size_t> rejected;
};
PotatoFit fitPotato(const EpochSet& e, double threshold = 3.0);

// The model file's "artefact_gate": {"on": false}, or {"on": true, "eog_regression": {"eog", "b"},
// "potato": {"reference_whitening", "log_distance_mean", "log_distance_sd", "threshold_z",
// "band_hz"}} with the parts it has (decode/model.cpp reads it back, every field checked).
nlohmann::json gateJson(const ArtefactGate& g);

// With e's gate on and no potato yet: the potato fitted on e's trials, the trials it rejects left
// out of e, e's gate holding the potato; returns the rejected trials' indices (among e's before).
// Nothing changes with the gate off or fewer than 3 trials (no potato then: nothing is rejected).
std::vector<std::size_t> rejectArtefacts(EpochSet& e);

// e without the trials `drop` (ascending indices).
EpochSet withoutTrials(const EpochSet& e, const std::vector<std::size_t>& drop);

}  // namespace sabci::decode
