#pragma once
// The servo bus port: Dynamixel Protocol 1.0 operations on a chain of servos. Implemented by
// DynamixelBus (any ByteTransport: a real serial port) and SimulatedServoBus (the same
// bytes, answered by simulated AX-18A servos); faked with gmock in tests.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "sabci/common/result.hpp"
#include "sabci/robot/protocol1.hpp"

namespace sabci::robot {

struct ServoReply {
  std::uint8_t error = 0;  // the status packet's error byte (protocol1::ErrorBit)
  protocol1::Bytes params;
};

struct BusCounters {
  std::uint64_t requests = 0;
  std::uint64_t replies = 0;
  std::uint64_t timeouts = 0;         // requests that got no valid reply in time (each attempt)
  std::uint64_t retries = 0;
  std::uint64_t checksum_errors = 0;  // rejected packets
  std::uint64_t discarded_bytes = 0;  // noise
  std::uint64_t servo_errors = 0;     // replies with a non-zero error byte
  std::uint64_t echoes = 0;           // our own request read back (half-duplex adapters that echo)
};

class ServoBus {
 public:
  virtual ~ServoBus() = default;
  virtual Result<ServoReply> ping(std::uint8_t id) = 0;
  virtual Result<ServoReply> read(std::uint8_t id, std::uint8_t address, std::uint8_t length) = 0;
  virtual Result<ServoReply> write(std::uint8_t id, std::uint8_t address, std::span<const std::uint8_t> data) = 0;
  virtual Result<ServoReply> regWrite(std::uint8_t id, std::uint8_t address, std::span<const std::uint8_t> data) = 0;
  virtual Status action() = 0;  // broadcast: no reply
  virtual Result<ServoReply> reset(std::uint8_t id) = 0;
  virtual Status syncWrite(std::uint8_t address, std::uint8_t length,
                           const std::vector<protocol1::SyncEntry>& entries) = 0;  // broadcast
  virtual BusCounters counters() const = 0;
  virtual std::string describe() const = 0;
};

}  // namespace sabci::robot
