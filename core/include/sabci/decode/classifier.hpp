#pragma once
// The paper's general classifier (section 3.3): one pipeline per pair of classes; with three
// classes (LHIM, REST, RHIM) the epoch gets the class two of the three pairwise classifiers
// agree on, and NONE when they all disagree (each class one vote; the controllers then do
// nothing). With two classes, the single pair decides. Plus stratified k-fold
// cross-validation with repeats, and model files.
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>

#include "sabci/decode/pipeline.hpp"

namespace sabci::decode {

constexpr int kNone = -1;

// The one vote rule, offline and online: the pairs' winners (class indices) -> the class two of
// three agree on (with more classes: the class with most votes, if unique and at least two), the
// single pair's winner with two classes, else kNone.
int combineVotes(const std::vector<int>& winners, std::size_t classes);

// One pair's verdict on an epoch, with class indices.
struct PairVerdict {
  int a = 0, b = 0;
  PairScore score;
  int winner() const { return score.winner ? b : a; }
};

class PairwiseClassifier {
 public:
  PairwiseClassifier(std::string pipeline, PipelineOptions o = {}) : name_(std::move(pipeline)), options_(o) {}
  void fit(const EpochSet& e, const std::vector<std::size_t>& train);
  // A fitted classifier read from a model file (decode/model.cpp): its pairs and pipelines.
  void adopt(std::vector<std::pair<int, int>> pairs, std::vector<std::unique_ptr<PairPipeline>> pipelines);
  int predict(const EpochSet& e, std::size_t trial) const;  // class index or kNone
  std::vector<PairVerdict> verdicts(const EpochSet& e, std::size_t trial) const;
  // With each pair's offset added to its decisions (adaptation.hpp); mean_raw: each pair's mean
  // decision before it.
  std::vector<PairVerdict> verdicts(const EpochSet& e, std::size_t trial, const std::vector<double>& offsets,
                                    std::vector<double>* mean_raw) const;
  // Each pair's vote for an epoch: (class a, class b, winner).
  std::vector<std::tuple<int, int, int>> votes(const EpochSet& e, std::size_t trial) const;
  nlohmann::json toJson(const EpochSet& e) const;
  const std::string& pipelineName() const { return name_; }
  const std::vector<std::pair<int, int>>& pairs() const { return pairs_; }
  const PairPipeline& pipeline(std::size_t i) const { return *pipelines_.at(i); }
  // The pairs (class indices a, b) in order, each with its pipeline's features.
  using PairFeatures = std::vector<std::pair<std::pair<int, int>, std::vector<Feature>>>;
  PairFeatures pairFeatures() const;

 private:
  std::string name_;
  PipelineOptions options_;
  std::vector<std::pair<int, int>> pairs_;
  std::vector<std::unique_ptr<PairPipeline>> pipelines_;
};

struct CvResult {
  double mean_accuracy = 0, sd_accuracy = 0;  // over folds and repeats
  // two classes: ROC-AUC of the pair's summed decision values (the second class positive), over
  // folds and repeats; NaN with more classes
  double mean_auc = std::numeric_limits<double>::quiet_NaN(), sd_auc = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> fold_auc;
  int folds = 0, repeats = 0;
  std::uint64_t seed = 0;
  std::vector<double> fold_accuracy;
  std::vector<std::vector<int>> confusion;  // [true class][predicted class, last column NONE]
};

// The area under the ROC curve of scores for labels (1 positive), ties counted one half
// (the Mann-Whitney U statistic over n1 n0); NaN without both labels.
double rocAuc(const std::vector<double>& scores, const std::vector<int>& labels);
// Mean and sample SD (NaN for none, SD 0 for one).
std::pair<double, double> meanSd(const std::vector<double>& x);

// A fitted classifier scored on trials `test` of e: the accuracy (NONE counts wrong; 0 without
// trials) and, with two classes, the ROC-AUC of the pair's summed decision values (else NaN);
// `confusion` ([true][predicted, last column NONE]), when given, counts each trial. What a
// cross-validation fold and a tested session score alike.
struct TestScore {
  double accuracy = 0, auc = std::numeric_limits<double>::quiet_NaN();
};
TestScore scoreTrials(const PairwiseClassifier& clf, const EpochSet& e, const std::vector<std::size_t>& test,
                      std::vector<std::vector<int>>* confusion = nullptr);

// The test trials of each of k stratified folds, exactly as scikit-learn's
// StratifiedKFold(k, shuffle=True, random_state) splits (1.2; MOABB's within-session folds):
// classes numbered by first appearance, each class's fold numbers allocated round robin over the
// sorted labels and shuffled with numpy's RandomState(random_state); without random_state,
// unshuffled (StratifiedKFold(k)). Indices ascending in each fold.
std::vector<std::vector<std::size_t>> stratifiedFolds(const std::vector<int>& labels, int k,
                                                      std::optional<std::uint32_t> random_state);
// Repeat r uses stratifiedFolds(labels, folds, seed + r): with seed 0, scikit-learn's and
// MOABB's random_state 0, 1, ... `progress(done, total)` is called after each fold (the console's
// progress bar).
CvResult crossValidate(const EpochSet& e, const std::string& pipeline, int folds, int repeats, std::uint64_t seed,
                       const PipelineOptions& o = {}, const std::function<void(int, int)>& progress = {});

// The model file's format (decode/model.hpp): 1 = without model_version and margin_s (read as
// margin 2 s), 2 = with them, 3 = with margin_after_s (read as 0 before).
inline constexpr int kModelVersion = 3;

// What `sabci-cli train --out` and the console's Train write: the classifier fitted on every
// trial, its cross-validation, and where it came from. `provenance` (inputs, events) is
// completed with the time, sabci's version and the trial count.
// The paper's training accuracy (section 3.3): the classifier fitted on every trial re-run on
// each recorded run's trials; mean and SD over the runs.
// The paper's training accuracy of one recorded run (section 2.4, l.261: "the three classifiers
// were tested online on the recorded signals ... as a percentage of correctly classified
// stimuli"): the general (2-of-3 vote) classifier over every trial, and each pairwise classifier
// over the trials of its own two classes (in pairs() order; NaN where the run has none of them).
struct RunAccuracy {
  std::string file;
  int trials = 0;
  double accuracy = 0;
  std::vector<double> pair_accuracy;
};
std::vector<RunAccuracy> runAccuracy(const PairwiseClassifier& clf, const EpochSet& e);
std::pair<double, double> meanSdOfRuns(const std::vector<RunAccuracy>& runs);  // mean and SD over the runs
// Pair `pair`'s accuracy, mean and SD over the runs that have it (NaN when none).
std::pair<double, double> meanSdOfPair(const std::vector<RunAccuracy>& runs, std::size_t pair);

struct TrainedModel {
  nlohmann::json model;
  CvResult cv;
  std::vector<RunAccuracy> runs;
  double run_mean = 0, run_sd = 0;
  PairwiseClassifier::PairFeatures features;  // of the classifier fitted on every trial
};
// The candidate with the highest CV accuracy (ties: the higher ROC-AUC, then the first).
std::size_t chooseBest(const std::vector<TrainedModel>& candidates);

TrainedModel trainModel(const EpochSet& e, const std::string& pipeline, int folds, int repeats, std::uint64_t seed,
                        const PipelineOptions& o, nlohmann::json provenance,
                        const std::function<void(int, int)>& progress = {}, bool adaptive = false);

}  // namespace sabci::decode
