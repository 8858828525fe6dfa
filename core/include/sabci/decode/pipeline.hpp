#pragma once
// Decoding pipelines for one pair of classes. All share the epochs (with their pre-margin for
// filter settling) and the cross-validation; the pairwise combination and vote are in
// classifier.hpp. Every pipeline is the same two steps, offline and online alike: the feature
// vectors of an epoch (one per sub-epoch; one for pipelines that use the whole window) computed
// from the epoch's samples, margin included, and a linear decision on each (> 0: class b). The
// pair's verdict is pairScore() of those decisions, the one vote rule of sabci.
//   paper:    the paper's section 3.3: features from the pair's r² map, Laplacian, 4th-order
//             Butterworth band-pass per feature, band power of 2 s sub-epochs 62.5 ms apart,
//             LDA; the epoch's label is the mode of its sub-epochs' labels.
//   csp:      8-30 Hz, common spatial patterns (3 pairs), log-variance, shrinkage LDA.
//   fbcsp:    filter bank 4-40 Hz in 4 Hz bands, CSP (2 pairs) per band, shrinkage LDA.
//   riemann:  8-30 Hz covariances, tangent space at their log-Euclidean mean, shrinkage LDA.
//   ts-lr:    8-30 Hz OAS covariances, tangent space at their Riemannian mean, logistic
//             regression (MOABB's TS+LR); ts-en: the same with the elastic net.
//   acm:      ts-lr on the augmented covariance (time-delay embedding; order and lag by nested CV).
//   mdm:      8-30 Hz OAS covariances, minimum distance to the Riemannian class means.
#include <Eigen/Core>
#include <functional>
#include <map>
#include <mutex>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sabci/decode/epochs.hpp"
#include "sabci/decode/r2_map.hpp"

namespace sabci::decode {

// Where the sub-epochs of an epoch sit. kInside: windows of length_s starting at the window's
// start, every step_s (start k = round(k x step_s x fs)), as many as fit (at most count): for the
// 0.5-3.5 s window, 17 windows. kEnding: the paper's windows ending every step_s within the epoch
// (the first ones reach back into the pre-stimulus by up to length_s; the epochs' margin holds
// that signal).
struct SubEpochs {
  enum class Anchor { kInside, kEnding } anchor = Anchor::kInside;
  double length_s = 2.0, step_s = 0.0625;
  int count = 64;
  // (start sample, length) of each window, relative to the trial's first sample (margin included).
  std::vector<std::pair<std::size_t, std::size_t>> windows(const EpochSet& e) const;
};

// What a trial gives that does not depend on the training set (its band-passed covariance),
// kept while one cross-validation runs its folds over the same epochs: crossValidate makes one
// and hands it to every fold's pipelines (PipelineOptions::cache). It serves the epochs it was made
// for only; any other EpochSet (the online decoder's epoch, a final fit) is computed afresh, so a
// model's numbers never depend on it. One cross-validation; its folds may run on several threads.
class TrialCache {
 public:
  explicit TrialCache(const EpochSet& e) : epochs_(&e) {}
  // compute() once per (trial, key) of the cache's epochs; every time for other epochs.
  Eigen::MatrixXd get(const EpochSet& e, std::size_t trial, const std::string& key,
                      const std::function<Eigen::MatrixXd()>& compute);
  bool serves(const EpochSet& e) const { return &e == epochs_; }

