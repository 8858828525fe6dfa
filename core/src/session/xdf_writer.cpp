#include "sabci/session/xdf_writer.hpp"

#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <sstream>

#include <algorithm>

namespace sabci::session {

namespace {

static_assert(std::endian::native == std::endian::little, "XDF is little-endian; sabci writes it natively");

enum Tag : std::uint16_t { kFileHeader = 1, kStreamHeader = 2, kSamples = 3, kClockOffset = 4, kBoundary = 5, kStreamFooter = 6 };
constexpr std::uint8_t kBoundaryUuid[16] = {0x43, 0xA5, 0x46, 0xDC, 0xCB, 0xF5, 0x41, 0x0F,
                                            0xB3, 0x0E, 0xD5, 0x46, 0x73, 0x83, 0xCB, 0xE4};

template <class T>
void put(std::vector<std::uint8_t>& b, T v) {
  const std::size_t at = b.size();
  b.resize(at + sizeof(T));
  std::memcpy(b.data() + at, &v, sizeof(T));
}
// A stream's id and an XML text: a stream header's or footer's content.
std::vector<std::uint8_t> idAndText(std::uint32_t id, const std::string& text) {
  std::vector<std::uint8_t> c(4 + text.size());
  std::memcpy(c.data(), &id, 4);
  std::memcpy(c.data() + 4, text.data(), text.size());
  return c;
}
// XDF's variable-length integer: [NumBytes 1|4|8][value]
void putVarLen(std::vector<std::uint8_t>& b, std::uint64_t n) {
  if (n <= 0xFF) {
    b.push_back(1);
    b.push_back(static_cast<std::uint8_t>(n));
  } else if (n <= 0xFFFFFFFFull) {
    b.push_back(4);
    put(b, static_cast<std::uint32_t>(n));
  } else {
    b.push_back(8);
    put(b, n);
  }
}
std::string escaped(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += static_cast<unsigned char>(c) < 0x20 && c != '\t' ? ' ' : c;
    }
  }
  return out;
}
const char* formatName(XdfFormat f) {
  switch (f) {
    case XdfFormat::kFloat32: return "float32";
    case XdfFormat::kDouble64: return "double64";
    case XdfFormat::kInt32: return "int32";
    case XdfFormat::kString: return "string";
  }
  return "float32";
}
std::string number(double v) {
  std::ostringstream o;
  o.precision(17);
  o << v;
  return o.str();
}

// [NumLengthBytes][Length][Tag][content]: one chunk's bytes
std::vector<std::uint8_t> chunkBytes(std::uint16_t tag, const std::vector<std::uint8_t>& content) {
  std::vector<std::uint8_t> b;
  b.reserve(content.size() + 11);
  putVarLen(b, content.size() + 2);  // the length counts the tag
  put(b, tag);
  b.insert(b.end(), content.begin(), content.end());
  return b;
}

}  // namespace

std::string footerXml(const XdfFooter& f) {
  const double span = f.last - f.first;
  std::ostringstream x;
  x << "<?xml version=\"1.0\"?><info><first_timestamp>" << number(f.first) << "</first_timestamp><last_timestamp>"
    << number(f.last) << "</last_timestamp><sample_count>" << f.samples << "</sample_count><measured_srate>"
    << number(f.samples > 1 && span > 0 ? static_cast<double>(f.samples - 1) / span : 0.0) << "</measured_srate><clock_offsets>";
  for (const auto& [t, v] : f.offsets) x << "<offset><time>" << number(t) << "</time><value>" << number(v) << "</value></offset>";
  x << "</clock_offsets></info>";
  return x.str();
}

Status finishXdf(const std::filesystem::path& file, std::uint64_t keep_bytes, std::span<const XdfFooter> footers) {
  std::error_code ec;
  std::filesystem::resize_file(file, keep_bytes, ec);
  if (ec) return makeError(ErrorCode::kIo, "cannot cut " + file.string() + ": " + ec.message());
  std::FILE* f = std::fopen(file.c_str(), "ab");
  if (!f) return makeError(ErrorCode::kIo, "cannot open " + file.string() + ": " + std::strerror(errno));
  bool ok = true;
  for (const auto& footer : footers) {
    const auto b = chunkBytes(kStreamFooter, idAndText(footer.stream, footerXml(footer)));
    ok = ok && std::fwrite(b.data(), 1, b.size(), f) == b.size();
  }
  ok = ok && std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
  std::fclose(f);
  if (!ok) return makeError(ErrorCode::kIo, "cannot write the footers of " + file.string() + ": " + std::strerror(errno));
  return {};
}

