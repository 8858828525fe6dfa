#pragma once
// Online decisions (paper section 3.3): per trial, each pairwise classifier's sub-epoch votes
// and winner, the general decision by the 2-of-3 vote, the cue or stated intent, and what the
// robot did; the latest trial's votes as bars. In uncued goal-selection runs with a real
// participant, the prompt where the experimenter enters the class the participant intended.
#include <QWidget>

#include "sabci/protocol/session_ports.hpp"

class QLabel;
class QPushButton;
class QTableWidget;

namespace sabci::ui {

class VoteBars : public QWidget {
  Q_OBJECT
 public:
  explicit VoteBars(QWidget* parent = nullptr);
  void setDecision(const protocol::TrialDecision& d) {
    d_ = d;
    update();
  }

 protected:
  void paintEvent(QPaintEvent*) override;

 private:
  protocol::TrialDecision d_;
};

class DecisionsView : public QWidget {
  Q_OBJECT
 public:
  explicit DecisionsView(QWidget* parent = nullptr);
  void clear();
  void addDecision(const protocol::TrialDecision& d);
  void addAction(const protocol::ActionReport& a);
  // Shows the intent prompt for `trial` (the buttons answer it).
  void askIntent(int trial);
  bool asking() const { return asking_; }
  int rows() const;
  QString cell(int row, int column) const;

 signals:
  void intentGiven(const QString& cls);

 private:
  QTableWidget* table_;
  VoteBars* bars_;
  QWidget* prompt_;
  QLabel* prompt_label_;
  bool asking_ = false;
};

}  // namespace sabci::ui
