#include "sabci/lsl/sample_codec.hpp"

#include "sabci/lsl/limits.hpp"

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

namespace sabci::lsl {

static_assert(std::endian::native == std::endian::little, "sabci's LSL codec assumes a little-endian host (1234)");

const char* formatName(ChannelFormat f) {
  switch (f) {
    case ChannelFormat::kFloat32:
      return "float32";
    case ChannelFormat::kDouble64:
      return "double64";
    case ChannelFormat::kString:
      return "string";
    case ChannelFormat::kInt32:
      return "int32";
    case ChannelFormat::kInt16:
      return "int16";
    case ChannelFormat::kInt8:
      return "int8";
    case ChannelFormat::kInt64:
      return "int64";
  }
  return "undefined";
}

Result<ChannelFormat> parseFormat(const std::string& name) {
  for (int k = 1; k <= 7; ++k)
    if (name == formatName(static_cast<ChannelFormat>(k))) return static_cast<ChannelFormat>(k);
  return makeError(ErrorCode::kProtocol, "unknown LSL channel format '" + name + "'");
}

std::size_t formatBytes(ChannelFormat f) {
  switch (f) {
    case ChannelFormat::kFloat32:
      return 4;
    case ChannelFormat::kDouble64:
      return 8;
    case ChannelFormat::kString:
      return 0;
    case ChannelFormat::kInt32:
      return 4;
    case ChannelFormat::kInt16:
      return 2;
    case ChannelFormat::kInt8:
      return 1;
    case ChannelFormat::kInt64:
      return 8;
  }
  return 0;
}

namespace {

template <class T>
void put(std::vector<std::uint8_t>& out, T v, bool reverse) {
  std::uint8_t b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (reverse)
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  out.insert(out.end(), b, b + sizeof(T));
}

template <class T>
T get(const std::uint8_t* p, bool reverse) {
  std::uint8_t b[sizeof(T)];
  std::memcpy(b, p, sizeof(T));
  if (reverse)
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  T v;
  std::memcpy(&v, b, sizeof(T));
  return v;
}

}  // namespace

void encodeSample(ChannelFormat f, std::size_t channels, const Sample& s, std::vector<std::uint8_t>& out,
                  bool reverse) {
  if (s.timestamp == kDeducedTimestamp) {
    out.push_back(kTagDeduced);
  } else {
    out.push_back(kTagTransmitted);
    put(out, s.timestamp, reverse);
  }
  for (std::size_t k = 0; k < channels; ++k) {
    if (f == ChannelFormat::kString) {
      const std::string& str = k < s.strings.size() ? s.strings[k] : std::string();
      if (str.size() <= 0xFF) {
        out.push_back(1);
        out.push_back(static_cast<std::uint8_t>(str.size()));
      } else {
        out.push_back(4);
        put(out, static_cast<std::uint32_t>(str.size()), reverse);
      }
      out.insert(out.end(), str.begin(), str.end());
      continue;
    }
    const double v = k < s.values.size() ? s.values[k] : 0.0;
    switch (f) {
      case ChannelFormat::kFloat32:
        put(out, static_cast<float>(v), reverse);
        break;
      case ChannelFormat::kDouble64:
        put(out, v, reverse);
        break;
      case ChannelFormat::kInt32:
        put(out, static_cast<std::int32_t>(std::llround(v)), reverse);
        break;
      case ChannelFormat::kInt16:
        put(out, static_cast<std::int16_t>(std::llround(v)), reverse);
        break;
      case ChannelFormat::kInt8:
        out.push_back(static_cast<std::uint8_t>(static_cast<std::int8_t>(std::llround(v))));
        break;
      case ChannelFormat::kInt64:
        put(out, static_cast<std::int64_t>(std::llround(v)), reverse);
        break;
      case ChannelFormat::kString:
        break;
    }
  }
}

Result<std::size_t> decodeSample(ChannelFormat f, std::size_t channels, std::span<const std::uint8_t> in, Sample& out,
                                 bool reverse) {
  std::size_t at = 0;
  auto have = [&](std::size_t n) { return at + n <= in.size(); };
  if (!have(1)) return std::size_t{0};
  const std::uint8_t tag = in[at++];
  if (tag == kTagDeduced) {
    out.timestamp = kDeducedTimestamp;
  } else if (tag == kTagTransmitted) {
    if (!have(8)) return std::size_t{0};
    out.timestamp = get<double>(&in[at], reverse);
    at += 8;
  } else {
    return makeError(ErrorCode::kProtocol, "LSL sample: bad tag " + std::to_string(tag));
  }
  out.values.clear();
  out.strings.clear();
  for (std::size_t k = 0; k < channels; ++k) {
    if (f == ChannelFormat::kString) {
      if (!have(1)) return std::size_t{0};
      const std::uint8_t lenbytes = in[at++];
      std::uint64_t len = 0;
      if (lenbytes != 1 && lenbytes != 2 && lenbytes != 4 && lenbytes != 8)
        return makeError(ErrorCode::kProtocol, "LSL sample: bad string length size " + std::to_string(lenbytes));
      if (!have(lenbytes)) return std::size_t{0};
      switch (lenbytes) {
        case 1:
          len = in[at];
          break;
        case 2:
          len = get<std::uint16_t>(&in[at], reverse);
          break;
        case 4:
          len = get<std::uint32_t>(&in[at], reverse);
          break;
        default:
          len = get<std::uint64_t>(&in[at], reverse);
          break;
      }
      at += lenbytes;
      if (len > limits::kMaxStringBytes)
        return makeError(ErrorCode::kProtocol, "LSL sample: string of " + std::to_string(len) + " bytes");
      if (!have(len)) return std::size_t{0};
      out.strings.emplace_back(reinterpret_cast<const char*>(&in[at]), static_cast<std::size_t>(len));
      at += len;
      continue;
    }
    const std::size_t w = formatBytes(f);
    if (!have(w)) return std::size_t{0};
    const std::uint8_t* p = &in[at];
    at += w;
    switch (f) {
      case ChannelFormat::kFloat32:
        out.values.push_back(get<float>(p, reverse));
        break;
      case ChannelFormat::kDouble64:
        out.values.push_back(get<double>(p, reverse));
        break;
      case ChannelFormat::kInt32:
        out.values.push_back(get<std::int32_t>(p, reverse));
        break;
      case ChannelFormat::kInt16:
        out.values.push_back(get<std::int16_t>(p, reverse));
        break;
      case ChannelFormat::kInt8:
        out.values.push_back(static_cast<std::int8_t>(*p));
        break;
      case ChannelFormat::kInt64:
        out.values.push_back(static_cast<double>(get<std::int64_t>(p, reverse)));
        break;
      case ChannelFormat::kString:
        break;
    }
  }
  return at;
}

Sample testPattern(ChannelFormat f, std::size_t channels, int offset) {
  Sample s;
  s.timestamp = 123456.789;
  if (f == ChannelFormat::kString) {
    for (std::size_t k = 0; k < channels; ++k)
      s.strings.push_back(std::to_string((static_cast<long long>(k) + 10) * (k % 2 == 0 ? 1 : -1)));
    return s;
  }
  long long base = 0, max = 0;
  switch (f) {
    case ChannelFormat::kFloat32:
      base = 0;
      break;
    case ChannelFormat::kDouble64:
      base = 16777217;
      break;
    case ChannelFormat::kInt32:
      base = 65537, max = std::numeric_limits<std::int32_t>::max();
      break;
    case ChannelFormat::kInt16:
      base = 257, max = std::numeric_limits<std::int16_t>::max();
      break;
    case ChannelFormat::kInt8:
      base = 1, max = std::numeric_limits<std::int8_t>::max();
      break;
    case ChannelFormat::kInt64:
      base = 2147483649LL;
      break;
    case ChannelFormat::kString:
      break;
  }
  for (std::size_t k = 0; k < channels; ++k) {
    long long v = static_cast<long long>(k) + offset + base;
    if (max > 0) v %= max;  // liblsl: integral formats wrap at their maximum
    s.values.push_back(static_cast<double>(k % 2 == 0 ? v : -v));
  }
  return s;
}

}  // namespace sabci::lsl
