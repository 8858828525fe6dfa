#pragma once
// The protocol timeline as a state machine on the Clock (paper sections 3.1-3.5): baseline,
// then per stimulus the pre-stimulus (green cross, and the beep in goal-selection runs), the
// stimulus, the classification at its end, the robot action, and the inter-stimulus rest.
// EEG is pumped from the source every 100 ms into the decoder and the observers. The same code
// runs in real time on a SystemClock and as fast as the CPU allows on a VirtualClock.
//
// Pause takes effect at the next trial boundary (a stimulus is never cut); abort stops at once.
// Both, like reportDisplayed(), may be called from another thread: they are posted to the
// clock and run on the engine's thread. The recording always ends on a whole second so the
// BDF+ file holds whole 1 s data records.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "sabci/eeg/eeg_source.hpp"
#include "sabci/protocol/protocol.hpp"
#include "sabci/protocol/session_ports.hpp"
#include "sabci/time/clock.hpp"

namespace sabci::decode {
class OnlineDecoder;
}

namespace sabci::protocol {

// One stimulus of a run as planned: the cue and the inter-stimulus rest after it.
struct TrialPlan {
  int trial = 0;  // 1-based
  Cue cue;
  double inter_stimulus_s = 0;
};
// Seeded: the same protocol and seed give the same cues and rests.
std::vector<TrialPlan> planRun(const Protocol& p, std::uint64_t seed);

enum class Phase { kIdle, kBaseline, kPreStimulus, kStimulus, kIntent, kAction, kInterStimulus, kPaused, kFinished };
const char* phaseName(Phase p);

// The failure policy (docs/failure-policy.md): a device that keeps failing pauses the session
// (at the trial boundary; a stimulus is never cut) with a `device_fault` event that says what
// failed and what to do. An EEG source resumes the session by itself once its data has flowed
// again for `eeg_recovered_s`; any other device waits for the experimenter.
struct EngineSettings {
  double pump_period_s = 0.1;
  double resume_delay_s = 1.0;   // rest after resume before the next pre-stimulus
  int eeg_failures = 10;         // consecutive failed reads (1 s at the pump period) escalate
  double eeg_stall_s = 2.0;      // no sample for this long (clock time) escalates
  double eeg_recovered_s = 2.0;  // data again for this long: the EEG fault is over
};

class SessionEngine {
 public:
  SessionEngine(const Protocol& protocol, std::vector<TrialPlan> plan, time::Clock& clock, eeg::EegSource& eeg,
                EngineSettings settings = {});

  void addObserver(SessionObserver* o) { observers_.push_back(o); }
  void setDecoder(decode::OnlineDecoder* d) { decoder_ = d; }  // needed when the protocol classifies
  void setController(Controller* c) { controller_ = c; }
  void setIntentSource(IntentSource* s) { intents_ = s; }
  // Consulted before the session resumes by itself (an EEG fault over): false keeps it paused
  // (the arm's emergency stop is engaged). Set before run().
  void setResumeGuard(std::function<bool()> g) { resume_guard_ = std::move(g); }

  // Runs the whole run on the calling thread; returns when it is finished or aborted.
  Status run();

  // Thread-safe.
  void pause();
  void resume();
  void abort();
  void reportDisplayed(std::int64_t event_id, double displayed_s);
  // The participant's stated intent for `trial` (empty: not known), after
  // IntentSource::askIntent. Ignored unless that trial's question is open.
  void answerIntent(int trial, std::optional<MiClass> cls);
  // A device failed beyond its retries (the failure policy): recorded as a `device_fault` event
  // with what to do, and the session pauses at the trial boundary. Thread-safe.
  void reportFault(std::string device, std::string what);
  std::int64_t faults() const { return faults_.load(); }
  int openIntentQuestion() const { return intent_trial_.load(); }  // the trial asked, or 0

  const Protocol& protocol() const { return protocol_; }
  Phase phase() const { return phase_.load(); }
  // The clock the run is on. run() marks session zero on it (Clock::startSession) as the EEG
  // starts: from then on its time is session time. The GUI schedules its device polls on it so
  // they run on the engine's thread.
  time::Clock& clock() { return clock_; }
  int currentTrial() const { return trial_.load(); }
  int trialCount() const { return static_cast<int>(plan_.size()); }
  // Seconds of the planned run left (from the plan's durations), for progress bars.
  double plannedRemainingS() const;
  double plannedTotalS() const;
  bool aborted() const { return aborted_; }
  double endS() const {
    return end_s_;
  }  // where the recording ended (session time)
  std::int64_t samplesRead() const { return samples_; }
  const std::vector<TrialDecision>& decisions() const { return decisions_; }
  const std::vector<ActionReport>& actions() const { return actions_; }

 private:
  SessionEvent record(EventType type, std::string value, double duration_s, int trial, double onset_s = -1,
                      Cue cue = {});
  void pump();
  void schedulePump();
  void startTrial(std::size_t k);
  void stimulusEnd(std::size_t k, double onset_s);
  void intentAnswered(int trial, std::optional<MiClass> cls);
  void fault(const std::string& device, const std::string& what, bool resumes_itself);
  void watchEeg(bool got_samples);
  void doResume(bool by_experimenter);
  void firstTrial();  // after the baseline and the robot's set-up
  void act(std::size_t k, TrialDecision d);
  void actionDone(std::size_t k, ActionReport r);
  void afterTrial(std::size_t k);
  void finish(bool aborted);
  std::int64_t sampleAt(double t) const;
  double trialLength(const TrialPlan& t) const;

  const Protocol& protocol_;
  std::vector<TrialPlan> plan_;
  time::Clock& clock_;
  eeg::EegSource& eeg_;
  EngineSettings settings_;
  std::vector<SessionObserver*> observers_;
  decode::OnlineDecoder* decoder_ = nullptr;
  Controller* controller_ = nullptr;
  IntentSource* intents_ = nullptr;

  std::atomic<Phase> phase_{Phase::kIdle};
  std::atomic<int> trial_{0};
  std::atomic<bool> pause_requested_{false};
  std::size_t next_trial_ = 0;  // while paused: the trial to start on resume
  bool finished_ = false, aborted_ = false;
  bool in_task_ = false;  // the controller's task (set-up or action) is under way
  std::atomic<int> intent_trial_{0};
  std::atomic<std::int64_t> faults_{0};
  int eeg_failures_ = 0;
  double last_sample_s_ = 0, flowing_since_s_ = -1;  // session seconds
  bool eeg_fault_ = false;    // the EEG's fault is open (it paused the run)
  bool other_fault_ = false;  // another device's fault paused the run: the experimenter resumes
  std::function<bool()> resume_guard_;
  std::size_t intent_k_ = 0;
  TrialDecision intent_decision_;  // the decision waiting for the intent
  double end_s_ = 0;  // clock time of the recording's first sample
  std::int64_t next_event_id_ = 1;
  std::int64_t samples_ = 0;
  time::EventId pump_event_ = 0;
  std::vector<time::EventId> pending_;  // the current trial's scheduled steps (cancelled on abort)
  eeg::EegChunk chunk_;
  std::vector<TrialDecision> decisions_;
  std::vector<ActionReport> actions_;
};

}  // namespace sabci::protocol
