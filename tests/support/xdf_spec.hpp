#pragma once
// XDF files built chunk by chunk from the specification (github.com/sccn/xdf/wiki/Specifications),
// independently of sabci's writer, so that the reader is checked against the format and not
// against our own way of writing it: any chunk order, any length-field width, stamps given or
// omitted, any value type, clock offsets of a stream on another clock.
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace sabci::test {

class XdfSpec {
 public:
  XdfSpec() { bytes_ = {'X', 'D', 'F', ':'}; }

  // Tag 1: FileHeader.
  XdfSpec& fileHeader(const std::string& xml = "<?xml version=\"1.0\"?><info><version>1.0</version></info>") {
    return chunk(1, text(xml));
  }
  // Tag 2: StreamHeader, as LabRecorder writes liblsl's <info> (uid and all).
  XdfSpec& streamHeader(std::uint32_t id, const std::string& name, const std::string& type, int channels, double srate,
                        const std::string& format, const std::vector<std::string>& labels = {}, const std::string& unit = "") {
    std::string x = "<?xml version=\"1.0\"?>\n<info>\n\t<name>" + name + "</name>\n\t<type>" + type +
                    "</type>\n\t<channel_count>" + std::to_string(channels) + "</channel_count>\n\t<nominal_srate>" +
                    num(srate) + "</nominal_srate>\n\t<channel_format>" + format +
                    "</channel_format>\n\t<source_id>spec-" + std::to_string(id) +
                    "</source_id>\n\t<version>1.1000000000000001</version>\n\t<created_at>1234.5</created_at>\n\t<uid>"
                    "0c3d8a2e-0000-4000-8000-00000000000" + std::to_string(id % 10) +
                    "</uid>\n\t<session_id>default</session_id>\n\t<hostname>spec</hostname>\n\t<desc>";
    if (!labels.empty()) {
      x += "<channels>";
      for (const auto& l : labels) x += "<channel><label>" + l + "</label><unit>" + unit + "</unit><type>" + type + "</type></channel>";
      x += "</channels>";
    }
    x += "</desc>\n</info>\n";
    auto c = u32(id);
    auto t = text(x);
    c.insert(c.end(), t.begin(), t.end());
    return chunk(2, c);
  }
  // Tag 3: Samples of a numeric stream (T = the stream's value type), each with its stamp or
  // (stamp < 0 in `stamps`, or `stamps` empty after the first) without one.
  template <class T>
  XdfSpec& samples(std::uint32_t id, const std::vector<std::vector<T>>& rows, const std::vector<double>& stamps) {
    auto c = u32(id);
    varLen(c, rows.size(), 4);
    for (std::size_t i = 0; i < rows.size(); ++i) {
      if (i < stamps.size() && !(stamps[i] < 0)) {  // NaN is given (a bad file)
        c.push_back(8);
        put(c, stamps[i]);
      } else {
        c.push_back(0);
      }
      for (const T& v : rows[i]) put(c, v);
    }
    return chunk(3, c);
  }
  // Tag 3: one-channel string samples, each stamped.
  XdfSpec& strings(std::uint32_t id, const std::vector<std::string>& values, const std::vector<double>& stamps) {
    auto c = u32(id);
    varLen(c, values.size(), 1);
    for (std::size_t i = 0; i < values.size(); ++i) {
      c.push_back(8);
      put(c, stamps[i]);
      varLen(c, values[i].size(), values[i].size() > 200 ? 4 : 1);
      c.insert(c.end(), values[i].begin(), values[i].end());
    }
    return chunk(3, c);
  }
  // Tag 4: ClockOffset.
  XdfSpec& clockOffset(std::uint32_t id, double collection_time, double offset) {
    auto c = u32(id);
    put(c, collection_time);
    put(c, offset);
    return chunk(4, c);
  }
  // Tag 5: Boundary (the UUID of the specification).
  XdfSpec& boundary() {
    const std::uint8_t uuid[16] = {0x43, 0xA5, 0x46, 0xDC, 0xCB, 0xF5, 0x41, 0x0F, 0xB3, 0x0E, 0xD5, 0x46, 0x73, 0x83, 0xCB, 0xE4};
    return chunk(5, std::vector<std::uint8_t>(uuid, uuid + 16));
  }
  // Tag 6: StreamFooter.
  XdfSpec& streamFooter(std::uint32_t id, double first, double last, std::int64_t count) {
    auto c = u32(id);
    auto t = text("<?xml version=\"1.0\"?><info><first_timestamp>" + num(first) + "</first_timestamp><last_timestamp>" +
                  num(last) + "</last_timestamp><sample_count>" + std::to_string(count) + "</sample_count></info>");
    c.insert(c.end(), t.begin(), t.end());
    return chunk(6, c);
  }
  // Raw bytes (for broken files).
  XdfSpec& raw(const std::vector<std::uint8_t>& b) {
    bytes_.insert(bytes_.end(), b.begin(), b.end());
    return *this;
  }

  const std::vector<std::uint8_t>& bytes() const { return bytes_; }
  void save(const std::filesystem::path& file) const {
    std::ofstream o(file, std::ios::binary);
    o.write(reinterpret_cast<const char*>(bytes_.data()), static_cast<std::streamsize>(bytes_.size()));
  }

 private:
  template <class T>
  static void put(std::vector<std::uint8_t>& b, T v) {
    std::uint8_t raw[sizeof(T)];
    std::memcpy(raw, &v, sizeof(T));  // the test machines are little-endian, as XDF is
    b.insert(b.end(), raw, raw + sizeof(T));
  }
  static std::vector<std::uint8_t> u32(std::uint32_t v) {
    std::vector<std::uint8_t> b;
    put(b, v);
    return b;
  }
  static std::vector<std::uint8_t> text(const std::string& s) { return {s.begin(), s.end()}; }
  static std::string num(double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
  }
  // [NumBytes][value], with the width chosen by the caller where it fits (writers differ)
  static void varLen(std::vector<std::uint8_t>& b, std::uint64_t n, int width) {
    if (width == 1 && n > 0xFF) width = 4;
    if (width == 4 && n > 0xFFFFFFFFull) width = 8;
    b.push_back(static_cast<std::uint8_t>(width));
    if (width == 1) b.push_back(static_cast<std::uint8_t>(n));
    if (width == 4) put(b, static_cast<std::uint32_t>(n));
    if (width == 8) put(b, n);
  }
  XdfSpec& chunk(std::uint16_t tag, const std::vector<std::uint8_t>& content) {
    // chunk lengths of 4 bytes, as LabRecorder writes them for anything past 255 bytes; 8 for tags > 4
    // to exercise every width
    varLen(bytes_, content.size() + 2, tag >= 5 ? 8 : content.size() + 2 <= 0xFF ? 1 : 4);
    put(bytes_, tag);
    bytes_.insert(bytes_.end(), content.begin(), content.end());
    return *this;
  }
  std::vector<std::uint8_t> bytes_;
};

}  // namespace sabci::test
