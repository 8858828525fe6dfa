#pragma once
// The emergency stop as a latch where the bytes leave (docs/architecture.md, "Errors and safety"):
// a ServoBus in front of the real one. Once engaged, every instruction that could make a servo
// move is refused here, whatever thread sends it, until release(): goal position, moving
// speed, torque limit, compliance, EEPROM (angle limits could turn a servo into a wheel),
// REG_WRITE, ACTION (it would fire a registered goal), RESET and SYNC_WRITE. What still passes:
// PING, READ, and a WRITE of torque enable = 0 (a servo that cannot be held is switched off).
//
// engage() sets the latch and sends the hold under the same lock every write takes: a write
// already on the wire finishes before the hold, and none can follow it.
#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>

#include "sabci/robot/servo_bus.hpp"

namespace sabci::robot {

class StopLatch final : public ServoBus {
 public:
  explicit StopLatch(ServoBus& inner) : inner_(inner) {}

  // Thread-safe. Sets the latch, then runs `hold` with the bus behind the latch (the only way a
  // goal can pass while engaged). Engaging an engaged latch sends the hold again.
  void engage(const std::function<void(ServoBus&)>& hold);
  // Async-signal-safe: sets the latch only (no bytes sent); the hold follows from normal code.
  void request() noexcept { engaged_.store(true); }
  void release();
  bool engaged() const noexcept { return engaged_.load(); }
  std::uint64_t refused() const noexcept { return refused_.load(); }  // instructions stopped here

  // Whether an instruction may pass an engaged latch (the rules above).
  static bool passesWhileEngaged(std::uint8_t address, std::span<const std::uint8_t> data);

  Result<ServoReply> ping(std::uint8_t id) override { return inner_.ping(id); }
  Result<ServoReply> read(std::uint8_t id, std::uint8_t address, std::uint8_t length) override {
    return inner_.read(id, address, length);
  }
  Result<ServoReply> write(std::uint8_t id, std::uint8_t address, std::span<const std::uint8_t> data) override;
  Result<ServoReply> regWrite(std::uint8_t id, std::uint8_t address, std::span<const std::uint8_t> data) override;
  Status action() override;
  Result<ServoReply> reset(std::uint8_t id) override;
  Status syncWrite(std::uint8_t address, std::uint8_t length,
                   const std::vector<protocol1::SyncEntry>& entries) override;
  BusCounters counters() const override { return inner_.counters(); }
  std::string describe() const override { return inner_.describe(); }

 private:
  Error refusal();
  ServoBus& inner_;
  std::mutex mutex_;  // every write-type instruction and the hold
  std::atomic<bool> engaged_{false};
  std::atomic<std::uint64_t> refused_{0};
};

}  // namespace sabci::robot
