#include "sabci/sim/sim_world.hpp"

#include "sabci/common/log.hpp"

namespace sabci::sim {

SimWorld::SimWorld(const kinematics::ArmModel& model, vision::TableItems items, double table_z_mm)
    : model_(model), table_z_(table_z_mm), items_(items) {}

vision::TableItems SimWorld::items() const {
  std::lock_guard lock(mutex_);
  return items_;
}

void SimWorld::setItems(const vision::TableItems& items) {
  std::lock_guard lock(mutex_);
  items_ = items;
  holding_ = false;
}

bool SimWorld::holding() const {
  std::lock_guard lock(mutex_);
  return holding_;
}

int SimWorld::placements() const {
  std::lock_guard lock(mutex_);
  return placements_;
}

void SimWorld::watch(robot::Arm& arm) {
  arm.addCommandListener([this](const robot::ArmCommand& c) { onCommand(c); });
}

void SimWorld::onCommand(const robot::ArmCommand& c) {
  std::lock_guard lock(mutex_);
  if (c.kind == ArmCommandKind::kMove) {
    last_q_ = c.urdf_q;
    have_q_ = true;
    return;
  }
  if (!have_q_) return;
  const Eigen::Vector3d e = model_.effector(last_q_);
  const Eigen::Vector2d at_table = vision::robotToTable(e.head<2>());
  if (c.kind == ArmCommandKind::kGripperClose && items_.disk_present && !holding_) {
    const double reach = (at_table - items_.disk).norm();
    const double above = e.z() - (table_z_ + vision::kDiskHeightMm);
    if (reach <= 10.0 && above <= 15.0) {
      holding_ = true;
      items_.disk_present = false;  // in the gripper, off the table
    }
  } else if (c.kind == ArmCommandKind::kGripperOpen && holding_) {
    holding_ = false;
    items_.disk = at_table;
    items_.disk_present = true;
    ++placements_;
  }
}

}  // namespace sabci::sim
