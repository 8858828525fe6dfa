#include "sabci/robot/simulated_servo_bus.hpp"

#include <algorithm>
#include <cstring>
#include <deque>

namespace sabci::robot {
namespace {

// In-process wire: what is written is answered at once by the simulated servos; silence is
// an empty read, so a missing reply costs no wall-clock time.
class ChainTransport final : public ByteTransport {
 public:
  explicit ChainTransport(std::shared_ptr<SimulatedServoChain> chain) : chain_(std::move(chain)) {}
  Status write(std::span<const std::uint8_t> bytes) override {
    const auto reply = chain_->receive(bytes);
    inbox_.insert(inbox_.end(), reply.begin(), reply.end());
    return {};
  }
  Result<std::size_t> read(std::span<std::uint8_t> buffer, std::chrono::microseconds) override {
    const std::size_t n = std::min(buffer.size(), inbox_.size());
    std::copy_n(inbox_.begin(), n, buffer.begin());
    inbox_.erase(inbox_.begin(), inbox_.begin() + static_cast<std::ptrdiff_t>(n));
    return n;
  }
  void discardInput() override { inbox_.clear(); }
  std::string describe() const override { return "simulated servos"; }

 private:
  std::shared_ptr<SimulatedServoChain> chain_;
  std::deque<std::uint8_t> inbox_;
};

}  // namespace

SimulatedServoBus::SimulatedServoBus(time::Clock& clock, const std::vector<std::uint8_t>& ids, int initial_ticks,
                                     BusTiming timing)
    : chain_(std::make_shared<SimulatedServoChain>(clock, ids, initial_ticks)),
      bus_(std::make_unique<DynamixelBus>(std::make_unique<ChainTransport>(chain_), timing)) {}

}  // namespace sabci::robot
