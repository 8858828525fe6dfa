#include "sabci/robot/stop_latch.hpp"

#include "sabci/robot/ax18a.hpp"

namespace sabci::robot {

void StopLatch::engage(const std::function<void(ServoBus&)>& hold) {
  std::lock_guard lock(mutex_);
  engaged_.store(true);
  if (hold) hold(inner_);
}

void StopLatch::release() {
  std::lock_guard lock(mutex_);
  engaged_.store(false);
}

Error StopLatch::refusal() {
  ++refused_;
  return Error{ErrorCode::kRefused, "emergency stop engaged"};
}

bool StopLatch::passesWhileEngaged(std::uint8_t address, std::span<const std::uint8_t> data) {
  return address == ax18a::kTorqueEnable && data.size() == 1 && data[0] == 0;
}

Result<ServoReply> StopLatch::write(std::uint8_t id, std::uint8_t address, std::span<const std::uint8_t> data) {
  std::lock_guard lock(mutex_);
  if (engaged_.load() && !passesWhileEngaged(address, data)) return refusal();
  return inner_.write(id, address, data);
}

Result<ServoReply> StopLatch::regWrite(std::uint8_t id, std::uint8_t address, std::span<const std::uint8_t> data) {
  std::lock_guard lock(mutex_);
  if (engaged_.load()) return refusal();
  return inner_.regWrite(id, address, data);
}

Status StopLatch::action() {
  std::lock_guard lock(mutex_);
  if (engaged_.load()) return refusal();
  return inner_.action();
}

Result<ServoReply> StopLatch::reset(std::uint8_t id) {
  std::lock_guard lock(mutex_);
  if (engaged_.load()) return refusal();
  return inner_.reset(id);
}

Status StopLatch::syncWrite(std::uint8_t address, std::uint8_t length, const std::vector<protocol1::SyncEntry>& entries) {
  std::lock_guard lock(mutex_);
  if (engaged_.load()) return refusal();
  return inner_.syncWrite(address, length, entries);
}

}  // namespace sabci::robot
