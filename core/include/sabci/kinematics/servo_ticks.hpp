#pragma once
// Joint angle <-> AX-18A position ticks: 0..1023 over 300°, 512 at the centre (ROBOTIS e-manual,
// goal position 0x1E), with the rig's per-servo direction and offset:
//   ticks = 512 + direction * (angle_deg + offset_deg) / (300 / 1024).
#include <optional>

#include "sabci/rig/rig.hpp"

namespace sabci::kinematics {

constexpr int kTickCentre = 512;
constexpr int kTickMax = 1023;
constexpr double kDegPerTick = 300.0 / 1024.0;

// nullopt if the angle falls outside the servo's 0..1023 range.
std::optional<int> angleToTicks(double angle_rad, const rig::Servo& servo);
double ticksToAngle(int ticks, const rig::Servo& servo);  // radians

}  // namespace sabci::kinematics
