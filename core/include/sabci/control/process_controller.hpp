#pragma once
// The process-control BCI (paper section 3.4): LHIM moves the effector -10 mm and RHIM +10 mm
// along the selected axis, REST holds; two RESTs in a row change the axis y -> z -> x -> y.
// Every step goes through the CGA IK and the arm's limits first: a step that cannot be reached
// is refused with the reason and the effector stays where it is. A decision of NONE (no two
// pairwise classifiers agreed) holds and breaks a run of RESTs.
#include <Eigen/Core>
#include <optional>

#include "sabci/protocol/session_ports.hpp"
#include "sabci/robot/arm.hpp"
#include "sabci/robot/arm_task.hpp"

namespace sabci::control {

using sabci::Axis;  // common/vocabulary
Axis nextAxis(Axis a);  // y -> z -> x -> y

class ProcessController final : public protocol::Controller {
 public:
  ProcessController(robot::Arm& arm, time::Clock& clock, Eigen::Vector3d home_mm,
                    std::optional<Eigen::Vector3d> target_mm, double step_mm = 10.0);

  Bci bci() const override { return Bci::kProcessControl; }
  void prepare(Done done) override;
  void act(int trial, Decision decision, Done done) override;
  void cancel() override { task_.cancel(); }

  const Eigen::Vector3d& effector() const { return position_; }
  Axis axis() const { return axis_; }
  const std::optional<Eigen::Vector3d>& target() const { return target_; }

 private:
  double distance() const { return target_ ? (position_ - *target_).norm() : -1.0; }
  robot::Arm& arm_;
  time::Clock& clock_;
  Eigen::Vector3d home_, position_;
  bool pose_known_ = true;  // false after a fault until the joints are read back
  std::optional<Eigen::Vector3d> target_;
  double step_;
  Axis axis_ = Axis::kY;
  int rests_ = 0;
  robot::ArmTask task_;
};

}  // namespace sabci::control
