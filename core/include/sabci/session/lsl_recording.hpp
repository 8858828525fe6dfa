#pragma once
// The other LSL streams a rig lists to record (`record: [lsl:type=Markers, lsl:Glove]`), into
// the run's XDF as LabRecorder records them: each stream's samples stamped on its own clock,
// and a ClockOffset chunk every 5 s with the offset that puts them on the session clock
// (XDF: session time = stamp + offset). The offset is the inlet's time correction (LSL:timedata
// probes, the smallest round trip) minus the LSL time of the session's start.
//
// Pumped on the run's thread (Recorder::onEeg): `pull` never blocks, and a stream that breaks
// is resumed by its inlet; what it sent meanwhile is lost and counted there.
#include <memory>
#include <string>
#include <vector>

#include "sabci/common/result.hpp"
#include "sabci/lsl/config.hpp"
#include "sabci/lsl/inlet.hpp"
#include "sabci/session/xdf_writer.hpp"

namespace sabci::session {

class LslRecording {
 public:
  static constexpr int kMaxStreams = 16;
  static constexpr double kOffsetEvery_s = 5.0;
  // Resolves and connects every `lsl:` spec (NAME, or name=/type=/source_id= terms); a spec not
  // found within timeout_s refuses the whole set, naming it.
  static Result<std::unique_ptr<LslRecording>> open(const std::vector<std::string>& specs, double timeout_s = 3.0,
                                                    const lsl::Config& config = lsl::loadConfig());
  // The streams' headers and first clock offsets in `xdf`; `lsl_zero` = lslClock() at session 0.
  Status begin(XdfWriter& xdf, double lsl_zero);
  // Moves what arrived into `xdf` (and a clock offset per stream every 5 s of `lsl_now`).
  Status pump(XdfWriter& xdf, double lsl_now);
  void close();
  std::size_t size() const { return streams_.size(); }
  std::int64_t samples() const { return samples_; }

 private:
  struct Stream {
    std::string spec;
    lsl::StreamInfo info;
    std::unique_ptr<lsl::Inlet> inlet;
    std::uint32_t xdf_id = 0;
    double last_offset_at = -1e300, last_stamp = 0;
    double first_correction = 0;  // measured at open()
  };
  LslRecording() = default;
  Status offset(XdfWriter& xdf, Stream& s, double lsl_now);
  std::vector<Stream> streams_;
  std::vector<lsl::Sample> scratch_;
  std::vector<double> values_, stamps_;
  double lsl_zero_ = 0;
  std::int64_t samples_ = 0;
};

}  // namespace sabci::session
