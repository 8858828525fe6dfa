#include "sabci/eeg/xdf_file.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>

#include "common/parse_number.hpp"
#include "sabci/eeg/montage.hpp"
#include "sabci/lsl/limits.hpp"

namespace sabci::eeg {

namespace {

static_assert(std::endian::native == std::endian::little, "XDF is little-endian; sabci reads it natively");

enum Tag : std::uint16_t { kFileHeader = 1, kStreamHeader = 2, kSamples = 3, kClockOffset = 4, kBoundary = 5, kStreamFooter = 6 };
constexpr std::size_t kMaxStringValues = std::size_t{1} << 24;  // every string stream together

// A bounded little-endian reader over one chunk's content (or the whole file).
struct Cursor {
  const std::uint8_t* p;
  std::size_t n, at = 0;
  std::size_t left() const { return n - at; }
  template <class T>
  bool get(T& v) {
    if (left() < sizeof(T)) return false;
    std::memcpy(&v, p + at, sizeof(T));
    at += sizeof(T);
    return true;
  }
  // XDF's variable-length integer: [NumBytes 1|4|8][value]
  bool varLen(std::uint64_t& v) {
    std::uint8_t bytes = 0;
    if (!get(bytes)) return false;
    switch (bytes) {
      case 1: { std::uint8_t x; if (!get(x)) return false; v = x; return true; }
      case 4: { std::uint32_t x; if (!get(x)) return false; v = x; return true; }
      case 8: return get(v);
      default: return false;
    }
  }
};

std::size_t valueBytes(lsl::ChannelFormat f) {
  switch (f) {
    case lsl::ChannelFormat::kFloat32: return 4;
    case lsl::ChannelFormat::kDouble64: return 8;
    case lsl::ChannelFormat::kInt32: return 4;
    case lsl::ChannelFormat::kInt16: return 2;
    case lsl::ChannelFormat::kInt8: return 1;
    case lsl::ChannelFormat::kInt64: return 8;
    default: return 0;  // strings: variable
  }
}

template <class T>
float valueAt(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return static_cast<float>(v);
}

float numberAt(lsl::ChannelFormat f, const std::uint8_t* p) {
  switch (f) {
    case lsl::ChannelFormat::kFloat32: return valueAt<float>(p);
    case lsl::ChannelFormat::kDouble64: return valueAt<double>(p);
    case lsl::ChannelFormat::kInt32: return valueAt<std::int32_t>(p);
    case lsl::ChannelFormat::kInt16: return valueAt<std::int16_t>(p);
    case lsl::ChannelFormat::kInt8: return valueAt<std::int8_t>(p);
    case lsl::ChannelFormat::kInt64: return valueAt<std::int64_t>(p);
    default: return 0;
  }
}

// The least-squares line through a stream's (collection time, offset) pairs.
void fitOffsets(XdfStream& s) {
  const auto& o = s.clock_offsets;
  if (o.empty()) return;
  double mt = 0, mv = 0;
  for (const auto& [t, v] : o) mt += t, mv += v;
  mt /= static_cast<double>(o.size());
  mv /= static_cast<double>(o.size());
  double stt = 0, stv = 0;
  for (const auto& [t, v] : o) stt += (t - mt) * (t - mt), stv += (t - mt) * (v - mv);
  s.offset_slope = stt > 1e-9 ? stv / stt : 0.0;
  s.offset_intercept = mv - s.offset_slope * mt;
}

}  // namespace

double XdfStream::synced(double stamp) const { return stamp + offset_intercept + offset_slope * stamp; }

const XdfStream* XdfFile::find(std::uint32_t id) const {
  for (const auto& s : streams)
    if (s.id == id) return &s;
  return nullptr;
}

Result<XdfFile> parseXdf(std::span<const std::uint8_t> bytes, const std::string& name) {
  XdfFile x;
  x.file = name;
  x.size = bytes.size();
  Cursor file{bytes.data(), bytes.size()};
  std::size_t chunk_at = 0;
  auto bad = [&](const std::string& what) -> Error {
    return {ErrorCode::kBadInput,
            name + ": byte " + std::to_string(chunk_at) + ": chunk " + std::to_string(x.chunks + 1) + ": " + what};
  };
  if (bytes.size() > kMaxXdfBytes) return bad("larger than " + std::to_string(kMaxXdfBytes >> 30) + " GiB");
  if (bytes.size() < 4 || std::memcmp(bytes.data(), "XDF:", 4) != 0) return bad("not an XDF file (no \"XDF:\" magic)");
  file.at = 4;
  x.whole_bytes = 4;
  std::size_t string_values = 0;
  auto streamOf = [&](std::uint32_t id) -> XdfStream* {
    for (auto& s : x.streams)
      if (s.id == id) return &s;
    return nullptr;
  };
  while (file.left() > 0) {
    chunk_at = file.at;
    std::uint64_t length = 0;
    std::uint16_t tag = 0;
    if (!file.varLen(length)) {
      // a length byte of 1, 4 or 8 that the file ends in is a cut chunk; any other is not XDF
      if (bytes[chunk_at] == 1 || bytes[chunk_at] == 4 || bytes[chunk_at] == 8) {
        x.cut = true;
        break;
      }
      return bad("a chunk length of " + std::to_string(bytes[chunk_at]) + " bytes (1, 4 or 8)");
    }
    if (length < 2) return bad("a chunk shorter than its tag");
    if (length > file.left()) {
      x.cut = true;  // the recording stopped in the middle of this chunk
      break;
    }
    file.get(tag);
    Cursor c{bytes.data() + file.at, static_cast<std::size_t>(length - 2)};
    file.at += c.n;
    ++x.chunks;
    std::uint32_t id = 0;
    auto xml = [&](std::string& out) { out.assign(reinterpret_cast<const char*>(c.p + c.at), c.left()); };
    switch (tag) {
      case kFileHeader: {
        if (c.n > lsl::limits::kMaxHeaderBytes) return bad("a file header longer than 1 MiB");
        xml(x.file_header_xml);
        break;
      }
      case kStreamHeader: {
        if (!c.get(id)) return bad("a stream header without its stream id");
        if (streamOf(id)) return bad("a second header for stream " + std::to_string(id));
        if (static_cast<int>(x.streams.size()) >= kMaxXdfStreams)
          return bad("more than " + std::to_string(kMaxXdfStreams) + " streams");
        XdfStream s;
        s.id = id;
        xml(s.header_xml);
        auto info = lsl::parseXml(s.header_xml, lsl::HeaderSource::kFile);
        if (!info) return bad("stream " + std::to_string(id) + " header: " + info.error().message);
        s.info = std::move(*info);
        if (s.info.channel_count < 1) return bad("stream " + std::to_string(id) + " has no channels");
        x.streams.push_back(std::move(s));
        break;
      }
      case kSamples: {
        if (!c.get(id)) return bad("samples without a stream id");
        XdfStream* s = streamOf(id);
        if (!s) return bad("samples of stream " + std::to_string(id) + " before its header");
        std::uint64_t count = 0;
        if (!c.varLen(count)) return bad("stream " + std::to_string(id) + ": no sample count");
        const auto nc = static_cast<std::size_t>(s->info.channel_count);
        const std::size_t vb = valueBytes(s->info.format);
        // every sample is at least a stamp-size byte and its values (a string at least 2 bytes)
        const std::size_t least = 1 + nc * (vb ? vb : 2);
        if (count > c.left() / least)
          return bad("stream " + std::to_string(id) + ": " + std::to_string(count) + " samples do not fit the chunk");
        if (!vb && string_values + count * nc > kMaxStringValues)
          return bad("more than " + std::to_string(kMaxStringValues) + " string values");
        s->stamps.reserve(s->stamps.size() + count);
        const double step = s->info.nominal_srate > 0 ? 1.0 / s->info.nominal_srate : 0.0;
        for (std::uint64_t k = 0; k < count; ++k) {
          std::uint8_t stamp_bytes = 0;
          double stamp = s->stamps.empty() ? 0.0 : s->stamps.back() + step;
          if (!c.get(stamp_bytes)) return bad("stream " + std::to_string(id) + ": sample " + std::to_string(k) + " cut");
          if (stamp_bytes == 8) {
            if (!c.get(stamp)) return bad("stream " + std::to_string(id) + ": a time stamp cut");
            if (!std::isfinite(stamp) || std::abs(stamp) > 1e12)
              return bad("stream " + std::to_string(id) + ": time stamp " + std::to_string(stamp) + " is not a time");
          } else if (stamp_bytes != 0) {
            return bad("stream " + std::to_string(id) + ": a time stamp of " + std::to_string(stamp_bytes) + " bytes (0 or 8)");
          }
          if (vb) {
            if (c.left() < nc * vb) return bad("stream " + std::to_string(id) + ": sample " + std::to_string(k) + " cut");
            for (std::size_t ch = 0; ch < nc; ++ch) s->values.push_back(numberAt(s->info.format, c.p + c.at + ch * vb));
            c.at += nc * vb;
          } else {
            for (std::size_t ch = 0; ch < nc; ++ch) {
              std::uint64_t len = 0;
              if (!c.varLen(len) || len > c.left())
                return bad("stream " + std::to_string(id) + ": string " + std::to_string(k) + " cut");
              s->strings.emplace_back(reinterpret_cast<const char*>(c.p + c.at), static_cast<std::size_t>(len));
              c.at += static_cast<std::size_t>(len);
            }
            string_values += nc;
          }
          s->stamps.push_back(stamp);
        }
        break;
      }
      case kClockOffset: {
        double t = 0, v = 0;
        if (!c.get(id) || !c.get(t) || !c.get(v)) return bad("a clock offset cut short");
        XdfStream* s = streamOf(id);
        if (!s) return bad("a clock offset of stream " + std::to_string(id) + " before its header");
        if (!std::isfinite(t) || !std::isfinite(v) || std::abs(t) > 1e12 || std::abs(v) > 1e12)
          return bad("stream " + std::to_string(id) + ": a clock offset that is not a time");
        // bounded by the file: 20 bytes each
        s->clock_offsets.emplace_back(t, v);
        break;
      }
      case kBoundary: ++x.boundaries; break;
      case kStreamFooter: {
        if (!c.get(id)) return bad("a stream footer without its stream id");
        XdfStream* s = streamOf(id);
        if (!s) return bad("a footer of stream " + std::to_string(id) + " before its header");
        if (c.left() > lsl::limits::kMaxHeaderBytes) return bad("a stream footer longer than 1 MiB");
        xml(s->footer_xml);
        break;
      }
      default: break;  // a chunk type this reader does not know: skipped, as the specification asks
    }
    x.whole_bytes = file.at;
  }
  if (x.file_header_xml.empty() && x.chunks > 0) {
    chunk_at = 4;
    return bad("the first chunk is not a FileHeader");
  }
  for (auto& s : x.streams) fitOffsets(s);
  return x;
}

Result<XdfFile> readXdf(const std::filesystem::path& file) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(file, ec);
  if (ec) return makeError(ErrorCode::kIo, file.string() + ": " + ec.message());
  if (size > kMaxXdfBytes) return makeError(ErrorCode::kBadInput, file.string() + ": larger than 16 GiB");
  std::vector<std::uint8_t> bytes(size);
  std::ifstream in(file, std::ios::binary);
  if (!in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size)))
    return makeError(ErrorCode::kIo, file.string() + ": cannot be read");
  return parseXdf(bytes, file.string());
}

