#pragma once
// Arm geometry a lab can trust (issue 19, item 4), in the console: the rig's arm visits known
// poses (robot::checkGeometry: home, the paper's target, the table corners it reaches) and the
// dialog lists for each where forward kinematics of the read-back angles puts the effector; the
// experimenter types what the ruler says and sees the difference. The check is core's job
// (study::GeometryCheck) run on a worker thread, the console's current job while it runs (not
// during a run): Stop, Esc and Space hold the arm where it is at once. With "Wait at each pose"
// the arm stays at each pose until Next pose, so that the tool point can be measured there.
#include <QDialog>
#include <memory>
#include <thread>

#include "sabci/rig/rig.hpp"
#include "sabci/robot/geometry_check.hpp"
#include "sabci/study/geometry_check.hpp"
#include "sabci/study/job.hpp"

class QCheckBox;
class QLabel;
class QPushButton;
class QTableWidget;

namespace sabci::ui {

class GeometryCheckDialog : public QDialog {
  Q_OBJECT
 public:
  // `jobs`: the console's one current job (its stop reaches the check); none: the dialog's own.
  explicit GeometryCheckDialog(rig::Rig rig, std::shared_ptr<study::JobSlot> jobs = {}, QWidget* parent = nullptr);
  ~GeometryCheckDialog() override;
  void start();  // checked(ok) when done
  void stop();   // the emergency stop: the arm held where it is
  void nextPose();
  void setStepByStep(bool on);
  bool running() const { return static_cast<bool>(job_); }
  // The job, while it runs (tests: its simulated bus, its progress).
  std::shared_ptr<study::GeometryCheck> job() const { return job_; }
  // Tests: told by every check this dialog starts (the simulated servos, before they close).
  void addObserverForTesting(study::GeometryObserver* o) { test_observer_ = o; }
  QString status() const;
  int rows() const;
  QString cell(int row, int column) const;
  // The experimenter's measurement of a pose ("x, y, z" mm): the difference column follows.
  void setMeasured(int row, const QString& xyz);

  enum Column { kPose, kTarget, kPredicted, kTracking, kMeasured, kDifference, kColumns };

 signals:
  void checked(bool ok);
  void poseReached(int index);

 protected:
  void reject() override;  // Esc: the stop while the arm moves, else close

 private:
  class Observer;
  void addRow(const robot::GeometryReading& g, int index);
  void showResult(const Result<std::vector<robot::GeometryReading>>& r);
  void updateDifference(int row);
  rig::Rig rig_;
  QTableWidget* table_;
  QLabel* status_;
  QPushButton *run_, *stop_, *next_;
  QCheckBox* step_;
  std::vector<robot::GeometryReading> readings_;
  std::shared_ptr<study::JobSlot> jobs_;
  std::shared_ptr<study::GeometryCheck> job_;
  std::unique_ptr<Observer> observer_;
  study::GeometryObserver* test_observer_ = nullptr;
  std::thread worker_;
  bool updating_ = false;
};

}  // namespace sabci::ui
