#pragma once
// An LSL stream as the session's EEG source (rig `eeg: lsl:NAME`): resolved by name (or
// "type=EEG,source_id=..."), channel labels from the stream's full header, samples mapped from
// the outlet's clock to the session clock with LSL time correction (refreshed every 10 s).
// When the stream goes away and comes back the inlet reconnects; the samples missing meanwhile
// (from the stream's timestamps) are recorded as zeros so that the recording's time axis stays
// true, and the gap is an incident ("eeg_gap", onset and length) for the session's events.
// Timestamps are the peer's word: gaps never make the samples run ahead of real time (at most
// (elapsed + kSlack_s) x rate samples exist at any moment), so a forged jump costs nothing.
#include <memory>

#include "sabci/eeg/eeg_source.hpp"
#include "sabci/eeg/gap_detector.hpp"
#include "sabci/lsl/inlet.hpp"

namespace sabci::eeg {

class LslSource final : public EegSource {
 public:
  static Result<std::unique_ptr<LslSource>> open(const std::string& spec, double resolve_timeout_s = 5.0,
                                                 const lsl::Config& config = lsl::loadConfig());
  const StreamInfo& info() const override { return info_; }
  Status start(time::Nanos now) override;
  void stop() override;
  Result<std::size_t> read(time::Nanos now, EegChunk& out) override;
  std::vector<EegEvent> takeIncidents() override;
  static constexpr double kSlack_s = 1.0;
  static constexpr double kStartGap_s = 0.1;  // a longer wait for the first sample is an incident
  static constexpr std::size_t kMaxIncidents = 1000;  // kept between two session pumps

  const GapDetector& gaps() const { return gaps_; }
  double timeCorrectionS() const { return inlet_ ? inlet_->lastTimeCorrection() : 0.0; }
  const lsl::StreamInfo& stream() const { return stream_; }

 private:
  LslSource() = default;
  lsl::StreamInfo stream_;
  lsl::Config config_;
  StreamInfo info_;
  std::unique_ptr<lsl::Inlet> inlet_;
  double lsl_at_start_ = 0, session_at_start_ = 0;
  std::int64_t next_index_ = 0;
  double last_ts_ = -1;
  GapDetector gaps_;
  std::vector<lsl::Sample> scratch_;
  std::vector<EegEvent> incidents_;
};

}  // namespace sabci::eeg
