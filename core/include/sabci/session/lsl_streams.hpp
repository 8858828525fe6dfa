#pragma once
// sabci's own LSL outlets during a run (a sink of the session, like the recorder; lsl/ stays a
// generic implementation of the protocol) (`sabci-cli run --lsl-markers`), so that LabRecorder and
// viewers see the session: `sabci-markers` (type Markers, one string channel: every event of
// _events.tsv as "type" or "type:value", e.g. "stimulus:LHIM", "decision:REST"),
// `sabci-decisions` (type Markers: "trial=3 cue=LHIM intent=n/a decision=LHIM"), and optionally
// the EEG the session reads (`sabci-eeg`, float32, the montage as channel labels). Timestamps
// are on the LSL clock: the session's start plus the event's onset (the start read when the session
// starts, from the session clock given: not when the outlets opened, which is earlier by the
// devices' opening).
#include <memory>

#include "sabci/lsl/outlet.hpp"
#include "sabci/protocol/session_ports.hpp"
#include "sabci/time/clock.hpp"

namespace sabci::session {

class LslStreams final : public protocol::SessionObserver {
 public:
  static Result<std::unique_ptr<LslStreams>> open(const eeg::StreamInfo& eeg, bool with_eeg,
                                                      const time::Clock* session_clock = nullptr,
                                                      const lsl::Config& config = lsl::loadConfig());
  void onStarted() override;  // base_: the LSL clock at session time 0
  void onEvent(const protocol::SessionEvent& e) override;
  void onDecision(const protocol::TrialDecision& d) override;
  void onEeg(const eeg::EegChunk& c) override;

  lsl::Outlet& markers() { return *markers_; }
  lsl::Outlet& decisions() { return *decisions_; }
  lsl::Outlet* eeg() { return eeg_.get(); }

 private:
  LslStreams() = default;
  double base_ = 0;  // lslClock() at session time 0
  const time::Clock* clock_ = nullptr;
  double rate_ = 1000;
  std::int64_t eeg_index_ = 0;
  std::unique_ptr<lsl::Outlet> markers_, decisions_, eeg_;
};

}  // namespace sabci::session
