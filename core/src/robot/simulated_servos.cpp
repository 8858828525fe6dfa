#include "sabci/robot/simulated_servos.hpp"

#include <algorithm>
#include <cmath>

#include "sabci/robot/ax18a.hpp"

namespace sabci::robot {

namespace p1 = protocol1;
using namespace ax18a;

namespace {
constexpr double kTicksPerDeg = 1024.0 / 300.0;
constexpr double kMaxTicksPerS = kNoLoadRpm * 6.0 * kTicksPerDeg;  // 97 rpm, no load
constexpr double kTicksPerSPerUnit = kRpmPerSpeedUnit * 6.0 * kTicksPerDeg;
constexpr double kAmbientC = 30.0;

// Addresses a WRITE may change (the rest is read-only: model, firmware, present values).
bool writable(int a) {
  return a == kId || a == kBaudRate || a == kReturnDelayTime || (a >= kCwAngleLimit && a <= kCcwAngleLimit + 1) ||
         (a >= kHighestLimitTemperature && a <= kAlarmShutdown) || (a >= kTorqueEnable && a <= kTorqueLimit + 1) ||
         a == kLock || a == kPunch || a == kPunch + 1;
}
}  // namespace

SimulatedServo::SimulatedServo(std::uint8_t id, int initial_ticks) : position_(initial_ticks) {
  // Factory defaults of the e-manual's control table.
  setWord(kModelNumberAddr, kModelNumber);
  table_[kFirmwareVersion] = 24;
  table_[kId] = id;
  table_[kBaudRate] = 1;  // 1 Mbps
  table_[kReturnDelayTime] = 250;
  setWord(kCwAngleLimit, 0);
  setWord(kCcwAngleLimit, 1023);
  table_[kHighestLimitTemperature] = 75;
  table_[kLowestLimitVoltage] = 60;
  table_[kHighestLimitVoltage] = 140;
  setWord(kMaxTorque, 1023);
  table_[kStatusReturnLevel] = 2;
  table_[kAlarmLed] = 0x24;
  table_[kAlarmShutdown] = 0x24;  // overheating | overload
  table_[kCwComplianceMargin] = table_[kCcwComplianceMargin] = 1;
  table_[kCwComplianceSlope] = table_[kCcwComplianceSlope] = 32;
  setWord(kGoalPosition, initial_ticks);
  setWord(kTorqueLimit, 1023);
  setWord(kPunch, 32);
  table_[kPresentVoltage] = 111;  // 11.1 V
  refreshStatus();
}

void SimulatedServo::setWord(int a, int v) {
  table_[a] = static_cast<std::uint8_t>(v & 0xFF);
  table_[a + 1] = static_cast<std::uint8_t>((v >> 8) & 0xFF);
}

void SimulatedServo::setFault(ServoFault f) {
  fault_ = f;
  if (f == ServoFault::kOverload) alarm_ |= p1::kOverloadError;
  if (f == ServoFault::kOverheat) temperature_ = 80.0;
  if (alarm_ & table_[kAlarmShutdown]) {  // alarm shutdown: torque off, torque limit 0
    table_[kTorqueEnable] = 0;
    setWord(kTorqueLimit, 0);
  }
  refreshStatus();
}

void SimulatedServo::advance(double dt) {
  if (dt <= 0) return;
  const bool driven = torqueOn() && word(kTorqueLimit) > 0;
  const double goal = word(kGoalPosition);
  const int speed_units = word(kMovingSpeed) & 0x3FF;
  const double vmax = speed_units == 0 ? kMaxTicksPerS : std::min(kMaxTicksPerS, speed_units * kTicksPerSPerUnit);
  speed_ticks_s_ = 0;
  if (driven && std::abs(goal - position_) > 1e-9) {
    const double step = std::min(std::abs(goal - position_), vmax * dt);
    speed_ticks_s_ = (goal > position_ ? 1 : -1) * step / dt;
    position_ += (goal > position_ ? step : -step);
  }
  // Heat follows the load with a two-minute time constant.
  const double load = !driven ? 0.0 : (speed_ticks_s_ != 0 ? 0.3 : 0.08);
  const double target_c = fault_ == ServoFault::kOverheat ? 80.0 : kAmbientC + 15.0 * load;
  temperature_ += (target_c - temperature_) * (1.0 - std::exp(-dt / 120.0));
  if (temperature_ > table_[kHighestLimitTemperature]) alarm_ |= p1::kOverheatingError;
  if (alarm_ & table_[kAlarmShutdown]) {
    table_[kTorqueEnable] = 0;
    setWord(kTorqueLimit, 0);
  }
  refreshStatus();
}

void SimulatedServo::refreshStatus() {
  setWord(kPresentPosition, static_cast<int>(std::lround(std::clamp(position_, 0.0, 1023.0))));
  const int speed_units = static_cast<int>(std::lround(std::abs(speed_ticks_s_) / kTicksPerSPerUnit));
  setWord(kPresentSpeed, std::min(speed_units, 1023) | (speed_ticks_s_ < 0 ? kLoadDirectionBit : 0));
  const bool driven = torqueOn() && word(kTorqueLimit) > 0;
  const int load = !driven ? 0 : (speed_ticks_s_ != 0 ? 300 : 80);
  setWord(kPresentLoad, load | (speed_ticks_s_ < 0 ? kLoadDirectionBit : 0));
  table_[kPresentTemperature] = static_cast<std::uint8_t>(std::clamp(std::lround(temperature_), 0L, 255L));
  table_[kMoving] = driven && std::abs(word(kGoalPosition) - position_) > 0.5 ? 1 : 0;
  table_[kRegistered] = registered_ ? 1 : 0;
}

std::uint8_t SimulatedServo::applyWrite(std::uint8_t address, std::span<const std::uint8_t> data) {
  if (address + data.size() > table_.size() || data.empty()) return p1::kRangeError;
  for (std::size_t a = address; a < address + data.size(); ++a)
    if (!writable(static_cast<int>(a))) return p1::kRangeError;  // model number, present values...
  // Check words that must stay within 0..1023 and the goal against the angle limits.
  std::array<std::uint8_t, 50> next = table_;
  std::copy(data.begin(), data.end(), next.begin() + address);
  auto nextWord = [&](int a) { return next[a] | (next[a + 1] << 8); };
  auto touches = [&](int a) { return address <= a + 1 && address + data.size() > static_cast<std::size_t>(a); };
  for (int a : {int(kGoalPosition), int(kMovingSpeed), int(kTorqueLimit), int(kCwAngleLimit), int(kCcwAngleLimit),
                int(kMaxTorque)})
    if (touches(a) && nextWord(a) > kMaxWord) return p1::kRangeError;
  if (touches(kGoalPosition)) {
    const int g = nextWord(kGoalPosition);
    if (g < word(kCwAngleLimit) || g > word(kCcwAngleLimit)) return p1::kAngleLimitError;
  }
  const bool torque_limit_rewritten = touches(kTorqueLimit) && nextWord(kTorqueLimit) > 0;
  table_ = next;
  if (torque_limit_rewritten && fault_ != ServoFault::kOverheat) {
    alarm_ &= static_cast<std::uint8_t>(~p1::kOverloadError);  // recovery after an overload shutdown
    if (temperature_ <= table_[kHighestLimitTemperature]) alarm_ &= static_cast<std::uint8_t>(~p1::kOverheatingError);
    if (fault_ == ServoFault::kOverload) fault_ = ServoFault::kNone;
  }
  if (alarm_ & table_[kAlarmShutdown]) {  // a servo in shutdown refuses torque
    table_[kTorqueEnable] = 0;
    setWord(kTorqueLimit, 0);
  } else if (touches(kGoalPosition)) {
    table_[kTorqueEnable] = 1;  // a goal position turns the torque on
    if (on_goal) on_goal(id(), word(kGoalPosition));
  }
  refreshStatus();
  return 0;
}

void SimulatedServo::applySyncWrite(std::uint8_t address, std::span<const std::uint8_t> data) {
  applyWrite(address, data);
}

std::optional<p1::Bytes> SimulatedServo::handle(const p1::Packet& in) {
  std::uint8_t error = 0;
  p1::Bytes params;
  switch (in.code) {
    case p1::kPing: break;
    case p1::kRead: {
      if (in.params.size() != 2 || in.params[0] + in.params[1] > static_cast<int>(table_.size()) || in.params[1] == 0) {
        error |= p1::kInstructionError;
        break;
      }
      params.assign(table_.begin() + in.params[0], table_.begin() + in.params[0] + in.params[1]);
      break;
    }
    case p1::kWrite:
      if (in.params.size() < 2) error |= p1::kInstructionError;
      else error |= applyWrite(in.params[0], std::span(in.params).subspan(1));
      break;
    case p1::kRegWrite:
      if (in.params.size() < 2) error |= p1::kInstructionError;
      else registered_ = std::pair(in.params[0], p1::Bytes(in.params.begin() + 1, in.params.end()));
      refreshStatus();
      break;
    case p1::kAction:
      if (registered_) {
        applyWrite(registered_->first, registered_->second);
        registered_.reset();
        refreshStatus();
      }
      break;
    case p1::kReset: {
      const int ticks = static_cast<int>(std::lround(position_));
      auto observer = on_goal;
      *this = SimulatedServo(1, ticks);  // factory defaults, ID 1 (as the e-manual warns)
      on_goal = observer;
      break;
    }
    default: error |= p1::kInstructionError;
  }
  if (in.id == p1::kBroadcastId || fault_ == ServoFault::kSilent) return std::nullopt;
  const int level = table_[kStatusReturnLevel];
  if (level == 0 && in.code != p1::kPing) return std::nullopt;
  if (level == 1 && in.code != p1::kPing && in.code != p1::kRead) return std::nullopt;
  const std::uint8_t voltage_error =
      (table_[kPresentVoltage] < table_[kLowestLimitVoltage] || table_[kPresentVoltage] > table_[kHighestLimitVoltage])
          ? p1::kInputVoltageError
          : 0;
  p1::Bytes reply = p1::status(id(), static_cast<std::uint8_t>(error | alarm_ | voltage_error), params);
  if (fault_ == ServoFault::kCorruptChecksum) reply.back() ^= 0x5A;
  return reply;
}

SimulatedServoChain::SimulatedServoChain(time::Clock& clock, const std::vector<std::uint8_t>& ids, int initial_ticks)
    : clock_(clock), last_(clock.now()) {
  for (auto id : ids) servos_.emplace_back(id, initial_ticks);
}

void SimulatedServoChain::advanceTo(time::Nanos now) {
  const double dt = time::toSeconds(now - last_);
  if (dt < 0) {  // the clock's zero moved on (session zero): resume from here, no time lost or gained
    last_ = now;
    return;
  }
  if (dt == 0) return;
  // Integrate in steps of at most 10 ms so that temperature and motion stay smooth.
  const int steps = std::max(1, static_cast<int>(std::ceil(dt / 0.01)));
  for (auto& s : servos_)
    for (int i = 0; i < steps; ++i) s.advance(dt / steps);
  last_ = now;
}

SimulatedServo* SimulatedServoChain::find(std::uint8_t id) {
  for (auto& s : servos_)
    if (s.id() == id) return &s;
  return nullptr;
}

p1::Bytes SimulatedServoChain::receive(std::span<const std::uint8_t> bytes) {
  std::lock_guard lock(mutex_);
  advanceTo(clock_.now());
  parser_.feed(bytes);
  p1::Bytes out;
  while (auto pkt = parser_.next()) {
    if (on_instruction_) on_instruction_(*pkt);
    if (pkt->code == p1::kSyncWrite && pkt->id == p1::kBroadcastId) {
      if (pkt->params.size() < 2) continue;
      const std::uint8_t address = pkt->params[0], length = pkt->params[1];
      for (std::size_t i = 2; i + length < pkt->params.size() + 1 && length > 0; i += length + 1) {
        if (SimulatedServo* s = find(pkt->params[i]))
          s->applySyncWrite(address, std::span(pkt->params).subspan(i + 1, length));
      }
      continue;
    }
    for (auto& s : servos_) {
      if (pkt->id != p1::kBroadcastId && pkt->id != s.id()) continue;
      if (auto reply = s.handle(*pkt)) out.insert(out.end(), reply->begin(), reply->end());
    }
  }
  return out;
}

void SimulatedServoChain::setFault(std::uint8_t id, ServoFault fault) {
  std::lock_guard lock(mutex_);
  advanceTo(clock_.now());
  if (SimulatedServo* s = find(id)) s->setFault(fault);
}

std::vector<std::uint8_t> SimulatedServoChain::ids() const {
  std::lock_guard lock(mutex_);
  std::vector<std::uint8_t> v;
  for (const auto& s : servos_) v.push_back(s.id());
  return v;
}

std::uint64_t SimulatedServoChain::rejectedPackets() const {
  std::lock_guard lock(mutex_);
  return parser_.checksumErrors();
}

void SimulatedServoChain::onInstruction(std::function<void(const p1::Packet&)> f) {
  std::lock_guard lock(mutex_);
  on_instruction_ = std::move(f);
}

void SimulatedServoChain::onGoal(std::function<void(std::uint8_t, int)> f) {
  std::lock_guard lock(mutex_);
  for (auto& s : servos_) s.on_goal = f;
}

}  // namespace sabci::robot