 private:
  const EpochSet* epochs_;
  std::mutex mutex_;
  std::map<std::pair<std::size_t, std::string>, Eigen::MatrixXd> values_;
};

struct PipelineOptions {
  int paper_features = 4;
  SubEpochs sub_epochs;
  bool paper_shrinkage = false;  // the paper's LDA is plain
  // paper: the paper's Table III procedure (selectPaperFeatures on r² maps without the Laplacian,
  // which is applied to the selected channels only) instead of the top 4 cells of Laplacian maps
  bool paper_procedure = false;
  // paper with the Table III procedure: whose r² maps a feature set comes from. kPerPair: each
  // pairwise classifier selects its own 3-5 features from its pair's map (9-15 per session).
  // kPerSession: one set of 3-5 per session, as Table III lists them (l.593-625: "the selected
  // features for the general classifiers", l.318), chosen from the session's three maps (l.257:
  // "three r² maps (one per stimulus combination)") and used by all three pairwise classifiers
  // (sharedPaperFeatures; docs/paper.md, the readings).
  enum class FeatureSet { kPerPair, kPerSession } paper_feature_set = FeatureSet::kPerPair;
  // csp, fbcsp, riemann, ts-lr, ts-en, acm, mdm: the band-pass runs forward and backward over
  // the whole epoch, margins included (zero phase, scipy's sosfiltfilt); false: forward from the
  // epoch's first sample only. `paper` always filters causally, as the paper's online filters do.
  bool zero_phase = true;
  // acm: the embedding's order and lag (samples); 0: chosen by nested CV in each training set
  int acm_order = 0, acm_lag = 0;
  // paper: features chosen by hand for a pair of class indices (a, b) (the console's clicked
  // r² cells) instead of the top cells of the training folds' r² map.
  std::map<std::pair<int, int>, std::vector<Feature>> chosen_features;
  std::shared_ptr<TrialCache> cache;  // set by crossValidate for its folds
  // crossValidate: the folds on this many threads (>= 1). The numbers are the same for any count:
  // each fold's fit and score depend on its trials only, and they are kept in fold order.
  int jobs = 1;
};

// One pair's verdict on one epoch: how many sub-epochs voted for class b, the sum of the
// decision values, and the winner (0: class a, 1: class b).
struct PairScore {
  int votes_b = 0, sub_epochs = 0;
  double sum = 0;
  int winner = 0;
};
// The mode of the sub-epochs' labels; on a tie, the sign of the summed decision.
PairScore pairScore(const std::vector<double>& decisions);

class PairPipeline {
 public:
  virtual ~PairPipeline() = default;
  // Trials `train` of e with classes a (0) and b (1).
  virtual void fit(const EpochSet& e, const std::vector<std::size_t>& train, int a, int b) = 0;
  // The feature vectors of a trial (one per sub-epoch) and the decision on one of them.
  virtual std::vector<Eigen::VectorXd> featureVectors(const EpochSet& e, std::size_t trial) const = 0;
  virtual double decision(const Eigen::VectorXd& features) const = 0;  // > 0: class b
  PairScore score(const EpochSet& e, std::size_t trial) const;
  // The same with `offset` added to every sub-epoch's decision (co-adaptation, adaptation.hpp);
  // `mean_raw`: the mean decision before it.
  PairScore score(const EpochSet& e, std::size_t trial, double offset, double* mean_raw) const;
  int predict(const EpochSet& e, std::size_t trial) const { return score(e, trial).winner; }
  // The fitted pipeline as a model file's pair entry, and back. load() checks every field against
  // `layout` (the model's channels, rate and window; no trials) and throws fields::ModelError
  // naming the field under `field` ("pairs[1]").
  virtual nlohmann::json toJson(const EpochSet& e) const = 0;
  virtual void load(const nlohmann::json& pair, const EpochSet& layout, const std::string& field) = 0;
  virtual std::vector<Feature> features() const { return {}; }
  // Whether the features depend on the epoch's margin after the window (a zero-phase filter).
  virtual bool readsAfterWindow() const { return false; }
  // The layout's channels the pipeline reads (a live stream must carry them); default: all.
  virtual std::vector<std::size_t> channelsUsed(const EpochSet& layout) const;
};

// The options `pipeline` fits every pair of e's classes with, given the training trials: for paper
// with the Table III procedure and FeatureSet::kPerSession and no hand-chosen features, the one
// session set (sharedPaperFeatures) as every pair's chosen_features; otherwise `o` as it is.
PipelineOptions optionsForPairs(const std::string& pipeline, const EpochSet& e, const std::vector<std::size_t>& train,
                                PipelineOptions o);
// One Table III set for all pairs of e's classes over `train` (the paper's maps: raw channels, the
// Laplacian after selection): each pair's map ranked by selectPaperFeatures, then the best of every
// map in turn (within a round the higher r² first), skipping a band that overlaps an earlier one on
// its channel, up to 5. So the minimum of 3 is one feature from each of the three maps, as an
// experimenter reading the three maps by eye would start; the 4th and 5th are the maps' seconds.
// (The cell-wise maximum of the maps would let two maps that share a channel take every pick.)
std::vector<Feature> sharedPaperFeatures(const EpochSet& e, const std::vector<std::size_t>& train);

std::unique_ptr<PairPipeline> makePipeline(const std::string& name, const PipelineOptions& o = {});
const std::vector<std::string>& pipelineNames();
std::string pipelineNamesText();  // "paper, csp, ...": for messages

}  // namespace sabci::decode
