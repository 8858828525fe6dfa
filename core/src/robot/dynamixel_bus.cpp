#include "sabci/robot/dynamixel_bus.hpp"

#include <array>

namespace sabci::robot {

namespace p1 = protocol1;
using Clock = std::chrono::steady_clock;

DynamixelBus::DynamixelBus(std::unique_ptr<ByteTransport> transport, BusTiming timing)
    : transport_(std::move(transport)), timing_(timing) {}

Result<ServoReply> DynamixelBus::transact(std::uint8_t id, const p1::Bytes& packet, std::size_t expected_params) {
  std::lock_guard lock(mutex_);
  ++counters_.requests;
  std::string last_problem = "no reply";
  // a transport that waits: the reply window is read in slices, so that an urgent broadcast
  // (urgent_) can end a read that gets no reply (BusTiming::urgent_quiet)
  const bool sliced = !transport_->answersAtOnce();
  constexpr std::chrono::microseconds kSlice{200};
  for (int attempt = 0; attempt <= timing_.retries; ++attempt) {
    if (attempt > 0) ++counters_.retries;
    transport_->discardInput();
    parser_.clear();
    if (Status s = transport_->write(packet); !s) return s.error();
    const auto written = Clock::now();
    const auto deadline = written + timing_.reply_timeout;
    const auto checksum_before = parser_.checksumErrors();
    bool got = false, candidate = false;  // candidate: a packet equal to the request (echo or reply)
    ServoReply reply;
    while (!got) {
      const auto now = Clock::now();
      if (now >= deadline) break;
      std::array<std::uint8_t, 256> buf;
      auto wait = std::chrono::duration_cast<std::chrono::microseconds>(deadline - now);
      if (sliced) wait = std::min(wait, kSlice);
      auto n = transport_->read(buf, wait);
      if (!n) return n.error();
      if (*n == 0) {
        if (!sliced) break;  // a loopback transport answers at once or never
        if ((!candidate || echo_ == Echo::kYes) && urgent_.load() > 0 && Clock::now() - written >= timing_.urgent_quiet) {
          ++counters_.timeouts;
          return makeError(ErrorCode::kAborted, "servo " + std::to_string(id) +
                                                    ": no reply, given up for an urgent write (the emergency stop)");
        }
        continue;
      }
      parser_.feed(std::span(buf.data(), *n));
      while (auto pkt = parser_.next()) {
        if (pkt->id != id) continue;  // another servo's late reply
        const bool same = packet.size() >= 6 && pkt->code == packet[4] &&
                          pkt->params == p1::Bytes(packet.begin() + 5, packet.end() - 1);
        if (same && !candidate && echo_ != Echo::kNo) {  // our own packet back
          ++counters_.echoes;
          candidate = true;
          reply.error = pkt->code;
          reply.params = std::move(pkt->params);
          continue;
        }
        if (echo_ == Echo::kUnknown) echo_ = candidate ? Echo::kYes : Echo::kNo;
        reply.error = pkt->code;
        reply.params = std::move(pkt->params);
        got = true;
        break;
      }
    }
    if (!got && candidate && echo_ == Echo::kUnknown) {
      got = true;  // nothing after it: not an echo (yet unknown whether the adapter echoes)
      --counters_.echoes;
    }
    counters_.checksum_errors += parser_.checksumErrors() - checksum_before;
    counters_.discarded_bytes = parser_.discardedBytes();
    if (got && reply.params.size() == expected_params) {
      ++counters_.replies;
      if (reply.error != 0) ++counters_.servo_errors;
      return reply;
    }
    if (got) {
      last_problem = "reply with " + std::to_string(reply.params.size()) + " parameters, expected " +
                     std::to_string(expected_params);
    } else {
      ++counters_.timeouts;
      last_problem = parser_.checksumErrors() > checksum_before ? "corrupt reply (bad checksum)" : "no reply";
    }
  }
  const ErrorCode code = last_problem == "no reply" ? ErrorCode::kTimeout : ErrorCode::kProtocol;
  return makeError(code, "servo " + std::to_string(id) + ": " + last_problem + " after " +
                             std::to_string(timing_.retries + 1) + " attempts of " +
                             std::to_string(timing_.reply_timeout.count() / 1000) + " ms");
}

Status DynamixelBus::broadcast(const p1::Bytes& packet) {
  ++urgent_;  // a read in flight that gets no reply gives way (transact)
  std::lock_guard lock(mutex_);
  --urgent_;
  ++counters_.requests;
  return transport_->write(packet);
}

Result<ServoReply> DynamixelBus::ping(std::uint8_t id) { return transact(id, p1::ping(id), 0); }
Result<ServoReply> DynamixelBus::read(std::uint8_t id, std::uint8_t address, std::uint8_t length) {
  return transact(id, p1::read(id, address, length), length);
}
Result<ServoReply> DynamixelBus::write(std::uint8_t id, std::uint8_t address, std::span<const std::uint8_t> data) {
  return transact(id, p1::write(id, address, data), 0);
}
Result<ServoReply> DynamixelBus::regWrite(std::uint8_t id, std::uint8_t address, std::span<const std::uint8_t> data) {
  return transact(id, p1::regWrite(id, address, data), 0);
}
Status DynamixelBus::action() { return broadcast(p1::action()); }
Result<ServoReply> DynamixelBus::reset(std::uint8_t id) { return transact(id, p1::reset(id), 0); }
Status DynamixelBus::syncWrite(std::uint8_t address, std::uint8_t length, const std::vector<p1::SyncEntry>& entries) {
  const auto packet = p1::syncWrite(address, length, entries);
  if (!packet) return makeError(ErrorCode::kBadInput, "SYNC_WRITE: entry data length does not match");
  return broadcast(*packet);
}

BusCounters DynamixelBus::counters() const {
  std::lock_guard lock(mutex_);
  return counters_;
}

}  // namespace sabci::robot
