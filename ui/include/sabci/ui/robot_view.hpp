#pragma once
// The robot: top (x-y) and side (y-z) views of the arm drawn from its kinematic model (the
// URDF's forward kinematics at the joint angles last commanded or read back), the effector's
// trace, the target and home, the reach of the arm and the table, the items the camera found,
// the current axis shown large; and each servo's state (position, goal, load, temperature,
// voltage, torque, errors) with the bus counters.
#include <QWidget>
#include <deque>
#include <memory>
#include <optional>

#include "sabci/kinematics/arm_model.hpp"
#include "sabci/robot/arm.hpp"
#include "sabci/robot/servo_bus.hpp"

class QTableWidget;
class QLabel;

namespace sabci::ui {

class ArmDrawing : public QWidget {
  Q_OBJECT
 public:
  explicit ArmDrawing(QWidget* parent = nullptr);
  void setModel(std::shared_ptr<const kinematics::ArmModel> m);
  void setJoints(const kinematics::ArmAngles& q);
  void setTarget(std::optional<Eigen::Vector3d> t) {
    target_ = t;
    update();
  }
  void setHome(const Eigen::Vector3d& h) {
    home_ = h;
    update();
  }
  void setAxis(const QString& a) {
    axis_ = a;
    update();
  }
  void setItems(std::vector<std::pair<QString, Eigen::Vector2d>> items) {
    items_ = std::move(items);
    update();
  }
  void setStopped(bool s) {
    stopped_ = s;
    update();
  }
  // The current axis drawn large at the right (the experimenter's view; the participant's
  // window gives the axis a pane of its own).
  void setAxisPanel(bool on) {
    axis_panel_ = on;
    update();
  }
  // The effector's position in mm under each view (the experimenter's); off for the participant.
  void setCoordinates(bool on) {
    coordinates_ = on;
    update();
  }
  bool axisPanel() const { return axis_panel_; }
  // The last paint's labels (each view's own box keeps its labels inside it).
  const std::vector<QRectF>& labelRects() const { return labels_; }
  const std::vector<QString>& labelTexts() const { return texts_; }
  const std::vector<QRectF>& viewBoxes() const { return boxes_; }
  const kinematics::ArmAngles& joints() const { return q_; }
  bool hasModel() const { return model_ != nullptr; }
  QString axis() const { return axis_; }
  Eigen::Vector3d effector() const;

 protected:
  void paintEvent(QPaintEvent*) override;

 private:
  std::shared_ptr<const kinematics::ArmModel> model_;
  kinematics::ArmAngles q_{0, 0, 0};
  std::optional<Eigen::Vector3d> target_;
  Eigen::Vector3d home_ = robot::Arm::homeMm();
  QString axis_;
  std::vector<std::pair<QString, Eigen::Vector2d>> items_;  // robot frame x, y (mm)
  std::deque<Eigen::Vector3d> trace_;
  bool stopped_ = false;
  bool axis_panel_ = true;
  bool coordinates_ = true;
  std::vector<QRectF> labels_, boxes_;
  std::vector<QString> texts_;
};

class RobotView : public QWidget {
  Q_OBJECT
 public:
  explicit RobotView(QWidget* parent = nullptr);
  ArmDrawing* drawing() const { return drawing_; }
  void showServos(const std::vector<robot::ServoState>& s, const robot::BusCounters& c, bool stop_engaged);
  int servoRows() const;  // the servos shown (a column each)

 private:
  ArmDrawing* drawing_;
  QTableWidget* servos_;
  QLabel* counters_;
};

}  // namespace sabci::ui
