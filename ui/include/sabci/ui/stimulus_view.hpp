#pragma once
// What the participant sees (paper sections 3.1-3.5, Figure 9): a black screen, the green
// fixation cross, a red arrow to the left or right, or the word "Imagine".
#include <QWidget>

namespace sabci::ui {

class StimulusView : public QWidget {
  Q_OBJECT
 public:
  enum class Cue { kBlack, kCross, kArrowLeft, kArrowRight, kImagine };
  explicit StimulusView(QWidget* parent = nullptr);
  Cue cue() const { return cue_; }
  void setCue(Cue cue);
  // Process-control runs: the axis the effector moves along, drawn at the top as in Figure 9
  // ("x", "y", "z"; empty: none).
  void setAxis(const QString& axis);
  QString axis() const { return axis_; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  Cue cue_ = Cue::kCross;
  QString axis_;
};

}  // namespace sabci::ui