Result<std::unique_ptr<XdfWriter>> XdfWriter::create(const std::filesystem::path& file, XdfSettings s) {
  std::unique_ptr<XdfWriter> w(new XdfWriter());
  w->path_ = file;
  w->settings_ = s;
  w->f_ = std::fopen(file.c_str(), "wb");
  if (!w->f_) return makeError(ErrorCode::kIo, "cannot create " + file.string() + ": " + std::strerror(errno));
  if (std::fwrite("XDF:", 1, 4, w->f_) != 4) return makeError(ErrorCode::kIo, "cannot write " + file.string());
  const std::string xml = "<?xml version=\"1.0\"?><info><version>1.0</version></info>";
  if (Status st = w->chunk(kFileHeader, std::vector<std::uint8_t>(xml.begin(), xml.end())); !st) return st.error();
  return w;
}

XdfWriter::~XdfWriter() { (void)close(); }

Status XdfWriter::chunk(std::uint16_t tag, const std::vector<std::uint8_t>& content) {
  if (!f_ || failed_) return makeError(ErrorCode::kIo, path_.string() + ": closed or failed before");
  const std::vector<std::uint8_t> b = chunkBytes(tag, content);
  if (std::fwrite(b.data(), 1, b.size(), f_) != b.size() || std::fflush(f_) != 0) {
    failed_ = true;
    return makeError(ErrorCode::kIo, "cannot write " + path_.string() + ": " + std::strerror(errno));
  }
  return {};
}

Result<std::uint32_t> XdfWriter::addStream(const XdfStreamInfo& in) {
  if (static_cast<int>(streams_.size()) >= kMaxStreams)
    return makeError(ErrorCode::kBadInput, "at most " + std::to_string(kMaxStreams) + " streams");
  if (in.channel_count < 1 || in.channel_count > kMaxChannels)
    return makeError(ErrorCode::kBadInput, "stream " + in.name + ": channel count must be 1.." + std::to_string(kMaxChannels));
  if (!(in.nominal_srate >= 0 && in.nominal_srate <= 1e6))
    return makeError(ErrorCode::kBadInput, "stream " + in.name + ": nominal rate must be 0..1e6 Hz");
  if (!in.channel_labels.empty() && static_cast<int>(in.channel_labels.size()) != in.channel_count)
    return makeError(ErrorCode::kBadInput, "stream " + in.name + ": one label per channel");
  const auto id = static_cast<std::uint32_t>(streams_.size() + 1);
  std::ostringstream x;
  x << "<?xml version=\"1.0\"?><info><name>" << escaped(in.name) << "</name><type>" << escaped(in.type)
    << "</type><channel_count>" << in.channel_count << "</channel_count><nominal_srate>" << number(in.nominal_srate)
    << "</nominal_srate><channel_format>" << formatName(in.format) << "</channel_format><source_id>"
    << escaped(in.source_id) << "</source_id><created_at>0</created_at><desc>";
  if (!in.channel_labels.empty()) {
    x << "<channels>";
    for (const auto& l : in.channel_labels)
      x << "<channel><label>" << escaped(l) << "</label><unit>" << escaped(in.unit) << "</unit><type>"
        << escaped(in.type) << "</type></channel>";
    x << "</channels>";
  }
  x << "<acquisition><manufacturer>sabci</manufacturer></acquisition></desc></info>";
  if (Status st = chunk(kStreamHeader, idAndText(id, x.str())); !st) return st.error();
  Stream s;
  s.info = in;
  streams_.push_back(std::move(s));
  return id;
}

Result<XdfWriter::Stream*> XdfWriter::stream(std::uint32_t id, bool numeric) {
  if (id < 1 || id > streams_.size()) return makeError(ErrorCode::kBadInput, "no XDF stream " + std::to_string(id));
  Stream& s = streams_[id - 1];
  if (numeric == (s.info.format == XdfFormat::kString))
    return makeError(ErrorCode::kBadInput, "stream " + s.info.name + (numeric ? " holds strings" : " holds numbers"));
  return &s;
}

Status XdfWriter::stamped(std::uint32_t id, double stamp) {
  Stream& s = streams_[id - 1];
  if (!s.own_clock && stamp - s.last_offset_at >= settings_.clock_offset_every_s) {
    // recorded on the session clock: its offset to the recorder's is 0
    if (Status st = clockOffset(id, stamp, 0.0); !st) return st;
    s.own_clock = false;
  }
  if (stamp - last_boundary_ >= settings_.boundary_every_s) {
    last_boundary_ = stamp;
    if (Status st = chunk(kBoundary, std::vector<std::uint8_t>(std::begin(kBoundaryUuid), std::end(kBoundaryUuid))); !st)
      return st;
    ::fsync(::fileno(f_));
  }
  return {};
}

