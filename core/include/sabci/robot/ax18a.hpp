#pragma once
// The AX-18A control table (ROBOTIS e-manual, AX-18F/AX-18A): addresses, sizes and units.
#include <cstdint>

namespace sabci::robot::ax18a {

constexpr int kModelNumber = 18;  // 0x0012

enum Address : std::uint8_t {
  // EEPROM
  kModelNumberAddr = 0,  // 2 bytes
  kFirmwareVersion = 2,
  kId = 3,
  kBaudRate = 4,
  kReturnDelayTime = 5,
  kCwAngleLimit = 6,   // 2
  kCcwAngleLimit = 8,  // 2
  kHighestLimitTemperature = 11,
  kLowestLimitVoltage = 12,
  kHighestLimitVoltage = 13,
  kMaxTorque = 14,  // 2
  kStatusReturnLevel = 16,
  kAlarmLed = 17,
  kAlarmShutdown = 18,
  // RAM
  kTorqueEnable = 24,
  kLed = 25,
  kCwComplianceMargin = 26,
  kCcwComplianceMargin = 27,
  kCwComplianceSlope = 28,
  kCcwComplianceSlope = 29,
  kGoalPosition = 30,    // 2
  kMovingSpeed = 32,     // 2
  kTorqueLimit = 34,     // 2
  kPresentPosition = 36,  // 2
  kPresentSpeed = 38,    // 2
  kPresentLoad = 40,     // 2
  kPresentVoltage = 42,
  kPresentTemperature = 43,
  kRegistered = 44,
  kMoving = 46,
  kLock = 47,
  kPunch = 48,  // 2
};
constexpr int kTableSize = 50;

constexpr double kRpmPerSpeedUnit = 0.111;  // moving speed: 0.111 rpm per unit, 0 = no control
constexpr double kNoLoadRpm = 97.0;         // at 12 V
constexpr double kMaxSpeedDps = kNoLoadRpm * 6.0;  // 582 °/s: no joint speed beyond it is honoured
constexpr int kMaxWord = 1023;
// Present load: bits 0-9 magnitude (0.1 % of max torque per unit), bit 10 direction (1 = CW).
constexpr int kLoadDirectionBit = 1 << 10;

}  // namespace sabci::robot::ax18a
