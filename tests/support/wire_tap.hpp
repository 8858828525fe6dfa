#pragma once
// What the servos received, in wire order, reduced to what matters for the emergency stop: a
// motion packet (goal, speed, torque on, EEPROM, REG_WRITE/ACTION/RESET, a SYNC_WRITE of goal and
// speed), the hold (a SYNC_WRITE of the goal alone: goal = where it is), or anything else (reads,
// pings, torque off). Tapped on a simulated servo chain (in process or behind a pty).
#include <atomic>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include "sabci/robot/ax18a.hpp"
#include "sabci/robot/protocol1.hpp"
#include "sabci/robot/simulated_servos.hpp"

namespace sabci::test {

struct Wire {
  enum Kind { kOther, kMotion, kHold };
  std::mutex mutex;
  std::vector<Kind> log;
  std::atomic<int> packets{0};  // instructions seen since the last clear()
  // Told the count after each instruction, on the servos' thread with their lock held (a test
  // may hold the servos there, at a moment of its choosing, until the stop has engaged).
  std::function<void(int)> after_packet;
  static Kind classify(const robot::protocol1::Packet& p) {
    namespace p1 = robot::protocol1;
    namespace ax = robot::ax18a;
    const auto& a = p.params;
    switch (p.code) {
      case p1::kSyncWrite:
        if (a.size() >= 2 && a[0] == ax::kGoalPosition && a[1] == 2) return kHold;  // goal = where it is
        return kMotion;
      case p1::kWrite:
        if (!a.empty() && a[0] == ax::kTorqueEnable && a.size() == 2 && a[1] == 0) return kOther;  // torque off
        return a.empty() || a[0] >= ax::kPresentPosition ? kOther : kMotion;
      case p1::kRegWrite:
      case p1::kAction:
      case p1::kReset:
        return kMotion;
      default:
        return kOther;
    }
  }
  void tap(robot::SimulatedServoChain& chain) {
    chain.onInstruction([this](const robot::protocol1::Packet& p) {
      {
        std::lock_guard lock(mutex);
        log.push_back(classify(p));
      }
      const int n = packets.fetch_add(1) + 1;
      if (after_packet) after_packet(n);
    });
  }
  // Motion packets after the first hold; -1 when there is no hold at all.
  int motionAfterHold() {
    std::lock_guard lock(mutex);
    bool held = false;
    int after = 0;
    for (Kind k : log) {
      if (k == kHold) held = true;
      if (held && k == kMotion) ++after;
    }
    return held ? after : -1;
  }
  int motion() {
    std::lock_guard lock(mutex);
    int n = 0;
    for (Kind k : log) n += k == kMotion;
    return n;
  }
  std::string text() {  // M motion, H hold, . other
    std::lock_guard lock(mutex);
    std::string t;
    for (Kind k : log) t += k == kMotion ? 'M' : k == kHold ? 'H' : '.';
    return t;
  }
  void clear() {
    std::lock_guard lock(mutex);
    log.clear();
    packets = 0;
  }
};

}  // namespace sabci::test
