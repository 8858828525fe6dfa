#pragma once
// An XDF 1.0 file read whole (github.com/sccn/xdf, "Specifications"): the format LabRecorder
// writes and sabci records beside the BIDS files. Every byte is treated as hostile: a chunk's
// length must fit the bytes left, counts must fit their chunk, a stream is at most
// lsl::limits::kMaxChannels channels, and a file stops at the first chunk that is not whole
// (a killed recording: everything before it is kept, `cut` says so). Samples whose time stamp
// is omitted get the previous stamp + 1 / nominal rate, as the specification says.
//
// To play an XDF back as an eeg::Recording (what `train`, `r2`, `decode`, `p300` and a rig's
// `eeg: file:X.xdf` read), one numeric stream is the EEG and the marker streams (type
// Markers; without one, every string stream) give events.
// Time stamps are first put on the recorder's clock with each stream's clock offsets (a line
// fitted to them by least squares, as pyxdf and MNE do; none: offset 0), and each event is then
// placed at the EEG sample nearest its stamp, so a gap or jitter in the EEG stream does not
// shift later events against the signal.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "sabci/common/result.hpp"
#include "sabci/eeg/recording.hpp"
#include "sabci/lsl/stream_info.hpp"

namespace sabci::eeg {

struct XdfStream {
  std::uint32_t id = 0;
  lsl::StreamInfo info;              // name, type, channel_count, format, nominal_srate, labels, units
  std::string header_xml, footer_xml;
  std::vector<double> stamps;        // one per sample, on the stream's own clock
  std::vector<float> values;         // numeric streams: sample-major
  std::vector<std::string> strings;  // string streams: sample-major
  std::vector<std::pair<double, double>> clock_offsets;  // (collection time, offset) as recorded
  std::int64_t samples() const { return static_cast<std::int64_t>(stamps.size()); }
  bool numeric() const { return info.format != lsl::ChannelFormat::kString; }
  // stamp + offset(stamp): the recorder's clock
  double synced(double stamp) const;
  double offset_intercept = 0, offset_slope = 0;  // the line fitted to clock_offsets
};

struct XdfFile {
  std::filesystem::path file;
  std::string file_header_xml;
  std::vector<XdfStream> streams;
  std::int64_t chunks = 0, boundaries = 0;
  std::uint64_t size = 0;         // bytes in the file
  std::uint64_t whole_bytes = 0;  // where the last whole chunk ends
  bool cut = false;               // the file ends inside a chunk (a killed recording)
  const XdfStream* find(std::uint32_t id) const;
};

constexpr std::uint64_t kMaxXdfBytes = std::uint64_t{16} << 30;  // 16 GiB: longer than a day of 64-ch EEG
constexpr int kMaxXdfStreams = 256;

// kBadInput "FILE: byte N: chunk K: what" for anything that is not XDF; a cut-off last chunk is
// not an error (see `cut`).
Result<XdfFile> parseXdf(std::span<const std::uint8_t> bytes, const std::string& name);
Result<XdfFile> readXdf(const std::filesystem::path& file);

// The recording in an XDF: the numeric stream named `stream` or, failing a name, the first of
// that type ("" = the first of type EEG, else the regular numeric stream with most channels),
// with the samples of the marker streams (type Markers; none: every string stream) as events (the
// first channel's text is the label).
// Values in µV: a channel unit of volts or millivolts is scaled.
Result<Recording> recordingFromXdf(const XdfFile& x, const std::string& stream = "");
// "FILE.xdf" or "FILE.xdf#STREAM": the file part and the stream part of a recording reference.
std::pair<std::filesystem::path, std::string> splitXdfReference(const std::string& ref);
// Whether the file name ends in .xdf (any case).
bool isXdf(const std::filesystem::path& file);

}  // namespace sabci::eeg
