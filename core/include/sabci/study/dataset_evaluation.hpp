#pragma once
// Offline evaluation of a whole dataset (issue 33; `sabci-cli evaluate DATASET_DIR`): the
// subjects and sessions of a BIDS folder (sabci's layout or any BIDS-EEG dataset whose runs have
// `_events.tsv`: ROOT/sub-<S>/[ses-<T>/]eeg/), each subject evaluated by decode's protocols
// (within-session k-fold CV, cross-session, transfer) on its own sessions, `jobs` subjects at a
// time on as many threads. Each subject's result is written as it finishes, to
// RESULTS/sub-<S>.json (written whole, then renamed: an interrupted evaluation leaves no half
// file), and a subject whose file is there with the same evaluation settings is not evaluated
// again (an interrupted evaluation resumes). A subject's numbers depend on its data and the
// settings only, never on `jobs` or on the order subjects finish in, so the table merged from the
// files (mergeSubjectResults, `sabci-cli evaluate merge`) is the same from `--jobs N` as from a
// Slurm job array of one task per subject (slurmArrayScript).
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sabci/common/result.hpp"
#include "sabci/decode/epochs.hpp"
#include "sabci/study/job.hpp"

namespace sabci::study {

struct DatasetSession {
  std::string subject, session;    // labels without sub-/ses- ("" when the dataset has no sessions)
  std::filesystem::path folder;    // the folder holding eeg/
};
// Every sub-*/[ses-*/]eeg/ with at least one recording (*_eeg.bdf|edf|gdf), subjects and sessions
// in label order; an error when there is none (the error names the folder).
Result<std::vector<DatasetSession>> discoverDataset(const std::filesystem::path& root);
// Whether `p` looks like a dataset's root (sub-* folders beside dataset_description.json or
// without recordings of its own) rather than a session folder or a file.
bool isDatasetRoot(const std::filesystem::path& p);

enum class DatasetProtocol { kWithinSession, kCrossSession, kTransfer };
const char* datasetProtocolName(DatasetProtocol p);

struct DatasetEvaluationConfig {
  std::filesystem::path root, results;  // results: the per-subject files' folder
  std::vector<std::string> pipelines;
  std::string events = decode::kDefaultEventMap;
  double t0_s = 0.5, t1_s = 3.5;
  int folds = 5, repeats = 1;
  std::uint64_t seed = 0;
  DatasetProtocol protocol = DatasetProtocol::kWithinSession;
  std::vector<int> calibration_runs{0};  // cross-session, transfer
  bool earlier_only = false;             // cross-session, transfer: train on earlier sessions only
  bool artefact_gate = true, zero_phase = true;
  std::vector<std::string> subjects;  // only these (a Slurm task's one); empty: every subject
  int jobs = 1;                       // subjects evaluated at once
};
// The settings a subject's file records and a resumed evaluation must match.
nlohmann::json datasetEvaluationSettings(const DatasetEvaluationConfig& c);

struct DatasetEvaluationOutcome {
  std::vector<std::filesystem::path> written, resumed;  // the subjects' files: evaluated now, found
  std::vector<std::string> failed;                       // "sub-X: why" (others still evaluated)
  bool aborted = false;
  double wall_s = 0;
};

class DatasetEvaluation final : public Job {
 public:
  // Refuses an unknown pipeline, a dataset with no recordings, a subject it does not have, and a
  // protocol across sessions for a dataset whose subjects have one session each.
  static Result<std::unique_ptr<DatasetEvaluation>> open(const DatasetEvaluationConfig& c);
  Result<DatasetEvaluationOutcome> start();
  const std::vector<std::string>& subjects() const { return subjects_; }
  JobKind kind() const override { return JobKind::kDatasetEvaluation; }
  bool movesArm() const override { return false; }
  void abort() override { aborted_ = true; }  // the subjects being evaluated finish, no new one starts
  void emergencyStop() override { aborted_ = true; }
  void releaseStop() override {}
  bool stopEngaged() const override { return false; }
  JobProgress jobProgress() const override;

 private:
  DatasetEvaluation() = default;
  nlohmann::json evaluateSubject(const std::string& subject) const;
  DatasetEvaluationConfig config_;
  std::vector<DatasetSession> sessions_;
  std::vector<std::string> subjects_;
  std::atomic<bool> aborted_{false};
  mutable std::mutex mutex_;
  JobProgress progress_;
};

// The per-subject files joined: their settings must agree (else an error naming the file);
// per pipeline the subjects' accuracies (each the mean over its sessions' folds, or its tested
// sessions) and their mean and SD across subjects, the same for ROC-AUC (two classes):
// {"evaluation": settings, "subjects": [...], "pipelines": {p: {"accuracy": {"mean", "sd",
// "per_subject"}, "roc_auc": {...}}}}.
Result<nlohmann::json> mergeSubjectResults(const std::vector<std::filesystem::path>& files);

// A Slurm batch script running the evaluation as a job array, one task per subject (task i
// evaluates subjects[i] with `cli`, writing RESULTS/sub-<S>.json), 1 CPU and `mem_mb` each, its
// logs in DIR/logs; `sbatch DIR/evaluate.sbatch`, then `sabci-cli evaluate merge RESULTS/*.json`.
std::string slurmArrayScript(const DatasetEvaluationConfig& c, const std::vector<std::string>& subjects,
                             const std::filesystem::path& cli, const std::filesystem::path& dir, int mem_mb = 2048,
                             int minutes_per_task = 60);

}  // namespace sabci::study
