#pragma once
// MOABB's within-session evaluation (Jayaram and Barachant 2018; Chevallier et al. 2024): per
// session, stratified k-fold cross-validation (5 folds); the score of a fold is its accuracy and,
// with two classes, the ROC-AUC of the decision values; a pipeline's figure is the mean and SD
// over every fold of every session (and repeat). `sabci-cli evaluate` prints it as a table and
// a plot.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sabci/decode/classifier.hpp"
#include "sabci/common/result.hpp"
#include "sabci/decode/epochs.hpp"
#include "sabci/decode/recentre.hpp"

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

// Across sessions (MOABB's CrossSession: each session tested with a classifier trained on the
// others), optionally with re-centering (recentre.hpp) and with k "calibration" runs of the
// tested session added to the training (k = 0..: its first k runs, in the order the session lists
// them; Zanini et al. 2018's few-calibration set-up):
//  - kCrossSession: the other sessions and the k runs as recorded;
//  - kTransfer: each other session re-centred as a whole, the tested session re-centred causally
//    run by run (recentreCausally: what the online decoder does), its k runs with it.
// Every k is tested on the same trials: the tested session's runs after the largest k. For k >= 1
// a "fresh" figure beside it: the same test trials, classified by a model of the k runs alone
// (what the paper does each day, with fewer runs). One score per tested session (its accuracy,
// and ROC-AUC with two classes), mean and SD over sessions. Sessions must have the same channels,
// rate, classes and window; kBadInput naming the session otherwise, or when a session has no run
// left to test.
enum class SessionProtocol { kCrossSession, kTransfer };
struct AcrossSessions {
  SessionProtocol protocol = SessionProtocol::kCrossSession;
  Recentring recentring;  // kTransfer: its parameters (on is implied)
  std::vector<int> calibration_runs{0};
  // train on the sessions before the tested one only (a new day: only earlier days exist), so the
  // first session is not tested; false: on all the others (MOABB's CrossSession)
  bool earlier_only = false;
  // kTransfer with k >= 1: the tested session also stretched and rotated onto the training
  // sessions by its k runs' labels (Riemannian Procrustes analysis, procrustesAlign in recentre.hpp)
  bool procrustes = false;
};
struct CalibrationPoint {
  int runs = 0;
  PipelineEvaluation across;                // sessions[i]: the session tested[i] (one fold)
  std::optional<PipelineEvaluation> fresh;  // k >= 1
};
struct SessionsEvaluation {
  std::string pipeline;
  std::vector<std::size_t> tested;       // the sessions tested, in order (indices of the input)
  std::vector<CalibrationPoint> points;  // in calibration_runs' order
};
// `progress(done, total)` after each tested session of each k and pipeline.
Result<std::vector<SessionsEvaluation>> evaluateAcrossSessions(const std::vector<EvaluationSession>& sessions,
                                                               const std::vector<std::string>& pipelines,
                                                               const AcrossSessions& how,
                                                               const std::function<void(int, int)>& progress = {},
                                                               const PipelineOptions& options = {});
// The runs of a session's epochs: each trial's run index (0, 1, ... in order of first appearance
// of its source file).
std::vector<int> runIndex(const EpochSet& e);

}  // namespace sabci::decode
