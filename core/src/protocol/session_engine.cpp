#include "sabci/protocol/session_engine.hpp"

#include <algorithm>
#include <cmath>

#include "sabci/common/log.hpp"
#include "sabci/decode/online_decoder.hpp"

namespace sabci::protocol {

std::vector<TrialPlan> planRun(const Protocol& p, std::uint64_t seed) {
  const std::vector<Cue> cues = stimulusOrder(p, seed);
  // The rests come from their own stream so that changing the class counts keeps them apart.
  std::mt19937_64 rng(seed ^ 0x9E3779B97F4A7C15ull);
  std::uniform_real_distribution<double> rest(p.inter_stimulus_min_s, p.inter_stimulus_max_s);
  std::vector<TrialPlan> plan;
  plan.reserve(cues.size());
  for (std::size_t i = 0; i < cues.size(); ++i) {
    const double isi = p.inter_stimulus_max_s > p.inter_stimulus_min_s ? rest(rng) : p.inter_stimulus_min_s;
    // Millisecond resolution: the onsets in the files are then exact in samples at 1000 Hz.
    plan.push_back({static_cast<int>(i + 1), cues[i], std::round(isi * 1000.0) / 1000.0});
  }
  return plan;
}

const char* phaseName(Phase p) {
  switch (p) {
    case Phase::kIdle:
      return "idle";
    case Phase::kBaseline:
      return "baseline";
    case Phase::kPreStimulus:
      return "pre-stimulus";
    case Phase::kStimulus:
      return "stimulus";
    case Phase::kIntent:
      return "intent";
    case Phase::kAction:
      return "action";
    case Phase::kInterStimulus:
      return "inter-stimulus";
    case Phase::kPaused:
      return "paused";
    case Phase::kFinished:
      return "finished";
  }
  return "?";
}

SessionEngine::SessionEngine(const Protocol& protocol, std::vector<TrialPlan> plan, time::Clock& clock,
                             eeg::EegSource& eeg, EngineSettings settings)
    : protocol_(protocol), plan_(std::move(plan)), clock_(clock), eeg_(eeg), settings_(settings) {}

double SessionEngine::trialLength(const TrialPlan& t) const {
  return protocol_.cross_s + protocol_.beep_s + protocol_.stimulus_s + t.inter_stimulus_s;
}

double SessionEngine::plannedTotalS() const {
  double s = protocol_.baseline_s;
  for (const auto& t : plan_) s += trialLength(t);
  return std::ceil(s);
}

double SessionEngine::plannedRemainingS() const {
  if (phase_.load() == Phase::kFinished) return 0;
  double s = 0;
  const int current = trial_.load();
  for (const auto& t : plan_)
    if (t.trial >= current) s += trialLength(t);
  if (current == 0) s += protocol_.baseline_s;
  return s;
}

std::int64_t SessionEngine::sampleAt(double t) const {
  return static_cast<std::int64_t>(std::llround(t * eeg_.info().sampling_rate_hz));
}

SessionEvent SessionEngine::record(EventType type, std::string value, double duration_s, int trial, double onset_s,
                                   Cue cue) {
  SessionEvent e{next_event_id_++, onset_s >= 0 ? onset_s : clock_.nowSeconds(), duration_s, type, std::move(value), trial, cue};
  for (auto* o : observers_) o->onEvent(e);
  return e;
}

void SessionEngine::pump() {
  chunk_.data.clear();
  auto n = eeg_.read(clock_.now(), chunk_);
  if (!n) {
    if (eeg_failures_++ == 0) log::warn("session", "EEG: ", n.error().message);
    if (eeg_failures_ == settings_.eeg_failures && !eeg_fault_)
      fault("eeg", n.error().message + " (" + std::to_string(eeg_failures_) + " reads in a row)", true);
    return;
  }
  eeg_failures_ = 0;
  for (const auto& incident : eeg_.takeIncidents())  // a gap in the stream, with its length
    record(EventType::kEegGap, "", incident.duration_s, 0, incident.onset_s);
  watchEeg(*n > 0);
  if (*n == 0) return;
  samples_ += static_cast<std::int64_t>(*n);
  if (decoder_) decoder_->process(chunk_.data.data(), chunk_.samples());
  for (auto* o : observers_) o->onEeg(chunk_);
}

void SessionEngine::watchEeg(bool got_samples) {
  const double now = clock_.nowSeconds();
  if (!got_samples) {
    flowing_since_s_ = -1;
    if (!eeg_fault_ && now - last_sample_s_ >= settings_.eeg_stall_s)
      fault("eeg", "no samples for " + std::to_string(static_cast<int>(settings_.eeg_stall_s)) + " s", true);
    return;
  }
  last_sample_s_ = now;
  if (!eeg_fault_) return;
  if (flowing_since_s_ < 0) flowing_since_s_ = now;
  if (now - flowing_since_s_ < settings_.eeg_recovered_s) return;
  eeg_fault_ = false;
  record(EventType::kDeviceRecovered, "eeg: data again", 0, 0);
  log::info("session", "EEG: data again; the session goes on");
  if (phase_ == Phase::kPaused || pause_requested_.load()) doResume(false);
}

void SessionEngine::reportFault(std::string device, std::string what) {
  clock_.schedule(clock_.now(), [this, device = std::move(device), what = std::move(what)] {
    fault(device, what, false);
  });
}

void SessionEngine::fault(const std::string& device, const std::string& what, bool resumes_itself) {
  if (finished_ || phase_ == Phase::kFinished) return;
  ++faults_;
  const std::string advice = device == "eeg" ? "check the amplifier and its stream; the session goes on when data returns"
                             : device == "robot"
                                 ? "the arm is held: check the servo cables and power, then resume"
                                 : "check the device, then resume";
  record(EventType::kDeviceFault, device + ": " + what + "; " + advice, 0, trial_.load());
  log::error("session", device, " failed: ", what, "; the session pauses (", advice, ")");
  if (device == "eeg" && resumes_itself) {
    eeg_fault_ = true;
    flowing_since_s_ = -1;
  } else {
    other_fault_ = true;
  }
  pause_requested_ = true;
}

void SessionEngine::schedulePump() {
  pump_event_ = clock_.scheduleIn(time::fromSeconds(settings_.pump_period_s), [this] {
    if (finished_) return;
    pump();
    schedulePump();
  });
}

Status SessionEngine::run() {
  if (protocol_.classify && !decoder_)
    return makeError(ErrorCode::kBadInput, "protocol " + protocol_.name + " classifies stimuli: a model is needed");
  if (protocol_.classify && !controller_)
    return makeError(ErrorCode::kBadInput, "protocol " + protocol_.name + " acts on decisions: a controller is needed");
  clock_.startSession();  // session zero: every stamp from here on is session time
  last_sample_s_ = 0;
  for (auto* o : observers_) o->onStarted();
  if (auto s = eeg_.start(clock_.now()); !s) return s;
  schedulePump();
  phase_ = Phase::kBaseline;
  record(EventType::kBaseline, "", protocol_.baseline_s, 0, 0.0);
  if (protocol_.classify && controller_) {
    // The robot goes to its starting state during the baseline (the EEG keeps flowing); the
    // first trial waits for both.
    in_task_ = true;
    controller_->prepare([this](ActionReport r) {  // session time, as every stamp
      in_task_ = false;
      if (!r.ok) log::error("session", "robot set-up: ", r.error);
      actions_.push_back(r);
      for (auto* o : observers_) o->onAction(r);
      firstTrial();
    });
  } else {
    firstTrial();
  }
  while (!finished_) clock_.runUntil(clock_.now() + std::chrono::seconds(1));
  return {};
}

void SessionEngine::firstTrial() {
  if (finished_ || phase_ == Phase::kFinished) return;
  const double first = std::max(protocol_.baseline_s, clock_.nowSeconds());
  pending_.push_back(clock_.schedule(time::fromSeconds(first), [this] { startTrial(0); }));
}

void SessionEngine::startTrial(std::size_t k) {
  pending_.clear();
  if (finished_) return;
  if (k >= plan_.size()) {
    finish(false);
    return;
  }
  if (pause_requested_.load()) {
    next_trial_ = k;
    phase_ = Phase::kPaused;
    record(EventType::kPause, "", 0, 0);
    return;
  }
  const TrialPlan& t = plan_[k];
  trial_ = t.trial;
  phase_ = Phase::kPreStimulus;
  const double start = clock_.nowSeconds();
  record(EventType::kCross, "", protocol_.cross_s, t.trial, start);
  if (protocol_.beep_s > 0) {
    pending_.push_back(clock_.schedule(time::fromSeconds(start + protocol_.cross_s),
                                       [this, t] { record(EventType::kBeep, "", protocol_.beep_s, t.trial); }));
  }
  const double onset = start + protocol_.cross_s + protocol_.beep_s;
  pending_.push_back(clock_.schedule(time::fromSeconds(onset), [this, k, onset] {
    const TrialPlan& tp = plan_[k];
    phase_ = Phase::kStimulus;
    if (decoder_) decoder_->beginEpoch(sampleAt(onset), sampleAt(onset + protocol_.stimulus_s), tp.cue.cls);
    record(EventType::kStimulus, std::string(name(tp.cue)), protocol_.stimulus_s, tp.trial, onset, tp.cue);
    pending_.push_back(clock_.schedule(time::fromSeconds(onset + protocol_.stimulus_s),
                                       [this, k, onset] { stimulusEnd(k, onset); }));
  }));
}

void SessionEngine::stimulusEnd(std::size_t k, double onset_s) {
  if (finished_) return;
  const TrialPlan& t = plan_[k];
  if (!protocol_.classify) {
    afterTrial(k);
    return;
  }
  pump();
  if (!decoder_->decisionReady()) {
    // A live stream may lag: wait for the epoch's last sample (at most one second).
    const double late = clock_.nowSeconds() - onset_s - protocol_.stimulus_s;
    if (late < 1.0) {
      pending_.push_back(
          clock_.scheduleIn(std::chrono::milliseconds(10), [this, k, onset_s] { stimulusEnd(k, onset_s); }));
      return;
    }
    log::warn("session", "trial ", t.trial, ": the epoch's samples did not arrive; no decision");
  }
  TrialDecision d;
  d.trial = t.trial;
  d.onset_s = onset_s;
  d.cue = t.cue;
  if (decoder_->decisionReady()) {
    decode::OnlineDecision od = decoder_->takeDecision();
    d.decision = od.decision;
    d.pairs = std::move(od.pairs);
    d.rejected = std::move(od.rejected);
    d.adapted = std::move(od.adapted);
    if (!d.rejected.empty()) log::info("session", "trial ", t.trial, ": rejected by the artefact gate (", d.rejected, "): NONE");
  }
  record(EventType::kDecision, std::string(name(d.decision)), 0, t.trial);
  if (protocol_.ask_intent && intents_) {
    // The question is posted; its answer is an event (intentAnswered). The pump keeps going.
    phase_ = Phase::kIntent;
    intent_k_ = k;
    intent_decision_ = std::move(d);
    intent_trial_ = t.trial;
    intents_->askIntent(t.trial);
    return;
  }
  act(k, std::move(d));
}

void SessionEngine::answerIntent(int trial, std::optional<MiClass> cls) {
  clock_.schedule(clock_.now(), [this, trial, cls] { intentAnswered(trial, cls); });
}

void SessionEngine::intentAnswered(int trial, std::optional<MiClass> cls) {
  if (finished_ || phase_ == Phase::kFinished || trial == 0 || intent_trial_.load() != trial) return;
  intent_trial_ = 0;
  TrialDecision d = std::move(intent_decision_);
  d.intent = cls;
  act(intent_k_, std::move(d));
}

void SessionEngine::act(std::size_t k, TrialDecision d) {
  const TrialPlan& t = plan_[k];
  if (protocol_.ask_intent) record(EventType::kIntent, d.intent ? std::string(name(*d.intent)) : "n/a", 0, t.trial);
  decisions_.push_back(d);
  for (auto* o : observers_) o->onDecision(d);

  phase_ = Phase::kAction;
  in_task_ = true;
  // The task is started; its end is an event (the clock, the EEG and the display run on meanwhile).
  controller_->act(t.trial, d.decision, [this, k](ActionReport r) { actionDone(k, std::move(r)); });
}

void SessionEngine::actionDone(std::size_t k, ActionReport r) {
  in_task_ = false;
  if (finished_ || phase_ == Phase::kFinished) return;  // an abort ended the log: nothing follows it
  const TrialPlan& t = plan_[k];
  actions_.push_back(r);
  for (auto* o : observers_) o->onAction(r);
  record(EventType::kAction, r.ok ? text(r.task) : text(r.task) + " (" + r.error + ")", r.end_s - r.start_s, t.trial, r.start_s);
  afterTrial(k);
}

void SessionEngine::afterTrial(std::size_t k) {
  if (finished_) return;
  phase_ = Phase::kInterStimulus;
  const TrialPlan& t = plan_[k];
  const double now = clock_.nowSeconds();
  // The inter-stimulus rest runs from the stimulus end, where the robot task starts (the
  // goal-selection BCI acts within the rest); a task that overran it delays the next trial
  // rather than shortening the rest the protocol gives the participant.
  const double rest_start = protocol_.classify && !actions_.empty() ? actions_.back().start_s : now;
  const double next = std::max(rest_start + t.inter_stimulus_s, now);
  if (now > rest_start + t.inter_stimulus_s)
    log::warn("session", "trial ", t.trial, ": the robot task overran the inter-stimulus rest by ",
              now - rest_start - t.inter_stimulus_s, " s");
  pending_.push_back(clock_.schedule(time::fromSeconds(next), [this, k] { startTrial(k + 1); }));
}

void SessionEngine::finish(bool aborted) {
  if (finished_ || phase_ == Phase::kFinished) return;
  aborted_ = aborted;
  intent_trial_ = 0;  // a question still open is closed unanswered
  for (auto id : pending_) clock_.cancel(id);
  pending_.clear();
  if (in_task_ && controller_) controller_->cancel();  // nothing more of the task is sent
  in_task_ = false;
  // The recording ends on the next whole second (whole BDF+ data records).
  const double now = clock_.nowSeconds();
  const double end = std::ceil(now - 1e-9);
  phase_ = Phase::kFinished;
  clock_.schedule(time::fromSeconds(end), [this, end, aborted] {
    pump();
    clock_.cancel(pump_event_);
    eeg_.stop();
    finished_ = true;
    end_s_ = end;
    for (auto* o : observers_) o->onFinished(end, aborted);
  });
}

void SessionEngine::pause() { pause_requested_ = true; }

void SessionEngine::resume() {
  clock_.schedule(clock_.now(), [this] { doResume(true); });
}

void SessionEngine::doResume(bool by_experimenter) {
  if (by_experimenter) {
    other_fault_ = false;
  } else if (other_fault_ || (resume_guard_ && !resume_guard_())) {
    return;  // another device's fault, or the emergency stop, waits for the experimenter
  }
  pause_requested_ = false;
  if (phase_ != Phase::kPaused || finished_) return;
  record(EventType::kResume, "", 0, 0);
  phase_ = Phase::kInterStimulus;
  const std::size_t k = next_trial_;
  pending_.push_back(clock_.scheduleIn(time::fromSeconds(settings_.resume_delay_s), [this, k] { startTrial(k); }));
}

void SessionEngine::abort() {
  clock_.schedule(clock_.now(), [this] {
    if (finished_ || phase_ == Phase::kFinished) return;
    record(EventType::kAbort, "", 0, trial_.load());
    finish(true);
  });
}

void SessionEngine::reportDisplayed(std::int64_t event_id, double displayed_s) {
  clock_.schedule(clock_.now(), [this, event_id, displayed_s] {
    for (auto* o : observers_) o->onDisplayed(event_id, displayed_s);
  });
}

}  // namespace sabci::protocol
