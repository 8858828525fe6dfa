#pragma once
// The session recorder (docs/architecture.md, "Session recording (BIDS-EEG)"): one run's files,
// written as things happen and flushed at least every second, so that a crash loses at most
// the last second of EEG and no event.
//
// Where each file goes, and the BIDS metadata written beside them: session/bids_files.hpp
// (BIDS-EEG in sub-*/, the XDF of every stream and sabci's own logs in sourcedata/).
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "sabci/common/log.hpp"
#include "sabci/protocol/session_ports.hpp"
#include "sabci/robot/arm.hpp"
#include "sabci/session/bdf_writer.hpp"
#include "sabci/session/bids_files.hpp"
#include "sabci/session/lsl_recording.hpp"
#include "sabci/session/xdf_writer.hpp"
#include "sabci/vision/camera.hpp"
#include "sabci/vision/locator.hpp"

namespace sabci::session {

struct RecordingSetup {
  std::filesystem::path root;
  std::string participant;  // BIDS label: letters and digits
  int session = 1, run = 1;
  std::string task;  // BIDS label (the protocol's name without punctuation)
  std::string task_description;
  std::vector<std::string> channels;
  double rate_hz = 1000;
  double power_line_hz = 60;
  std::string device;  // "simulated participant (profile default)", "LSL stream ...", ...
  std::string manufacturer = "n/a";  // of the amplifier ("sabci" for the simulated participant)
  std::filesystem::path protocol_file, rig_file, model_file;  // copied into sabci/
  bool expect_displayed = false;                              // a stimulus window reports displayed onsets
};

// A BIDS label from free text: letters and digits only ("goal-cued" -> "goalcued").
std::string bidsLabel(const std::string& text);
std::string runStem(const RecordingSetup& s);
std::filesystem::path sessionDir(const std::filesystem::path& root, const std::string& participant, int session);
// The first run number with no EEG recording of this task in the session folder.
int nextFreeRun(const std::filesystem::path& root, const std::string& participant, int session,
                const std::string& task);

struct RecordedFiles {
  std::filesystem::path eeg, events, decisions, robot, vision, channels, sidecar, xdf;
  std::filesystem::path adapted_model;  // written by saveAdaptedModel (empty: none)
  std::filesystem::path timing;         // the run's measured lags (a rig with sensors; empty: none)
};

class Recorder final : public protocol::SessionObserver {
 public:
  // Creates the folders and files (refuses to overwrite an existing run).
  static Result<std::unique_ptr<Recorder>> create(RecordingSetup setup);
  ~Recorder() override;

  void onStarted() override;
  // The rig's other LSL streams, into the XDF from the session's start (before start() only).
  void recordLsl(std::unique_ptr<LslRecording> streams);
  void onEvent(const protocol::SessionEvent& e) override;
  void onDisplayed(std::int64_t id, double displayed_s) override;
  void onEeg(const eeg::EegChunk& chunk) override;
  // After an adaptive run (decode/adaptation.hpp): the model where the run left it, beside the
  // model copy in sourcedata (<stem>_model-adapted.json), for the next run to start from.
  Status saveAdaptedModel(const nlohmann::json& model);
  void onDecision(const protocol::TrialDecision& d) override;
  void onFinished(double end_s, bool aborted) override;

  // The robot log: every command the arm sends (listened to, never read from the bus), and its
  // state after every action as the run's device monitor read it.
  void recordArmCommands(robot::Arm& arm);
  void logArmState(const protocol::ActionReport& r, const Result<std::vector<robot::ServoState>>& state);
  void logVision(int trial, double time_s, const vision::Frame& frame, const vision::LocateResult& loc);

  const RecordedFiles& files() const { return files_; }
  bool closed() const { return closed_; }
  const RecordingSetup& setup() const { return setup_; }
  std::int64_t samplesWritten() const { return samples_; }

 private:
  Recorder() = default;
  void writeEventRow(const protocol::SessionEvent& e, const std::string& displayed);
  void flushHeld(bool all);
  void writeSidecar(double duration_s);
  void closeAll();

  RecordingSetup setup_;
  RecordedFiles files_;
  RunLayout layout_;
  std::filesystem::path camera_dir_;
  std::unique_ptr<BdfWriter> bdf_;
  // The XDF copy: a failure there is logged once and ends only the XDF (the BIDS files go on).
  std::unique_ptr<XdfWriter> xdf_;
  struct XdfIds {
    std::uint32_t eeg = 0, markers = 0, decisions = 0, robot = 0, vision = 0;
  } xdf_ids_;
  void toXdf(const Status& s);
  void xdfString(std::uint32_t stream, const std::string& text, double stamp);
  std::vector<double> xdf_values_;  // scratch: a chunk as doubles
  std::vector<float> xdf_pending_;  // the last chunk of EEG, written with the next (or at the end)
  std::int64_t xdf_pending_at_ = 0;
  void flushXdfEeg(std::int64_t end_sample);  // -1: all of it
  std::unique_ptr<LslRecording> lsl_;
  bool lsl_started_ = false;
  std::FILE *events_ = nullptr, *decisions_ = nullptr, *robot_ = nullptr, *vision_ = nullptr, *log_ = nullptr;
  log::SinkId sink_ = -1;
  bool decisions_header_ = false;
  std::mutex mutex_;  // robot commands may come from another thread (emergency stop)
  // The arm's commands are logged from session zero on (their stamps are session time from then).
  std::atomic<bool> started_{false};
  struct Held {
    protocol::SessionEvent e;
    double displayed = -1;
  };
  std::vector<Held> held_;  // stimulus rows waiting for their displayed onset
  static constexpr std::size_t kMaxHeld = 64;
  static constexpr double kEegLag_s = 5.0;
  double last_time_s_ = 0, latest_event_s_ = 0;
  std::int64_t synced_records_ = 0;
  void syncTables();  // fflush + fsync of every table
  std::int64_t samples_ = 0;
  bool closed_ = false;
};

}  // namespace sabci::session
