#pragma once
// The Protocol 1.0 master: sends instruction packets over a ByteTransport and waits for the
// matching status packet with a per-request timeout and a bounded number of retries.
// Thread-safe: one transaction at a time. A broadcast from another thread (the emergency stop's
// hold) does not wait out a read in flight that gets no reply: after BusTiming::urgent_quiet the
// read is given up (kAborted) and the broadcast goes.
//
// Adapters that echo what they send (a half-duplex line without echo cancellation) return each
// instruction packet before the reply. A packet byte-identical to the request is taken as the
// echo and skipped; whether the adapter echoes is learnt from the first exchanges (an identical
// packet followed by a reply: it echoes; a reply first: it does not), so that a real status
// that happens to equal the request (PING answered with the input-voltage error bit) is not
// lost on an adapter that does not echo.
#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>

#include "sabci/robot/byte_transport.hpp"
#include "sabci/robot/servo_bus.hpp"

namespace sabci::robot {

struct BusTiming {
  std::chrono::microseconds reply_timeout{20000};  // per attempt
  int retries = 2;                                 // extra attempts after a timeout or corrupt reply
  // A broadcast (the emergency stop's hold, a move) waiting for the bus ends a read in flight
  // once this long has passed without a reply: a live servo has answered by then (its return
  // delay, 0.5 ms by default, and a status packet at 1 Mbps), a dead one never will, and the
  // hold must not wait out its retries (3 x 20 ms). The read then fails ("given up").
  std::chrono::microseconds urgent_quiet{1000};
};

class DynamixelBus final : public ServoBus {
 public:
  explicit DynamixelBus(std::unique_ptr<ByteTransport> transport, BusTiming timing = {});

  Result<ServoReply> ping(std::uint8_t id) override;
  Result<ServoReply> read(std::uint8_t id, std::uint8_t address, std::uint8_t length) override;
  Result<ServoReply> write(std::uint8_t id, std::uint8_t address, std::span<const std::uint8_t> data) override;
  Result<ServoReply> regWrite(std::uint8_t id, std::uint8_t address, std::span<const std::uint8_t> data) override;
  Status action() override;
  Result<ServoReply> reset(std::uint8_t id) override;
  Status syncWrite(std::uint8_t address, std::uint8_t length,
                   const std::vector<protocol1::SyncEntry>& entries) override;
  BusCounters counters() const override;
  std::string describe() const override { return transport_->describe(); }

 private:
  Result<ServoReply> transact(std::uint8_t id, const protocol1::Bytes& packet, std::size_t expected_params);
  Status broadcast(const protocol1::Bytes& packet);

  std::unique_ptr<ByteTransport> transport_;
  BusTiming timing_;
  mutable std::mutex mutex_;
  std::atomic<int> urgent_{0};  // broadcasts waiting for mutex_
  protocol1::PacketParser parser_;
  BusCounters counters_;
  enum class Echo { kUnknown, kYes, kNo } echo_ = Echo::kUnknown;
};

}  // namespace sabci::robot
