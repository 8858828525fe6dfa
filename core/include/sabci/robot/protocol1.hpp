#pragma once
// Dynamixel Protocol 1.0 (ROBOTIS e-manual, "Protocol 1.0"): instruction and status packets.
//   instruction: FF FF ID LENGTH INSTRUCTION PARAM... CHECKSUM
//   status:      FF FF ID LENGTH ERROR PARAM... CHECKSUM
// LENGTH = number of parameters + 2; CHECKSUM = ~(ID + LENGTH + INSTRUCTION/ERROR + PARAMS) & 0xFF.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace sabci::robot::protocol1 {

using Bytes = std::vector<std::uint8_t>;

constexpr std::uint8_t kBroadcastId = 0xFE;
constexpr std::uint8_t kMaxId = 0xFD;

enum Instruction : std::uint8_t {
  kPing = 0x01,
  kRead = 0x02,
  kWrite = 0x03,
  kRegWrite = 0x04,
  kAction = 0x05,
  kReset = 0x06,
  kSyncWrite = 0x83,
};

// Error byte of a status packet.
enum ErrorBit : std::uint8_t {
  kInputVoltageError = 0x01,
  kAngleLimitError = 0x02,
  kOverheatingError = 0x04,
  kRangeError = 0x08,
  kChecksumError = 0x10,
  kOverloadError = 0x20,
  kInstructionError = 0x40,
};
// "input voltage, overload" (empty for 0).
std::string describeErrors(std::uint8_t error);
// Errors after which the servo has shut its torque off (alarm shutdown, address 18 default).
constexpr std::uint8_t kShutdownErrors = kOverheatingError | kOverloadError;

std::uint8_t checksum(std::span<const std::uint8_t> from_id_to_last_param);

// Builders of instruction packets.
Bytes packet(std::uint8_t id, std::uint8_t instruction_or_error, std::span<const std::uint8_t> params);
Bytes ping(std::uint8_t id);
Bytes read(std::uint8_t id, std::uint8_t address, std::uint8_t length);
Bytes write(std::uint8_t id, std::uint8_t address, std::span<const std::uint8_t> data);
Bytes regWrite(std::uint8_t id, std::uint8_t address, std::span<const std::uint8_t> data);
Bytes action(std::uint8_t id = kBroadcastId);
Bytes reset(std::uint8_t id);
struct SyncEntry {
  std::uint8_t id;
  Bytes data;  // exactly `length` bytes
};
// SYNC_WRITE to the broadcast ID: start address, data length per servo, then ID + data for each.
// Returns nullopt if an entry's data is not `length` bytes long or the packet would not fit.
std::optional<Bytes> syncWrite(std::uint8_t address, std::uint8_t length, const std::vector<SyncEntry>& entries);
// A status packet (what a servo sends back; used by the simulated servos).
Bytes status(std::uint8_t id, std::uint8_t error, std::span<const std::uint8_t> params = {});

// Little-endian 16-bit words, as in the control table.
inline void putWord(Bytes& b, int value) {
  b.push_back(static_cast<std::uint8_t>(value & 0xFF));
  b.push_back(static_cast<std::uint8_t>((value >> 8) & 0xFF));
}
inline int word(std::span<const std::uint8_t> b, std::size_t at = 0) { return b[at] | (b[at + 1] << 8); }

struct Packet {
  std::uint8_t id = 0;
  std::uint8_t code = 0;  // instruction (instruction packet) or error byte (status packet)
  Bytes params;
};

// Streaming parser for either kind of packet: survives noise, partial packets and corrupt
// bytes. Bytes that cannot start a packet are skipped and counted; a framed packet with a bad
// checksum is counted and the search resumes one byte after its header.
class PacketParser {
 public:
  void feed(std::span<const std::uint8_t> bytes);
  std::optional<Packet> next();
  void clear() { buf_.clear(); }

  std::uint64_t packets() const { return packets_; }
  std::uint64_t checksumErrors() const { return checksum_errors_; }
  std::uint64_t discardedBytes() const { return discarded_; }

 private:
  Bytes buf_;
  std::uint64_t packets_ = 0, checksum_errors_ = 0, discarded_ = 0;
};

}  // namespace sabci::robot::protocol1
