#include "sabci/decode/replay.hpp"

#include <algorithm>
#include <cmath>

namespace sabci::decode {

Result<std::vector<ReplayedEpoch>> replay(const eeg::Recording& rec, OnlineDecoder decoder, const EventMap& map,
                                          double epoch_s, std::size_t chunk) {
  const double fs = rec.info.sampling_rate_hz;
  if (fs <= 0 || rec.samples <= 0) return makeError(ErrorCode::kBadInput, rec.file.string() + ": no samples to replay");
  if (chunk == 0) chunk = 1;
  // the cues, in time order, as the engine would open their epochs
  std::vector<ReplayedEpoch> epochs;
  std::vector<eeg::EegEvent> events = rec.events;
  std::stable_sort(events.begin(), events.end(), [](const auto& a, const auto& b) { return a.onset_s < b.onset_s; });
  for (const auto& e : events) {
    const auto m = map.find(e.label);
    if (m == map.end()) continue;
    const auto cue = parseCue(m->second);
    if (!cue) return makeError(ErrorCode::kBadInput, "--events: '" + m->second + "' is not a cue (LHIM, RHIM, REST or IMAGINE)");
    ReplayedEpoch r;
    r.onset_s = e.onset_s;
    r.cue = *cue;
    r.first_sample = std::llround(e.onset_s * fs);
    r.end_sample = std::llround((e.onset_s + (e.duration_s > 0 ? e.duration_s : epoch_s)) * fs);
    if (r.end_sample > rec.samples || r.end_sample <= r.first_sample) continue;
    if (!epochs.empty() && r.first_sample < epochs.back().end_sample) continue;
    r.trial = static_cast<int>(epochs.size()) + 1;
    epochs.push_back(r);
  }
  const std::size_t nc = rec.info.channelCount();
  std::size_t next = 0;  // the next epoch to open
  std::size_t open = epochs.size();
  for (std::int64_t at = 0; at < rec.samples;) {
    std::int64_t n = std::min<std::int64_t>(static_cast<std::int64_t>(chunk), rec.samples - at);
    // an epoch opens before its first sample goes in (live, at the stimulus onset)
    if (next < epochs.size() && epochs[next].first_sample >= at && epochs[next].first_sample < at + n) {
      if (epochs[next].first_sample > at) {
        n = epochs[next].first_sample - at;
      } else {
        decoder.beginEpoch(epochs[next].first_sample, epochs[next].end_sample, epochs[next].cue.cls);
        open = next++;
      }
    }
    decoder.process(rec.data.data() + static_cast<std::size_t>(at) * nc, static_cast<std::size_t>(n));
    at += n;
    if (decoder.decisionReady() && open < epochs.size()) {
      epochs[open].decision = decoder.takeDecision();
      open = epochs.size();
    }
  }
  return epochs;
}

}  // namespace sabci::decode
