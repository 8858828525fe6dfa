#pragma once
// The simulated servo bus selected by `robot: sim` in a rig: a DynamixelBus whose bytes go
// straight to simulated AX-18A servos, so the simulator exercises the same codec, parser,
// timeouts and retries as the real bus.
#include <deque>
#include <memory>

#include "sabci/robot/dynamixel_bus.hpp"
#include "sabci/robot/simulated_servos.hpp"

namespace sabci::robot {

// In-process wire: what is written is answered at once by the simulated servos; silence is
// an empty read, so a missing reply costs no wall-clock time. With `echo`, it behaves as a
// half-duplex adapter without echo cancellation: every byte sent comes back before the reply.
class ChainTransport final : public ByteTransport {
 public:
  explicit ChainTransport(std::shared_ptr<SimulatedServoChain> chain, bool echo = false)
      : chain_(std::move(chain)), echo_(echo) {}
  Status write(std::span<const std::uint8_t> bytes) override;
  Result<std::size_t> read(std::span<std::uint8_t> buffer, std::chrono::microseconds timeout) override;
  void discardInput() override { inbox_.clear(); }
  std::string describe() const override { return echo_ ? "simulated servos (echoing adapter)" : "simulated servos"; }
  bool answersAtOnce() const override { return true; }

 private:
  std::shared_ptr<SimulatedServoChain> chain_;
  bool echo_;
  std::deque<std::uint8_t> inbox_;
};

class SimulatedServoBus final : public ServoBus {
 public:
  SimulatedServoBus(time::Clock& clock, const std::vector<std::uint8_t>& ids, int initial_ticks = 512,
                    BusTiming timing = {std::chrono::microseconds(2000), 2});

  SimulatedServoChain& servos() { return *chain_; }

  Result<ServoReply> ping(std::uint8_t id) override { return bus_->ping(id); }
  Result<ServoReply> read(std::uint8_t id, std::uint8_t a, std::uint8_t n) override { return bus_->read(id, a, n); }
  Result<ServoReply> write(std::uint8_t id, std::uint8_t a, std::span<const std::uint8_t> d) override {
    return bus_->write(id, a, d);
  }
  Result<ServoReply> regWrite(std::uint8_t id, std::uint8_t a, std::span<const std::uint8_t> d) override {
    return bus_->regWrite(id, a, d);
  }
  Status action() override { return bus_->action(); }
  Result<ServoReply> reset(std::uint8_t id) override { return bus_->reset(id); }
  Status syncWrite(std::uint8_t a, std::uint8_t n, const std::vector<protocol1::SyncEntry>& e) override {
    return bus_->syncWrite(a, n, e);
  }
  BusCounters counters() const override { return bus_->counters(); }
  std::string describe() const override { return "simulated AX-18A bus"; }

 private:
  std::shared_ptr<SimulatedServoChain> chain_;
  std::unique_ptr<DynamixelBus> bus_;
};

}  // namespace sabci::robot
