#pragma once
// The montage's go/no-go before a session (issue 31), in the console: the rig's EEG read for a few
// seconds (core's study::MontageCheck on a worker thread, the console's current job while it
// runs, not during a run) and every channel judged (eeg::checkChannels: flat, railing, mains, RMS
// against the montage, EOG judged as EOG): a table of the channels, those that are not good in
// colour, and the go or no-go with its reasons. Stop (Esc) ends the reading early.
#include <QDialog>
#include <memory>
#include <thread>

#include "sabci/rig/rig.hpp"
#include "sabci/study/job.hpp"
#include "sabci/study/montage_check.hpp"

class QLabel;
class QPushButton;
class QSpinBox;
class QTableWidget;

namespace sabci::ui {

class MontageCheckDialog : public QDialog {
  Q_OBJECT
 public:
  explicit MontageCheckDialog(rig::Rig rig, std::shared_ptr<study::JobSlot> jobs = {}, QWidget* parent = nullptr);
  ~MontageCheckDialog() override;
  void start();  // checked(go) when done (false too when it could not check)
  void stop();
  void setSeconds(int s);
  bool running() const { return static_cast<bool>(job_); }
  QString status() const;
  int rows() const;
  QString cell(int row, int column) const;
  enum Column { kChannel, kType, kQuality, kRms, kLine, kReason, kColumns };

 signals:
  void checked(bool go);

 protected:
  void reject() override;  // Esc: stop while reading, else close

 private:
  void showResult(const Result<study::MontageCheckOutcome>& r);
  rig::Rig rig_;
  QTableWidget* table_;
  QLabel* status_;
  QPushButton *run_, *stop_;
  QSpinBox* seconds_;
  std::shared_ptr<study::JobSlot> jobs_;
  std::shared_ptr<study::MontageCheck> job_;
  std::thread worker_;
};

}  // namespace sabci::ui
