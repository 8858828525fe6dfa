#pragma once
// Simulated AX-18A servos on one bus: the device side of Protocol 1.0 (they answer instruction
// packets with status packets, byte for byte like the real ones) and a model of the servo:
// motion limited by the moving speed, present position/speed/load/temperature, angle limits,
// REG_WRITE/ACTION, alarm shutdown. Faults can be injected: silence, corrupt checksums,
// overload and overheating. Time comes from a Clock, so the simulation runs on VirtualClock
// as fast as the CPU allows and on SystemClock in real time.
#include <array>
#include <functional>
#include <mutex>
#include <optional>
#include <vector>

#include "sabci/robot/protocol1.hpp"
#include "sabci/time/clock.hpp"

namespace sabci::robot {

enum class ServoFault { kNone, kSilent, kCorruptChecksum, kOverload, kOverheat };

class SimulatedServo {
 public:
  explicit SimulatedServo(std::uint8_t id, int initial_ticks = 512);
  std::uint8_t id() const { return table_[3]; }
  void advance(double dt_s);
  // One instruction packet addressed to this servo (or broadcast); the status reply, if any.
  std::optional<protocol1::Bytes> handle(const protocol1::Packet& instruction);
  // This servo's part of a SYNC_WRITE.
  void applySyncWrite(std::uint8_t address, std::span<const std::uint8_t> data);

  int goalTicks() const { return word(30); }
  double positionTicks() const { return position_; }
  bool torqueOn() const { return table_[24] != 0; }
  double temperatureC() const { return temperature_; }
  std::uint8_t alarm() const { return alarm_; }
  void setFault(ServoFault fault);
  ServoFault fault() const { return fault_; }
  std::function<void(std::uint8_t id, int goal_ticks)> on_goal;  // every accepted goal position

 private:
  int word(int address) const { return table_[address] | (table_[address + 1] << 8); }
  void setWord(int address, int v);
  std::uint8_t applyWrite(std::uint8_t address, std::span<const std::uint8_t> data);  // returns error bits
  void refreshStatus();
  std::array<std::uint8_t, 50> table_{};
  double position_;
  double speed_ticks_s_ = 0;
  double temperature_ = 32.0;
  std::uint8_t alarm_ = 0;  // sticky shutdown errors until the torque limit is rewritten
  ServoFault fault_ = ServoFault::kNone;
  std::optional<std::pair<std::uint8_t, protocol1::Bytes>> registered_;
};

class SimulatedServoChain {
 public:
  SimulatedServoChain(time::Clock& clock, const std::vector<std::uint8_t>& ids, int initial_ticks = 512);
  // Bytes from the bus master in, status packets out.
  protocol1::Bytes receive(std::span<const std::uint8_t> bytes);

  // Access under the chain's lock (the pty server answers from its own thread).
  template <class F>
  auto withServo(std::uint8_t id, F&& f) {
    std::lock_guard lock(mutex_);
    advanceTo(clock_.now());
    return f(*find(id));
  }
  void setFault(std::uint8_t id, ServoFault fault);
  std::vector<std::uint8_t> ids() const;
  std::uint64_t rejectedPackets() const;
  // Called for every accepted goal position (id, ticks), e.g. to check what reached the servos.
  void onGoal(std::function<void(std::uint8_t, int)> f);
  // Called for every instruction packet received, in wire order (under the chain's lock).
  void onInstruction(std::function<void(const protocol1::Packet&)> f);

 private:
  SimulatedServo* find(std::uint8_t id);
  void advanceTo(time::Nanos now);
  time::Clock& clock_;
  time::Nanos last_;
  mutable std::mutex mutex_;
  std::vector<SimulatedServo> servos_;
  protocol1::PacketParser parser_;
  std::function<void(const protocol1::Packet&)> on_instruction_;
};

}  // namespace sabci::robot
