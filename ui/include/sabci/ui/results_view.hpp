#pragma once
// Results: the run just finished (its performance as the paper defines it), and the study's
// analysis as core's report computes it (analysis::writeReport, into ROOT/derivatives/sabci):
// per-session performance of training, cued and uncued runs (the paper's Figures 12-13, mean
// and SD over runs) and P300 amplitude and latency over the trial repetitions (Figures 14-15),
// drawn with Qt Charts from the report's CSV files.
#include <QWidget>
#include <atomic>
#include <thread>

#include "sabci/study/run.hpp"

class QChartView;
class QComboBox;
class QLabel;
class QPushButton;

namespace sabci::ui {

class ResultsView : public QWidget {
  Q_OBJECT
 public:
  explicit ResultsView(QWidget* parent = nullptr);
  ~ResultsView() override;
  void showRun(const study::RunOutcome& o);
  void setRoot(const QString& root) { root_ = root; }
  // Recomputes the study's report in the background; analysed() when done.
  void analyse();
  QString runText() const;
  QString analysisText() const;
  int performanceBars() const { return bars_; }  // sessions x kinds drawn
  QString reportIndex() const { return index_; }

 signals:
  void analysed(bool ok);

 private:
  void showReport(const QString& dir);
  void showP300();
  QString root_, index_, report_dir_;
  QLabel *run_, *analysis_;
  QPushButton *analyse_, *open_;
  QComboBox* channel_;
  QChartView *performance_, *amplitude_, *latency_;
  std::thread worker_;
  std::atomic<bool> busy_{false};
  int bars_ = 0;
};

}  // namespace sabci::ui
