#pragma once
// Training a decoder as a Job (study/job.hpp): the one orchestration behind `sabci-cli train`
// and the console's Training view. It loads the training runs' epochs (or takes those a front end
// has loaded for its r² maps), trains and cross-validates each candidate pipeline
// (decode::trainModel: 10 x 5-fold by default, scikit-learn's folds, seed 0), keeps the best (the
// paper, section 3.3: "the classifier with the highest performance obtained at the last training
// session"), and writes the same provenance whatever front end asked.
//
// Training touches no device: its emergency stop is an abort, which ends it after the fold in
// progress (the fold's fit is not interrupted). Progress: folds done of all candidates' folds.
#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "sabci/common/result.hpp"
#include "sabci/decode/classifier.hpp"
#include "sabci/decode/epochs.hpp"
#include "sabci/eeg/recording.hpp"
#include "sabci/study/job.hpp"

namespace sabci::study {

struct TrainingCandidate {
  std::string pipeline;
  decode::PipelineOptions options;
  std::string label() const;  // "paper", "paper (Table III procedure)", "ts-lr", ...
};

// The candidates a choice names: pipeline names separated by commas, or "best" (every pipeline
// but acm, whose nested CV costs about 50 times a plain fit, and paper with the paper's Table III
// procedure). `base` is each candidate's options; `paper_procedure` applies to "paper".
// An unknown name is an error that lists the known ones.
Result<std::vector<TrainingCandidate>> trainingCandidates(const std::string& choice, const decode::PipelineOptions& base,
                                                          bool paper_procedure = false);

struct TrainingConfig {
  std::vector<std::string> inputs;  // recordings or session folders
  // Of a folder, the training runs (the paper's five runs of 30 stimuli before the BCI runs);
  // `--runs` chooses others (a run given as a file is always taken).
  eeg::RunSelection runs{{"training"}};
  std::string events = decode::kDefaultEventMap;
  double window_start_s = 0.5, window_end_s = 3.5;  // after the cue
  decode::AcquisitionChain acquisition;  // the paper's chain before the epochs are cut (off by default)
  // The artefact gate (decode/artefact_gate.hpp; on by default, `--no-artefact-gate` off): the EEG
  // channels only, the EOG regression when the inputs have EOG, and the potato, whose rejected
  // trials the training leaves out (TrainingOutcome::rejected). Epochs a front end loads itself
  // carry their own gate (decode::loadEpochs); the potato is fitted here for them too.
  bool artefact_gate = true;
  // Session-to-session transfer (decode/recentre.hpp; `train --transfer`): each input is a session
  // (a session folder, or a recording) whose trials are re-centred by that session's own
  // reference before anything else; the model then re-centres the stream of the session it
  // decodes. Not for the paper pipeline, whose electrode band powers do not transfer.
  bool transfer = false;
  // Co-adaptive decoding (decode/adaptation.hpp; `train --adaptive`): the model adapts each pair's
  // bias during a run, logged trial by trial; a run or a replay may freeze it.
  bool adaptive = false;
  // Loaded already by the front end (the console's r² maps); else loaded from `inputs`.
  std::shared_ptr<const decode::LoadedEpochs> epochs;
  std::vector<TrainingCandidate> candidates;
  int folds = 5, repeats = 10;
  std::uint64_t seed = 0;
};

struct TrainingOutcome {
  std::shared_ptr<const decode::LoadedEpochs> epochs;  // the trials trained on (the gate's rejected left out)
  // the trials the gate's potato rejected: their indices among the trials loaded, and why
  std::vector<std::size_t> rejected;
  std::size_t loaded = 0;  // trials loaded, rejected ones included
  std::vector<TrainingCandidate> candidates;
  std::vector<decode::TrainedModel> trained;  // one per candidate
  std::size_t best = 0;
  const decode::TrainedModel& chosen() const { return trained[best]; }
};

class TrainingObserver {
 public:
  virtual ~TrainingObserver() = default;
  virtual void onProgress(const JobProgress&) {}  // after each fold, on the job's thread
};

class Training final : public Job {
 public:
  // Loads the epochs (unless given): a missing file, no trials, too few folds are errors.
  static Result<std::unique_ptr<Training>> open(const TrainingConfig& config);
  const decode::LoadedEpochs& epochs() const { return *epochs_; }  // the trials it trains on
  const std::vector<std::size_t>& rejected() const { return rejected_; }  // of the trials loaded
  void addObserver(TrainingObserver* o);  // before start()
  // Trains every candidate on the calling thread. Once. kAborted after abort().
  Result<TrainingOutcome> start();

  JobKind kind() const override { return JobKind::kTraining; }
  bool movesArm() const override { return false; }
  void abort() override { aborted_ = true; }
  void emergencyStop() override { abort(); }
  void releaseStop() override {}
  bool stopEngaged() const override { return false; }
  JobProgress jobProgress() const override;

 private:
  explicit Training(TrainingConfig c) : config_(std::move(c)) {}
  TrainingConfig config_;
  std::shared_ptr<const decode::LoadedEpochs> epochs_;
  std::vector<std::size_t> rejected_;
  std::size_t loaded_ = 0;
  std::size_t sessions_ = 0;  // with transfer: the inputs that gave trials
  std::vector<TrainingObserver*> observers_;
  bool started_ = false;
  std::atomic<bool> aborted_{false};
  mutable std::mutex mutex_;
  JobProgress progress_;
};

}  // namespace sabci::study
