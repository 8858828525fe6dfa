#pragma once
// The timing self-test in the console (issue 32, docs/timing.md): core's study::TimingCheck on a
// worker thread, the console's current job while it runs (the one Stop reaches it), not during a
// run. On a simulated rig in simulated time (its simulated display flips the frames); on a real
// amplifier in real time with the participant window: the window presents the check's flashes
// (its photodiode patch white on each one's frame) and beeps, and reports each frame it flushed.
// A table of what was measured per event type against the rig's limits, the lag's histogram, and
// pass or fail with the reasons.
#include <QDialog>
#include <QPointer>
#include <memory>
#include <thread>
#include <vector>

#include "sabci/rig/rig.hpp"
#include "sabci/study/job.hpp"
#include "sabci/study/timing_check.hpp"

class QLabel;
class QPushButton;
class QSpinBox;
class QTableWidget;

namespace sabci::ui {

class ParticipantWindow;

class LagHistogram : public QWidget {  // the lags of one event type in 1 ms bins, its mean marked
 public:
  explicit LagHistogram(QWidget* parent = nullptr);
  void setLags(const QString& title, std::vector<double> lags_ms, double mean_ms);
  QSize sizeHint() const override { return {360, 160}; }

 protected:
  void paintEvent(QPaintEvent*) override;

 private:
  QString title_;
  std::vector<double> lags_;
  double mean_ = 0;
};

class TimingCheckDialog : public QDialog {
  Q_OBJECT
 public:
  TimingCheckDialog(QString rig_file, rig::Rig rig, QString root, std::shared_ptr<study::JobSlot> jobs = {},
                    ParticipantWindow* participant = nullptr, QWidget* parent = nullptr);
  ~TimingCheckDialog() override;
  void start();  // checked(passed) when done (false too when it could not check)
  void stop();
  void setFlashes(int n);
  // A recording's timing (any run's: `sabci-cli timing`), shown in the same table and plots
  // against the rig's limits; false with the reason in the status when it cannot be measured.
  bool measure(const QString& eeg_file);
  void chooseRecording();  // "Measure a recording…": a file dialog, then measure()
  bool running() const { return static_cast<bool>(job_); }
  QString status() const;
  int rows() const;
  QString cell(int row, int column) const;
  LagHistogram* histogram(int k) const { return k >= 0 && k < 2 ? histograms_[k] : nullptr; }
  enum Column { kEvent, kSensor, kMean, kSd, kLimit, kP95, kMissed, kExtra, kColumns };

 signals:
  void checked(bool passed);

 protected:
  void reject() override;  // Esc: stop while checking, else close

 private:
  class Observer;
  void showResult(const Result<study::TimingCheckOutcome>& r);
  void showTiming(const analysis::RecordingTiming& t, double display_limit_ms, double audio_limit_ms);
  QString rig_file_;
  rig::Rig rig_;
  QString root_;
  QTableWidget* table_;
  QLabel* status_;
  QPushButton *run_, *stop_, *measure_;
  QSpinBox* flashes_;
  LagHistogram* histograms_[2];
  std::shared_ptr<study::JobSlot> jobs_;
  QPointer<ParticipantWindow> participant_;
  std::unique_ptr<Observer> observer_;
  QMetaObject::Connection displayed_;
  std::shared_ptr<study::TimingCheck> job_;
  std::thread worker_;
};

}  // namespace sabci::ui
