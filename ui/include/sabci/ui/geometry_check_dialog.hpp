#pragma once
// Arm geometry a lab can trust (issue 19, item 4), in the console: the rig's arm visits known
// poses (robot::checkGeometry: home, the paper's target, the table corners it reaches) and the
// dialog lists for each where forward kinematics of the read-back angles puts the effector; the
// experimenter types what the ruler says and sees the difference. The check runs in the
// background on the rig's own devices (not during a run); Stop holds the arm where it is.
#include <QDialog>
#include <atomic>
#include <thread>

#include "sabci/rig/rig.hpp"
#include "sabci/robot/geometry_check.hpp"

class QLabel;
class QPushButton;
class QTableWidget;

namespace sabci::ui {

class GeometryCheckDialog : public QDialog {
  Q_OBJECT
 public:
  explicit GeometryCheckDialog(rig::Rig rig, QWidget* parent = nullptr);
  ~GeometryCheckDialog() override;
  void start();  // checked(ok) when done
  void stop();
  QString status() const;
  int rows() const;
  QString cell(int row, int column) const;
  // The experimenter's measurement of a pose ("x, y, z" mm): the difference column follows.
  void setMeasured(int row, const QString& xyz);

  enum Column { kPose, kTarget, kPredicted, kTracking, kMeasured, kDifference, kColumns };

 signals:
  void checked(bool ok);

 private:
  void show(const Result<std::vector<robot::GeometryReading>>& r);
  void updateDifference(int row);
  rig::Rig rig_;
  QTableWidget* table_;
  QLabel* status_;
  QPushButton *run_, *stop_;
  std::vector<robot::GeometryReading> readings_;
  std::thread worker_;
  std::atomic<robot::Arm*> arm_{nullptr};
  bool updating_ = false;
};

}  // namespace sabci::ui
