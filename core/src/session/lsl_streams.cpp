#include "sabci/session/lsl_streams.hpp"

#include "sabci/session/marker_text.hpp"

namespace sabci::session {

using lsl::Outlet;
using lsl::StreamInfo;
using lsl::ChannelFormat;
using lsl::Config;
using lsl::lslClock;

Result<std::unique_ptr<LslStreams>> LslStreams::open(const eeg::StreamInfo& eeg, bool with_eeg,
                                                     const time::Clock* session_clock, const Config& config) {
  std::unique_ptr<LslStreams> s(new LslStreams());
  StreamInfo m;
  m.name = "sabci-markers";
  m.type = "Markers";
  m.channel_count = 1;
  m.format = ChannelFormat::kString;
  m.source_id = "sabci-markers";
  auto markers = Outlet::open(m, config);
  if (!markers) return markers.error();
  s->markers_ = std::move(*markers);
  m.name = m.source_id = "sabci-decisions";
  auto decisions = Outlet::open(m, config);
  if (!decisions) return decisions.error();
  s->decisions_ = std::move(*decisions);
  if (with_eeg) {
    StreamInfo e;
    e.name = e.source_id = "sabci-eeg";
    e.type = "EEG";
    e.channel_count = static_cast<int>(eeg.channelCount());
    e.format = ChannelFormat::kFloat32;
    e.nominal_srate = eeg.sampling_rate_hz;
    e.channel_labels = eeg.labels;
    auto out = Outlet::open(e, config);
    if (!out) return out.error();
    s->eeg_ = std::move(*out);
  }
  s->rate_ = eeg.sampling_rate_hz > 0 ? eeg.sampling_rate_hz : 1000;
  s->base_ = lslClock();
  s->clock_ = session_clock;
  return s;
}

void LslStreams::onStarted() {
  // told right after session zero, but maybe after other observers: the session's own now
  base_ = lslClock() - (clock_ && clock_->sessionStarted() ? clock_->nowSeconds() : 0.0);
}

void LslStreams::onEvent(const protocol::SessionEvent& e) { markers_->pushString(markerText(e), base_ + e.onset_s); }

void LslStreams::onDecision(const protocol::TrialDecision& d) { decisions_->pushString(decisionText(d), base_ + d.onset_s); }

void LslStreams::onEeg(const eeg::EegChunk& c) {
  if (!eeg_) return;
  std::vector<double> v(c.channels);
  for (std::size_t s = 0; s < c.samples(); ++s) {
    for (std::size_t k = 0; k < c.channels; ++k) v[k] = c.at(s, k);
    eeg_->push(v, base_ + static_cast<double>(eeg_index_++) / rate_);
  }
}

}  // namespace sabci::session
