#pragma once
// A streaming XDF 1.0 writer (the format of LabRecorder: github.com/sccn/xdf, "Specifications"),
// built like the BDF+ writer for crash safety. The file is the magic "XDF:" and chunks, each
// [NumLengthBytes][Length][Tag u16][content], little-endian:
//   1 FileHeader (XML), 2 StreamHeader (stream id u32 + XML), 3 Samples (stream id, a variable-
//   length sample count, then per sample [TimeStampBytes 0|8][f64 time stamp][values]; strings are
//   [NumLengthBytes][Length][bytes]), 4 ClockOffset (stream id, collection time f64, offset f64),
//   5 Boundary (a fixed 16-byte UUID a reader can resynchronise on), 6 StreamFooter (XML: first
//   and last time stamps, sample count, measured rate, the clock offsets).
// Every chunk leaves with one write and a flush; a boundary chunk, and an fsync, follow every
// `boundary_every_s` of time stamps; footers are written on close(). A killed recording is a
// file of whole chunks up to the last one flushed (footers are optional in XDF), at most one
// chunk cut short at its end.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "sabci/common/result.hpp"

namespace sabci::session {

enum class XdfFormat : std::uint8_t { kFloat32, kDouble64, kInt32, kString };

struct XdfStreamInfo {
  std::string name, type;  // e.g. "sabci-eeg", "EEG"; "sabci-markers", "Markers"
  int channel_count = 1;
  double nominal_srate = 0;  // 0: irregular (markers)
  XdfFormat format = XdfFormat::kFloat32;
  std::vector<std::string> channel_labels;  // empty or channel_count of them
  std::string unit;                         // of every channel, e.g. "microvolts"
  std::string source_id;
};

struct XdfSettings {
  double boundary_every_s = 10.0;     // a boundary chunk (and an fsync) this often
  double clock_offset_every_s = 5.0;  // a ClockOffset chunk per stream this often (LabRecorder's)
};

// A stream footer's facts (what close() writes, and what `recover` writes for a killed run).
struct XdfFooter {
  std::uint32_t stream = 0;
  double first = 0, last = 0;
  std::int64_t samples = 0;
  std::vector<std::pair<double, double>> offsets;  // (collection time, offset)
};
std::string footerXml(const XdfFooter& f);
// Finishes an XDF that a killed recording left: the bytes after `keep_bytes` (a chunk cut short)
// are cut, a StreamFooter chunk per entry is appended, and the file is synced.
Status finishXdf(const std::filesystem::path& file, std::uint64_t keep_bytes, std::span<const XdfFooter> footers);

class XdfWriter {
 public:
  static constexpr int kMaxStreams = 64, kMaxChannels = 4096;
  static constexpr std::size_t kMaxString = 64 * 1024;  // one marker or decision text

  static Result<std::unique_ptr<XdfWriter>> create(const std::filesystem::path& file, XdfSettings s = {});
  ~XdfWriter();
  XdfWriter(const XdfWriter&) = delete;
  XdfWriter& operator=(const XdfWriter&) = delete;

  // A new stream: its header is written at once. Returns its id.
  Result<std::uint32_t> addStream(const XdfStreamInfo& info);
  // `samples` samples of a numeric stream, sample-major (channel_count values each), with the
  // first sample's time stamp; the others follow at 1 / nominal_srate (a regular stream), or
  // each has its own stamp in `stamps` (then stamps.size() == samples).
  Status writeNumeric(std::uint32_t stream, std::span<const double> values, double first_stamp,
                      std::span<const double> stamps = {});
  // One sample of a string stream (one value per channel; markers have one channel).
  Status writeStrings(std::uint32_t stream, std::span<const std::string> values, double stamp);
  // A clock-offset measurement of a stream: at `collection_time` on its clock, it was `offset`
  // seconds behind the recorder's (the recorder's time = stamp + offset). Streams recorded on
  // the session clock get offset 0 every clock_offset_every_s automatically.
  Status clockOffset(std::uint32_t stream, double collection_time, double offset);
  // Footers (first/last stamp, sample count, clock offsets), fsync, close. Idempotent.
  Status close();

  const std::filesystem::path& path() const { return path_; }

 private:
  struct Stream {
    XdfStreamInfo info;
    std::int64_t samples = 0;
    double first = 0, last = 0;
    double last_offset_at = -1e300;
    bool own_clock = false;  // clockOffset() was called: no automatic offsets
    std::vector<std::pair<double, double>> offsets;
  };
  XdfWriter() = default;
  Status chunk(std::uint16_t tag, const std::vector<std::uint8_t>& content);
  Status stamped(std::uint32_t id, double stamp);  // automatic clock offsets and boundaries
  Result<Stream*> stream(std::uint32_t id, bool numeric);
  std::filesystem::path path_;
  std::FILE* f_ = nullptr;
  XdfSettings settings_;
  std::vector<Stream> streams_;
  double last_boundary_ = -1e300;
  bool failed_ = false;
};

}  // namespace sabci::session
