#include "sabci/eeg/lsl_source.hpp"

#include <cmath>
#include <limits>

#include "sabci/common/format.hpp"
#include "sabci/common/log.hpp"
#include "sabci/eeg/montage.hpp"
#include "sabci/lsl/limits.hpp"

namespace sabci::eeg {

Result<std::unique_ptr<LslSource>> LslSource::open(const std::string& spec, double timeout_s,
                                                   const lsl::Config& config) {
  const auto found = lsl::resolve(lsl::queryFor(spec), timeout_s, config, 1);
  if (found.empty())
    return makeError(ErrorCode::kTimeout, "LSL: no stream " + spec + " found within " + decimal(timeout_s) +
                                               " s (scope " + config.scope + ")");
  std::unique_ptr<LslSource> s(new LslSource());
  s->config_ = config;
  auto full = lsl::fetchFullInfo(found.front());
  s->stream_ = full ? *full : found.front();
  if (s->stream_.format == lsl::ChannelFormat::kString)
    return makeError(ErrorCode::kBadInput, "LSL: " + spec + " is a string stream, not EEG");
  if (s->stream_.nominal_srate <= 0)
    return makeError(ErrorCode::kBadInput, "LSL: " + spec + " has an irregular rate, not EEG");
  s->info_.name = s->stream_.name;
  s->info_.type = s->stream_.type;
  s->info_.sampling_rate_hz = s->stream_.nominal_srate;
  if (s->stream_.channel_count < 1 || s->stream_.channel_count > lsl::limits::kMaxChannels)
    return makeError(ErrorCode::kBadInput, "LSL: " + spec + " states " + std::to_string(s->stream_.channel_count) +
                                               " channels (1.." + std::to_string(lsl::limits::kMaxChannels) + ")");
  for (int k = 0; k < s->stream_.channel_count; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    s->info_.labels.push_back(uk < s->stream_.channel_labels.size() && !s->stream_.channel_labels[uk].empty()
                                  ? montage::normalise(s->stream_.channel_labels[uk])
                                  : "ch" + std::to_string(k + 1));
  }
  return s;
}

Status LslSource::start(time::Nanos now) {
  // the two clocks read together (`now` was read just before the call), before connecting: the
  // connection's own time must not shift the mapping
  lsl_at_start_ = lsl::lslClock();
  session_at_start_ = time::toSeconds(now);
  auto in = lsl::Inlet::open(stream_, config_);
  if (!in) return in.error();
  inlet_ = std::move(*in);
  next_index_ = 0;
  last_ts_ = -1;
  incidents_.clear();
  return {};
}

void LslSource::stop() {
  if (inlet_) inlet_->close();
}

std::vector<EegEvent> LslSource::takeIncidents() {
  std::vector<EegEvent> out;
  out.swap(incidents_);
  return out;
}

Result<std::size_t> LslSource::read(time::Nanos /*now*/, EegChunk& out) {
  if (!inlet_) return makeError(ErrorCode::kRefused, "LSL source not started");
  // the probe thread keeps the correction fresh; reading it never waits on the network
  const double correction = inlet_->lastTimeCorrection();
  scratch_.clear();
  inlet_->pull(scratch_);
  const std::size_t nc = info_.labels.size();
  const double rate = info_.sampling_rate_hz, period = 1.0 / rate;
  if (out.data.empty()) {
    out.first_index = next_index_;
    out.channels = nc;
  }
  // However the peer's timestamps jump, the samples never run ahead of real time: at most
  // (time since start + kSlack_s) x rate of them, gaps included.
  const auto admitted = static_cast<std::int64_t>((lsl::lslClock() - lsl_at_start_ + kSlack_s) * rate);
  std::size_t added = 0;
  for (std::size_t i = 0; i < scratch_.size(); ++i) {
    const auto& s = scratch_[i];
    if (last_ts_ < 0 && next_index_ == 0 && inlet_->timeCorrectionKnown()) {
      // The first sample: sample k of the recording is session time k / rate. Samples stamped
      // before the session's start are not its; the time from the start to the first sample
      // (the inlet connecting, the peer's chunking) is recorded as zeros, so that the EEG lies on
      // the events' time base (an incident when longer than kStartGap_s). Only once the clock
      // offset is known (else, as a stamp a second or more off: the samples as they come).
      const double at = s.timestamp + correction - lsl_at_start_ + session_at_start_;
      if (std::isfinite(at) && at < -0.5 * period && at > -kSlack_s) continue;
      const double lead = std::isfinite(at) && at < kSlack_s ? std::min(at, static_cast<double>(admitted) * period) : 0.0;
      const auto fill = static_cast<std::int64_t>(std::llround(std::max(0.0, lead) * rate));
      if (fill > 0) {
        if (out.data.empty()) out.first_time_s = at - static_cast<double>(fill) * period;
        out.data.insert(out.data.end(), static_cast<std::size_t>(fill) * nc, 0.0f);
        if (static_cast<double>(fill) * period > kStartGap_s) {
          incidents_.push_back({0.0, static_cast<double>(fill) * period, "eeg_gap", 0});
          log::warn("lsl", info_.name, ": the stream's first sample came ", static_cast<double>(fill) * period,
                    " s after the session's start; recorded as a gap");
        }
        next_index_ += fill;
        added += static_cast<std::size_t>(fill);
      }
    }
    if (last_ts_ >= 0) {
      const double steps = std::round((s.timestamp - last_ts_) / period) - 1;
      if (steps > 0) {
        // a gap: the samples it lacks, so that what follows stays at its time, bounded by real time
        const auto later = static_cast<std::int64_t>(scratch_.size() - i);
        const std::int64_t room = std::max<std::int64_t>(0, admitted - next_index_ - later);
        const std::int64_t missing = steps < 1e15 ? static_cast<std::int64_t>(steps) : std::numeric_limits<std::int64_t>::max();
        const std::int64_t fill = std::min(missing, room);
        gaps_.observe(next_index_ + missing);
        if (out.data.empty()) out.first_time_s = s.timestamp + correction - lsl_at_start_ + session_at_start_ - fill * period;
        out.data.insert(out.data.end(), static_cast<std::size_t>(fill) * nc, 0.0f);
        const double onset = session_at_start_ + static_cast<double>(next_index_) * period;
        incidents_.push_back({onset, static_cast<double>(fill) * period, "eeg_gap", next_index_});
        if (incidents_.size() > kMaxIncidents) incidents_.erase(incidents_.begin());
        log::warn("lsl", info_.name, ": ", missing, " samples missing (", static_cast<double>(missing) * period,
                  " s); ", fill, " recorded as a gap", fill < missing ? " (the rest would run ahead of real time)" : "");
        next_index_ += fill;
        added += static_cast<std::size_t>(fill);
      } else {
        gaps_.observe(next_index_);
      }
    }
    if (out.data.empty()) out.first_time_s = s.timestamp + correction - lsl_at_start_ + session_at_start_;
    for (std::size_t c = 0; c < nc; ++c) {
      const double v = c < s.values.size() ? s.values[c] : 0.0;
      out.data.push_back(std::isfinite(v) ? static_cast<float>(v) : 0.0f);
    }
    last_ts_ = s.timestamp;
    ++next_index_;
    ++added;
  }
  return added;
}

}  // namespace sabci::eeg