bool isXdf(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return std::tolower(ch); });
  return ext == ".xdf";
}

std::pair<std::filesystem::path, std::string> splitXdfReference(const std::string& ref) {
  const auto hash = ref.rfind('#');
  if (hash != std::string::npos && isXdf(ref.substr(0, hash))) return {ref.substr(0, hash), ref.substr(hash + 1)};
  return {ref, ""};
}

Result<Recording> recordingFromXdf(const XdfFile& x, const std::string& want) {
  auto lower = [](std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char ch) { return std::tolower(ch); });
    return s;
  };
  const XdfStream* eeg = nullptr;
  auto pick = [&](auto&& accept) {
    for (const auto& s : x.streams)
      if (!eeg && s.numeric() && accept(s)) eeg = &s;
  };
  if (!want.empty()) {
    pick([&](const XdfStream& s) { return s.info.name == want; });
    pick([&](const XdfStream& s) { return lower(s.info.type) == lower(want); });
    if (!eeg) return makeError(ErrorCode::kBadInput, x.file.string() + ": no numeric stream named or of type '" + want + "'");
  } else {
    pick([&](const XdfStream& s) { return lower(s.info.type) == "eeg"; });
    if (!eeg)
      for (const auto& s : x.streams)
        if (s.numeric() && s.info.nominal_srate > 0 && (!eeg || s.info.channel_count > eeg->info.channel_count)) eeg = &s;
    if (!eeg) return makeError(ErrorCode::kBadInput, x.file.string() + ": no regular numeric stream to play back as EEG");
  }
  const std::string what = x.file.string() + ": stream '" + eeg->info.name + "'";
  if (eeg->info.nominal_srate <= 0)
    return makeError(ErrorCode::kBadInput, what + " is irregular (nominal_srate 0): it cannot be played back as EEG");
  if (eeg->samples() == 0) return makeError(ErrorCode::kBadInput, what + " has no samples");

  Recording r;
  r.file = x.file;
  r.format = "XDF";
  r.info.name = x.file.filename().string();
  r.info.type = eeg->info.type.empty() ? "EEG" : eeg->info.type;
  r.info.sampling_rate_hz = eeg->info.nominal_srate;
  const auto nc = static_cast<std::size_t>(eeg->info.channel_count);
  std::vector<float> scale(nc, 1.0f);
  for (std::size_t c = 0; c < nc; ++c) {
    const bool labelled = eeg->info.channel_labels.size() == nc && !eeg->info.channel_labels[c].empty();
    r.raw_labels.push_back(labelled ? eeg->info.channel_labels[c] : "Ch" + std::to_string(c + 1));
    r.info.labels.push_back(montage::normalise(r.raw_labels.back()));
    const std::string unit = c < eeg->info.channel_units.size() ? lower(eeg->info.channel_units[c]) : "";
    if (unit == "v" || unit == "volt" || unit == "volts") scale[c] = 1e6f;
    if (unit == "mv" || unit == "millivolt" || unit == "millivolts") scale[c] = 1e3f;
  }
  r.samples = eeg->samples();
  r.data = eeg->values;
  for (std::size_t i = 0; i < r.data.size(); ++i) r.data[i] *= scale[i % nc];

  // Events: each marker sample at the EEG sample nearest its (synchronised) stamp.
  std::vector<double> t(eeg->stamps.size());
  for (std::size_t i = 0; i < t.size(); ++i) t[i] = eeg->synced(eeg->stamps[i]);
  const double fs = r.info.sampling_rate_hz, half = 0.5 / fs;
  // the EEG samples in time order (stamps may jitter out of order): a binary search finds the nearest
  std::vector<std::size_t> order(t.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return t[a] < t[b]; });
  // Events come from the marker streams (LSL's type "Markers": sabci's markers and decisions,
  // LabRecorder's stimulus streams); a file with no stream of that type gives its string streams.
  // sabci's robot and vision logs are string streams too, but not events.
  const bool typed = std::any_of(x.streams.begin(), x.streams.end(),
                                 [&](const XdfStream& s) { return !s.numeric() && lower(s.info.type) == "markers"; });
  for (const auto& s : x.streams) {
    if (s.numeric() || (typed && lower(s.info.type) != "markers")) continue;
    const auto sc = static_cast<std::size_t>(s.info.channel_count);
    for (std::size_t k = 0; k < s.stamps.size(); ++k) {
      const double at = s.synced(s.stamps[k]);
      if (at < t[order.front()] - half || at > t[order.back()] + half) continue;  // outside the EEG
      auto it = std::lower_bound(order.begin(), order.end(), at, [&](std::size_t j, double v) { return t[j] < v; });
      if (it == order.end() || (it != order.begin() && at - t[*(it - 1)] <= t[*it] - at)) --it;
      const std::size_t i = *it;
      EegEvent e;
      e.sample = static_cast<std::int64_t>(i);
      e.onset_s = static_cast<double>(i) / fs;
      e.label = s.strings[k * sc];
      r.events.push_back(std::move(e));
    }
  }
  std::stable_sort(r.events.begin(), r.events.end(), [](const EegEvent& a, const EegEvent& b) { return a.sample < b.sample; });
  return r;
}

}  // namespace sabci::eeg
