#include "sabci/robot/protocol1.hpp"

namespace sabci::robot::protocol1 {

std::string describeErrors(std::uint8_t error) {
  static const std::pair<std::uint8_t, const char*> kNames[] = {
      {kInputVoltageError, "input voltage"}, {kAngleLimitError, "angle limit"}, {kOverheatingError, "overheating"},
      {kRangeError, "range"},                {kChecksumError, "checksum"},      {kOverloadError, "overload"},
      {kInstructionError, "instruction"}};
  std::string s;
  for (const auto& [bit, name] : kNames)
    if (error & bit) s += (s.empty() ? "" : ", ") + std::string(name);
  if (error & 0x80) s += (s.empty() ? "" : ", ") + std::string("unknown error bit 7");
  return s;
}

std::uint8_t checksum(std::span<const std::uint8_t> bytes) {
  unsigned sum = 0;
  for (std::uint8_t b : bytes) sum += b;
  return static_cast<std::uint8_t>(~sum & 0xFF);
}

Bytes packet(std::uint8_t id, std::uint8_t code, std::span<const std::uint8_t> params) {
  Bytes p;
  p.reserve(params.size() + 6);
  p.push_back(0xFF);
  p.push_back(0xFF);
  p.push_back(id);
  p.push_back(static_cast<std::uint8_t>(params.size() + 2));
  p.push_back(code);
  p.insert(p.end(), params.begin(), params.end());
  p.push_back(checksum(std::span(p).subspan(2)));
  return p;
}

Bytes ping(std::uint8_t id) { return packet(id, kPing, {}); }

Bytes read(std::uint8_t id, std::uint8_t address, std::uint8_t length) {
  const std::uint8_t params[] = {address, length};
  return packet(id, kRead, params);
}

namespace {
Bytes addressed(std::uint8_t id, std::uint8_t instruction, std::uint8_t address, std::span<const std::uint8_t> data) {
  Bytes params{address};
  params.insert(params.end(), data.begin(), data.end());
  return packet(id, instruction, params);
}
}  // namespace

Bytes write(std::uint8_t id, std::uint8_t address, std::span<const std::uint8_t> data) {
  return addressed(id, kWrite, address, data);
}
Bytes regWrite(std::uint8_t id, std::uint8_t address, std::span<const std::uint8_t> data) {
  return addressed(id, kRegWrite, address, data);
}
Bytes action(std::uint8_t id) { return packet(id, kAction, {}); }
Bytes reset(std::uint8_t id) { return packet(id, kReset, {}); }

std::optional<Bytes> syncWrite(std::uint8_t address, std::uint8_t length, const std::vector<SyncEntry>& entries) {
  Bytes params{address, length};
  for (const auto& e : entries) {
    if (e.data.size() != length || e.id > kMaxId) return std::nullopt;
    params.push_back(e.id);
    params.insert(params.end(), e.data.begin(), e.data.end());
  }
  if (params.size() + 2 > 0xFF) return std::nullopt;
  return packet(kBroadcastId, kSyncWrite, params);
}

Bytes status(std::uint8_t id, std::uint8_t error, std::span<const std::uint8_t> params) {
  return packet(id, error, params);
}

void PacketParser::feed(std::span<const std::uint8_t> bytes) { buf_.insert(buf_.end(), bytes.begin(), bytes.end()); }

std::optional<Packet> PacketParser::next() {
  std::size_t start = 0;
  auto drop = [&](std::size_t n) {
    buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(n));
    start = 0;
  };
  for (;;) {
    // Find FF FF followed by a byte that is not FF (an ID); FF FF FF shifts by one.
    while (start + 1 < buf_.size() && !(buf_[start] == 0xFF && buf_[start + 1] == 0xFF)) ++start;
    if (start > 0) {
      discarded_ += start;
      drop(start);
    }
    if (buf_.size() < 4) return std::nullopt;
    if (buf_[2] == 0xFF) {
      ++discarded_;
      drop(1);
      continue;
    }
    const std::size_t length = buf_[3];
    if (length < 2) {  // no room for the instruction/error byte and checksum: not a packet
      discarded_ += 2;
      drop(2);
      continue;
    }
    const std::size_t total = length + 4;
    if (buf_.size() < total) return std::nullopt;  // partial: wait for more bytes
    const std::uint8_t expected = checksum(std::span(buf_).subspan(2, length + 1));
    if (buf_[total - 1] != expected) {
      ++checksum_errors_;
      discarded_ += 1;
      drop(1);  // resynchronise inside the rejected bytes
      continue;
    }
    Packet p;
    p.id = buf_[2];
    p.code = buf_[4];
    p.params.assign(buf_.begin() + 5, buf_.begin() + static_cast<std::ptrdiff_t>(total - 1));
    drop(total);
    ++packets_;
    return p;
  }
}

}  // namespace sabci::robot::protocol1
