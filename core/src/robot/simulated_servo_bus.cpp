#include "sabci/robot/simulated_servo_bus.hpp"

#include <algorithm>
#include <cstring>
#include <deque>

namespace sabci::robot {

Status ChainTransport::write(std::span<const std::uint8_t> bytes) {
  if (echo_) inbox_.insert(inbox_.end(), bytes.begin(), bytes.end());  // the line hears itself first
  const auto reply = chain_->receive(bytes);
  inbox_.insert(inbox_.end(), reply.begin(), reply.end());
  return {};
}

Result<std::size_t> ChainTransport::read(std::span<std::uint8_t> buffer, std::chrono::microseconds) {
  const std::size_t n = std::min(buffer.size(), inbox_.size());
  std::copy_n(inbox_.begin(), n, buffer.begin());
  inbox_.erase(inbox_.begin(), inbox_.begin() + static_cast<std::ptrdiff_t>(n));
  return n;
}

SimulatedServoBus::SimulatedServoBus(time::Clock& clock, const std::vector<std::uint8_t>& ids, int initial_ticks,
                                     BusTiming timing)
    : chain_(std::make_shared<SimulatedServoChain>(clock, ids, initial_ticks)),
      bus_(std::make_unique<DynamixelBus>(std::make_unique<ChainTransport>(chain_), timing)) {}

}  // namespace sabci::robot
