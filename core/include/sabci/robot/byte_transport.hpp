#pragma once
// Where a servo bus's bytes go: a serial port (SerialPort) or, for the simulator, straight
// into simulated servos (SimulatedServoBus).
#include <chrono>
#include <cstdint>
#include <span>

#include "sabci/common/result.hpp"

namespace sabci::robot {

class ByteTransport {
 public:
  virtual ~ByteTransport() = default;
  virtual Status write(std::span<const std::uint8_t> bytes) = 0;
  // Whatever is available, waiting up to `timeout` for the first byte; 0 bytes on timeout.
  virtual Result<std::size_t> read(std::span<std::uint8_t> buffer, std::chrono::microseconds timeout) = 0;
  virtual void discardInput() = 0;
  virtual std::string describe() const = 0;
  // Whether a read answers at once or never (an in-process loopback): no reply there is no reply,
  // without waiting out the timeout.
  virtual bool answersAtOnce() const { return false; }
};

}  // namespace sabci::robot
