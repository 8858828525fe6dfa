#pragma once
// Co-adaptive decoding (Vidaurre, Sannelli, Müller and Blankertz 2011, "Machine-learning-based
// coadaptive calibration for brain-computer interfaces", Neural Computation 23:791-816): the
// classifier follows the participant during a run, a deterministic function of the recorded
// stream and its cues, so `decode` replays an adaptive run decision for decision.
//
// What sabci adapts is each pair's bias, in the space of its decision values (every pipeline ends
// in a linear decision d = wᵀf + b, pipeline.hpp), so one mechanism serves every pipeline:
//  - supervised, in a cued run: the running mean of the decision value for each of the pair's two
//    classes, m_c <- (1 - rate) m_c + rate d̄ for a trial cued c (d̄ the mean of its sub-epochs'
//    decisions), and the pair's offset the move of their midpoint from training's,
//    δ = -((m_a + m_b) - (m⁰_a + m⁰_b)) / 2: Vidaurre's supervised class-mean update of the LDA,
//    whose bias is -wᵀ(μ_a + μ_b)/2 (the weights w and the pooled covariance are not adapted);
//  - unsupervised, an uncued trial: the running global mean g <- (1 - rate) g + rate d̄ and
//    δ = -(g - g⁰): Vidaurre's "Pmean", the bias that keeps the decisions centred.
// A trial cued with a class the pair does not hold, an incomplete epoch and one the artefact gate
// rejected change nothing. The offset is capped at cap_sd training-decision SDs of the pair (it
// may move the boundary, never turn a classifier round). Every change is logged (the decision's
// `adapted`, the decisions TSV's column), the run starts from the model's own values, and one
// switch (run/decode --freeze-adaptation) freezes it: the decisions are then the model's without
// adaptation, exactly.
#include <array>
#include <optional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace sabci::decode {

class PairwiseClassifier;
struct EpochSet;

struct PairAdaptation {
  std::array<double, 2> class_mean{0, 0};  // m⁰_a, m⁰_b: the training trials' mean decision per class
  double global_mean = 0;                  // g⁰: of all the pair's training trials
  double decision_sd = 1;                  // of the training trials' mean decisions (the cap's unit)
  // Where an adaptive run left the pair (a model an adaptive run wrote, `<run>_model-adapted.json`):
  // the next run starts from these running means and this offset, while m⁰, g⁰ and the cap stay
  // training's. Absent: from training's own values, offset 0.
  struct State {
    std::array<double, 2> class_mean{0, 0};
    double global_mean = 0, offset = 0;
  };
  std::optional<State> state;
};

struct Adaptation {
  bool on = false;
  double rate = 0.05;  // per trial: the last 20 trials weigh about 64 %
  double cap_sd = 1.0;
  std::vector<PairAdaptation> pairs;  // in the classifier's pair order
};

// The training statistics of each pair of a fitted classifier over its trials (the mean decision
// value of each trial, per class and overall, and their SD).
Adaptation fitAdaptation(const PairwiseClassifier& clf, const EpochSet& e, double rate = 0.05, double cap_sd = 1.0);
nlohmann::json adaptationJson(const Adaptation& a);

// A run's adaptive state: each pair's offset, updated trial by trial.
class Adapter {
 public:
  explicit Adapter(const Adaptation& a);
  double offset(std::size_t pair) const { return offset_.at(pair); }
  const std::vector<double>& offsets() const { return offset_; }
  int trialsAdapted() const { return trials_adapted_; }  // updates that changed something, this run
  // The adaptation with each pair's state where this run has brought it (PairAdaptation::state).
  Adaptation now() const;
  // After a trial's decision: the pairs (a, b class indices), each pair's mean raw decision
  // (before its offset), the cued class index (-1: uncued). Returns the log of what changed
  // ("LHIM-RHIM -0.12 supervised; ..."), empty when nothing did.
  std::string update(const std::vector<std::pair<int, int>>& pairs, const std::vector<double>& mean_raw, int cued,
                     const std::vector<std::string>& class_names);

 private:
  Adaptation a_;
  std::vector<std::array<double, 2>> m_;
  std::vector<double> g_, offset_;
  int trials_adapted_ = 0;
};

}  // namespace sabci::decode
