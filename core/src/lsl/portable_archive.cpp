#include "sabci/lsl/portable_archive.hpp"

#include "sabci/lsl/limits.hpp"

#include <cmath>
#include <cstring>

namespace sabci::lsl::archive {

namespace {

// portable_oarchive::save(integral): the fewest little-endian bytes that hold the value (for
// negative numbers, those whose sign extension gives it back), their count as a signed byte.
template <class T>
void saveInteger(std::vector<std::uint8_t>& out, T t) {
  if (t == 0) {
    out.push_back(0);
    return;
  }
  signed char size = 0;
  if (sizeof(T) == 1) {
    size = 1;
  } else {
    T temp = t;
    do {
      temp = static_cast<T>(temp >> 8);
      ++size;
    } while (temp != 0 && temp != static_cast<T>(-1));
  }
  out.push_back(static_cast<std::uint8_t>(t > 0 ? size : -size));
  std::uint8_t b[sizeof(T)];
  std::memcpy(b, &t, sizeof(T));
  out.insert(out.end(), b, b + size);
}

}  // namespace

void header(std::vector<std::uint8_t>& out) {
  out.push_back(127);                 // 'e' | 'o' | 's'
  saveInteger<std::uint8_t>(out, 9);  // FIXED_VERSION (archive_version_type, 8 bits)
}

void integer(std::vector<std::uint8_t>& out, std::int64_t value, bool is_unsigned_64, std::uint64_t unsigned_value) {
  if (is_unsigned_64)
    saveInteger<std::uint64_t>(out, unsigned_value);
  else
    saveInteger<std::int64_t>(out, value);
}

void string(std::vector<std::uint8_t>& out, const std::string& s) {
  saveInteger<std::uint64_t>(out, s.size());  // std::size_t
  out.insert(out.end(), s.begin(), s.end());
}

void sample(std::vector<std::uint8_t>& out, ChannelFormat f, std::size_t channels, const Sample& s, bool first) {
  if (first) out.insert(out.end(), {0, 0});  // save<uint16_t>(0): Boost's class information, raw
  if (s.timestamp == kDeducedTimestamp) {
    saveInteger<std::uint8_t>(out, kTagDeduced);
  } else {
    saveInteger<std::uint8_t>(out, kTagTransmitted);
    std::uint64_t bits;
    std::memcpy(&bits, &s.timestamp, 8);
    saveInteger<std::uint64_t>(out, bits);
  }
  for (std::size_t k = 0; k < channels; ++k) {
    const double v = k < s.values.size() ? s.values[k] : 0.0;
    switch (f) {
      case ChannelFormat::kFloat32: {
        const float x = static_cast<float>(v);
        std::uint32_t bits;
        std::memcpy(&bits, &x, 4);
        saveInteger<std::uint32_t>(out, bits);
        break;
      }
      case ChannelFormat::kDouble64: {
        std::uint64_t bits;
        std::memcpy(&bits, &v, 8);
        saveInteger<std::uint64_t>(out, bits);
        break;
      }
      case ChannelFormat::kString:
        string(out, k < s.strings.size() ? s.strings[k] : std::string());
        break;
      case ChannelFormat::kInt32:
        saveInteger<std::int32_t>(out, static_cast<std::int32_t>(std::llround(v)));
        break;
      case ChannelFormat::kInt16:
        saveInteger<std::int16_t>(out, static_cast<std::int16_t>(std::llround(v)));
        break;
      case ChannelFormat::kInt8:
        saveInteger<std::int8_t>(out, static_cast<std::int8_t>(std::llround(v)));
        break;
      case ChannelFormat::kInt64:
        saveInteger<std::int64_t>(out, static_cast<std::int64_t>(std::llround(v)));
        break;
    }
  }
}

bool Reader::header() {
  if (at_ + 1 > in_.size() || in_[at_] != 127) return false;
  ++at_;
  std::uint64_t v;
  bool neg;
  return integer(v, neg) && v == 9 && !neg;
}

bool Reader::integer(std::uint64_t& bits, bool& negative) {
  if (at_ >= in_.size()) return false;
  const auto size = static_cast<signed char>(in_[at_++]);
  negative = size < 0;
  const int n = negative ? -size : size;
  if (n > 8 || at_ + static_cast<std::size_t>(n) > in_.size()) return false;
  bits = negative ? ~0ull : 0ull;
  for (int i = 0; i < n; ++i) {
    bits &= ~(0xFFull << (8 * i));
    bits |= static_cast<std::uint64_t>(in_[at_ + static_cast<std::size_t>(i)]) << (8 * i);
  }
  at_ += static_cast<std::size_t>(n);
  return true;
}

bool Reader::string(std::string& s) {
  std::uint64_t len;
  bool neg;
  // len is the peer's word: compared with what is left (at_ + len could wrap past 2^64)
  if (!integer(len, neg) || neg || len > in_.size() - at_ || len > limits::kMaxStringBytes) return false;
  s.assign(reinterpret_cast<const char*>(in_.data() + at_), static_cast<std::size_t>(len));
  at_ += len;
  return true;
}

bool Reader::sample(ChannelFormat f, std::size_t channels, Sample& s, bool first) {
  if (first) {
    if (at_ + 2 > in_.size()) return false;
    at_ += 2;
  }
  std::uint64_t v;
  bool neg;
  if (!integer(v, neg)) return false;
  if (v == kTagDeduced) {
    s.timestamp = kDeducedTimestamp;
  } else if (v == kTagTransmitted) {
    if (!integer(v, neg)) return false;
    std::memcpy(&s.timestamp, &v, 8);
  } else {
    return false;
  }
  s.values.clear();
  s.strings.clear();
  for (std::size_t k = 0; k < channels; ++k) {
    if (f == ChannelFormat::kString) {
      std::string str;
      if (!string(str)) return false;
      s.strings.push_back(str);
      continue;
    }
    if (!integer(v, neg)) return false;
    if (f == ChannelFormat::kFloat32) {
      const auto b = static_cast<std::uint32_t>(v);
      float x;
      std::memcpy(&x, &b, 4);
      s.values.push_back(x);
    } else if (f == ChannelFormat::kDouble64) {
      double x;
      std::memcpy(&x, &v, 8);
      s.values.push_back(x);
    } else {
      s.values.push_back(static_cast<double>(static_cast<std::int64_t>(v)));
    }
  }
  return true;
}

}  // namespace sabci::lsl::archive
