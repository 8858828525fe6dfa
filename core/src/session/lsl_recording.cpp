#include "sabci/session/lsl_recording.hpp"

#include <cmath>

#include "sabci/common/format.hpp"
#include "sabci/common/log.hpp"

namespace sabci::session {

namespace {

XdfFormat xdfFormat(lsl::ChannelFormat f) {
  switch (f) {
    case lsl::ChannelFormat::kString: return XdfFormat::kString;
    case lsl::ChannelFormat::kDouble64:
    case lsl::ChannelFormat::kInt64: return XdfFormat::kDouble64;  // int64 beyond 2^53 loses its last bits
    case lsl::ChannelFormat::kInt32:
    case lsl::ChannelFormat::kInt16:
    case lsl::ChannelFormat::kInt8: return XdfFormat::kInt32;
    default: return XdfFormat::kFloat32;
  }
}

}  // namespace

Result<std::unique_ptr<LslRecording>> LslRecording::open(const std::vector<std::string>& specs, double timeout_s,
                                                         const lsl::Config& config) {
  if (static_cast<int>(specs.size()) > kMaxStreams)
    return makeError(ErrorCode::kBadInput, "record: at most " + std::to_string(kMaxStreams) + " LSL streams");
  std::unique_ptr<LslRecording> r(new LslRecording());
  for (const auto& spec : specs) {
    const auto found = lsl::resolve(lsl::queryFor(spec), timeout_s, config, 1);
    if (found.empty())
      return makeError(ErrorCode::kTimeout, "record: no LSL stream " + spec + " found within " +
                                                 decimal(timeout_s) + " s (scope " + config.scope + ")");
    Stream s;
    s.spec = spec;
    auto full = lsl::fetchFullInfo(found.front());
    s.info = full ? *full : found.front();
    if (s.info.channel_count < 1 || s.info.channel_count > XdfWriter::kMaxChannels)
      return makeError(ErrorCode::kBadInput, "record: LSL stream " + spec + " states " +
                                                 std::to_string(s.info.channel_count) + " channels");
    auto in = lsl::Inlet::open(s.info, config);
    if (!in) return makeError(in.error().code, "record: LSL stream " + spec + ": " + in.error().message);
    s.inlet = std::move(*in);
    // the first clock offset, measured now (before the session starts, when waiting costs nothing)
    if (auto c = s.inlet->timeCorrection(1.0); c) {
      s.first_correction = *c;
    } else {
      log::warn("session", "record: no time correction for ", spec, " (", c.error().message, "): offset 0 until one");
    }
    r->streams_.push_back(std::move(s));
  }
  return r;
}

Status LslRecording::begin(XdfWriter& xdf, double lsl_zero) {
  lsl_zero_ = lsl_zero;
  for (auto& s : streams_) {
    XdfStreamInfo i;
    i.name = s.info.name;
    i.type = s.info.type;
    i.channel_count = s.info.channel_count;
    i.nominal_srate = s.info.nominal_srate;
    i.format = xdfFormat(s.info.format);
    if (static_cast<int>(s.info.channel_labels.size()) == s.info.channel_count) i.channel_labels = s.info.channel_labels;
    i.source_id = s.info.source_id;
    auto id = xdf.addStream(i);
    if (!id) return id.error();
    s.xdf_id = *id;
    // the first offset before any sample: the writer then never stamps this stream with offset 0
    const double c = s.first_correction;
    if (Status st = xdf.clockOffset(s.xdf_id, lsl_zero - c, c - lsl_zero); !st) return st;
    s.last_offset_at = lsl_zero;
  }
  return {};
}

Status LslRecording::offset(XdfWriter& xdf, Stream& s, double lsl_now) {
  const double correction = s.inlet->lastTimeCorrection();
  s.last_offset_at = lsl_now;
  // collected now, on the stream's clock; its stamps + (correction - zero) = session time
  return xdf.clockOffset(s.xdf_id, lsl_now - correction, correction - lsl_zero_);
}

Status LslRecording::pump(XdfWriter& xdf, double lsl_now) {
  for (auto& s : streams_) {
    if (lsl_now - s.last_offset_at >= kOffsetEvery_s)
      if (Status st = offset(xdf, s, lsl_now); !st) return st;
    scratch_.clear();
    s.inlet->pull(scratch_, 100000);
    if (scratch_.empty()) continue;
    const auto nc = static_cast<std::size_t>(s.info.channel_count);
    const double step = s.info.nominal_srate > 0 ? 1.0 / s.info.nominal_srate : 0.0;
    if (s.info.format == lsl::ChannelFormat::kString) {
      for (auto& x : scratch_) {
        const double stamp = x.timestamp >= 0 ? x.timestamp : s.last_stamp + step;
        x.strings.resize(nc);
        if (Status st = xdf.writeStrings(s.xdf_id, x.strings, stamp); !st) return st;
        s.last_stamp = stamp;
      }
    } else {
      values_.clear();
      stamps_.clear();
      for (const auto& x : scratch_) {
        const double stamp = x.timestamp >= 0 ? x.timestamp : s.last_stamp + step;
        for (std::size_t k = 0; k < nc; ++k) values_.push_back(k < x.values.size() ? x.values[k] : 0.0);
        stamps_.push_back(stamp);
        s.last_stamp = stamp;
      }
      if (Status st = xdf.writeNumeric(s.xdf_id, values_, stamps_.front(), stamps_); !st) return st;
    }
    samples_ += static_cast<std::int64_t>(scratch_.size());
  }
  return {};
}

void LslRecording::close() {
  for (auto& s : streams_)
    if (s.inlet) s.inlet->close();
}

}  // namespace sabci::session