Status XdfWriter::writeNumeric(std::uint32_t id, std::span<const double> values, double first_stamp,
                               std::span<const double> stamps) {
  auto sp = stream(id, true);
  if (!sp) return sp.error();
  Stream& s = **sp;
  const auto nc = static_cast<std::size_t>(s.info.channel_count);
  if (values.size() % nc != 0) return makeError(ErrorCode::kBadInput, "stream " + s.info.name + ": a partial sample");
  const std::size_t n = values.size() / nc;
  if (n == 0) return {};
  if (!stamps.empty() && stamps.size() != n) return makeError(ErrorCode::kBadInput, "one time stamp per sample");
  if (stamps.empty() && s.info.nominal_srate <= 0)
    return makeError(ErrorCode::kBadInput, "stream " + s.info.name + " is irregular: every sample needs its stamp");
  if (Status st = stamped(id, stamps.empty() ? first_stamp : stamps[0]); !st) return st;
  std::vector<std::uint8_t> c;
  const std::size_t bytes = s.info.format == XdfFormat::kDouble64 ? 8 : 4;
  c.reserve(16 + n * (1 + nc * bytes) + (stamps.empty() ? 8 : n * 8));
  put(c, id);
  putVarLen(c, n);
  for (std::size_t i = 0; i < n; ++i) {
    // a regular stream stamps its first sample only: readers add 1/srate for the rest
    if (!stamps.empty() || i == 0) {
      c.push_back(8);
      put(c, stamps.empty() ? first_stamp : stamps[i]);
    } else {
      c.push_back(0);
    }
    for (std::size_t k = 0; k < nc; ++k) {
      const double v = values[i * nc + k];
      switch (s.info.format) {
        case XdfFormat::kFloat32: put(c, static_cast<float>(v)); break;
        case XdfFormat::kDouble64: put(c, v); break;
        case XdfFormat::kInt32:
          put(c, static_cast<std::int32_t>(std::isfinite(v) ? std::clamp(std::round(v), -2147483648.0, 2147483647.0) : 0));
          break;
        case XdfFormat::kString: break;
      }
    }
  }
  if (Status st = chunk(kSamples, c); !st) return st;
  const double first = stamps.empty() ? first_stamp : stamps.front();
  const double last = stamps.empty() ? first_stamp + static_cast<double>(n - 1) / s.info.nominal_srate : stamps.back();
  if (s.samples == 0) s.first = first;
  s.last = last;
  s.samples += static_cast<std::int64_t>(n);
  return {};
}

Status XdfWriter::writeStrings(std::uint32_t id, std::span<const std::string> values, double stamp) {
  auto sp = stream(id, false);
  if (!sp) return sp.error();
  Stream& s = **sp;
  if (values.size() != static_cast<std::size_t>(s.info.channel_count))
    return makeError(ErrorCode::kBadInput, "stream " + s.info.name + ": one string per channel");
  if (Status st = stamped(id, stamp); !st) return st;
  std::vector<std::uint8_t> c;
  put(c, id);
  putVarLen(c, 1);
  c.push_back(8);
  put(c, stamp);
  for (const auto& v : values) {
    const std::size_t len = std::min(v.size(), kMaxString);
    putVarLen(c, len);
    c.insert(c.end(), v.begin(), v.begin() + static_cast<std::ptrdiff_t>(len));
  }
  if (Status st = chunk(kSamples, c); !st) return st;
  if (s.samples == 0) s.first = stamp;
  s.last = stamp;
  ++s.samples;
  return {};
}

Status XdfWriter::clockOffset(std::uint32_t id, double collection_time, double offset) {
  if (id < 1 || id > streams_.size()) return makeError(ErrorCode::kBadInput, "no XDF stream " + std::to_string(id));
  if (!std::isfinite(collection_time) || !std::isfinite(offset)) return makeError(ErrorCode::kBadInput, "clock offset not finite");
  Stream& s = streams_[id - 1];
  s.own_clock = true;
  s.last_offset_at = collection_time;
  s.offsets.emplace_back(collection_time, offset);
  std::vector<std::uint8_t> c;
  put(c, id);
  put(c, collection_time);
  put(c, offset);
  return chunk(kClockOffset, c);
}

Status XdfWriter::close() {
  if (!f_) return {};
  Status result;
  for (std::size_t i = 0; i < streams_.size() && result; ++i) {
    const Stream& s = streams_[i];
    const XdfFooter footer{static_cast<std::uint32_t>(i + 1), s.first, s.last, s.samples, s.offsets};
    result = chunk(kStreamFooter, idAndText(footer.stream, footerXml(footer)));
  }
  if (result && (std::fflush(f_) != 0 || ::fsync(::fileno(f_)) != 0))
    result = makeError(ErrorCode::kIo, "cannot sync " + path_.string() + ": " + std::strerror(errno));
  std::fclose(f_);
  f_ = nullptr;
  return result;
}

}  // namespace sabci::session
