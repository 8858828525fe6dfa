#pragma once
// Results: the run just finished (its performance as the paper defines it), and the study's
// analysis as core's report computes it (analysis::writeReport, into ROOT/derivatives/sabci):
// per-session performance of training, cued and uncued runs (the paper's Figures 13-14, mean
// and SD over runs) and P300 amplitude and latency over the trial repetitions (Figures 15-16),
// drawn with Qt Charts from the report's CSV files, for one participant and BCI at a time (a
// participant may use both: each BCI's runs and uncued task apart, as in the report).
#include <QStringList>
#include <QWidget>
#include <map>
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
  // The participants and BCIs analysed ("01, goal selection", ...), and choosing one.
  QStringList uses() const;
  bool selectUse(const QString& label);
  // The P300 lines drawn ("session 1", ...) with their points, of the amplitude chart.
  std::map<QString, int> p300Lines() const;

 signals:
  void analysed(bool ok);

 private:
  void showReport(const QString& dir);
  void showPerformance();
  void showP300();
  QString root_, index_, report_dir_;
  QLabel *run_, *analysis_;
  QPushButton *analyse_, *open_;
  QComboBox *channel_, *use_;
  QChartView *performance_, *amplitude_, *latency_;
  std::thread worker_;
  std::atomic<bool> busy_{false};
  bool run_shown_ = false;
  int bars_ = 0;
};

}  // namespace sabci::ui
