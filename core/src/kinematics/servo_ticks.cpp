#include "sabci/kinematics/servo_ticks.hpp"

#include <cmath>
#include <numbers>

namespace sabci::kinematics {

std::optional<int> angleToTicks(double angle_rad, const rig::Servo& servo) {
  const double deg = angle_rad * 180.0 / std::numbers::pi;
  const double t = kTickCentre + servo.direction * (deg + servo.offset_deg) / kDegPerTick;
  if (!std::isfinite(t)) return std::nullopt;
  const long ticks = std::lround(t);
  if (ticks < 0 || ticks > kTickMax) return std::nullopt;
  return static_cast<int>(ticks);
}

double ticksToAngle(int ticks, const rig::Servo& servo) {
  const double deg = (ticks - kTickCentre) * kDegPerTick / servo.direction - servo.offset_deg;
  return deg * std::numbers::pi / 180.0;
}

}  // namespace sabci::kinematics
