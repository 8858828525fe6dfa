#pragma once
// MOABB's within-session evaluation (Jayaram and Barachant 2018; Chevallier et al. 2024): per
// session, stratified k-fold cross-validation (5 folds); the score of a fold is its accuracy and,
// with two classes, the ROC-AUC of the decision values; a pipeline's figure is the mean and SD
// over every fold of every session (and repeat). `sabci-cli evaluate` prints it as a table and
// a plot.
#include <functional>
#include <string>
#include <vector>

#include "sabci/decode/classifier.hpp"
#include "sabci/decode/epochs.hpp"

namespace sabci::decode {

struct EvaluationSession {
  std::string name;
  EpochSet epochs;
};

struct PipelineEvaluation {
  std::string pipeline;
  std::vector<CvResult> sessions;  // in the order given
  std::vector<double> accuracy, auc;  // every fold of every session
  double mean_accuracy = 0, sd_accuracy = 0, mean_auc = 0, sd_auc = 0;  // auc NaN without two classes
};

// `progress(done, total)` after each fold of each pipeline and session.
std::vector<PipelineEvaluation> evaluateWithinSession(const std::vector<EvaluationSession>& sessions,
                                                      const std::vector<std::string>& pipelines, int folds = 5,
                                                      int repeats = 1, std::uint64_t seed = 0,
                                                      const std::function<void(int, int)>& progress = {},
                                                      const PipelineOptions& options = {});

}  // namespace sabci::decode
