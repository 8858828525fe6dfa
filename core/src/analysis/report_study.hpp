#pragma once
// What `sabci-cli report` reads from a study folder before it draws anything: every sabci run
// (its protocol copy, its performance recomputed from the files), the model of each training
// session (Table III), each participant's BCI and the P300 of their uncued runs with its ANOVA.
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "sabci/analysis/p300.hpp"
#include "sabci/analysis/performance.hpp"
#include "sabci/common/result.hpp"
#include "sabci/decode/model.hpp"
#include "sabci/protocol/protocol.hpp"
#include "sabci/session/bids_files.hpp"

namespace sabci::analysis::report {

enum class RunKind { kTraining, kCued, kUncued };
const char* kindName(RunKind k);

struct StudyRun {
  std::filesystem::path eeg;
  std::string subject, task;
  int session = 1, run = 1;
  RunKind kind = RunKind::kTraining;
  protocol::Protocol protocol;
  RunPerformance performance;
  session::RunLayout layout;
};

// The classifier of one training session (the paper's Table III row): the model a later run
// used, placed at the session its training runs were recorded in (the last one when several).
struct SessionModel {
  std::string subject;
  int session = 1;
  bool from_training_runs = false;  // false: no training runs in the model; placed where it was used
  decode::Model model;
  double train_mean = NAN, train_sd = NAN;  // the paper's training accuracy over the recorded runs
  int train_runs = 0;
  double cv_mean = NAN, cv_sd = NAN;
  // the accuracy the paper reports: per-run training accuracy when recorded, else the CV's
  double accuracy() const { return train_runs > 0 ? train_mean : cv_mean; }
  double accuracySd() const { return train_runs > 0 ? train_sd : cv_sd; }
};

struct TaskP300 {
  std::string task;
  protocol::Bci bci = protocol::Bci::kAny;  // the BCI of the task's runs
  std::vector<P300Row> rows;                          // one per run and channel
  std::map<std::string, std::vector<double>> grand;   // channel -> grand-average waveform (µV)
  std::vector<double> t_ms;
  std::optional<FatigueStats> stats;
  std::string stats_error;
  // The channel with the lowest one-way latency p (the comparison figures); the first channel
  // without statistics.
  std::string best_channel;
};

struct Subject {
  std::string id;
  std::set<protocol::Bci> bcis;  // the BCIs of its manipulation runs (a participant may use both; none: training only)
  std::set<int> sessions;
  std::vector<TaskP300> p300;  // one per uncued task
};

// One participant's use of one BCI, the unit of Figures 13-14 and of the comparison: the
// sessions with a run of that BCI (and the participant's training sessions), its uncued tasks'
// P300. A participant with training runs only has one use with bci kAny.
struct Use {
  const Subject* subject = nullptr;
  protocol::Bci bci = protocol::Bci::kAny;
  std::set<int> sessions;
  std::vector<const TaskP300*> p300;
  // `r` counts for this use: a training run of the participant, or a run of this BCI
  bool covers(const StudyRun& r) const;
  std::string label() const;  // "01, goal selection"
};

struct Study {
  std::vector<StudyRun> runs;
  std::vector<Subject> subjects;
  std::vector<SessionModel> models;  // by subject, then session
  const SessionModel* model(const std::string& subject, int session) const;
  std::vector<Use> uses() const;  // by participant, then BCI (process control first)
  // The training accuracy the model trained on `r` recorded for it (NaN: no model names the run).
  double trainingAccuracy(const StudyRun& r) const;
};

// Reads every run under `root`; a protocol copy or decisions file that does not load is an error
// naming it; folders that are not sabci runs are skipped.
Result<Study> collectStudy(const std::filesystem::path& root);

}  // namespace sabci::analysis::report
