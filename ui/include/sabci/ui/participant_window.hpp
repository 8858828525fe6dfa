#pragma once
// The participant's stimulus window: its own top-level window, full screen on the screen the
// rig names when that screen exists, else a window beside the experimenter's.
#include <QWidget>

#include "sabci/ui/stimulus_view.hpp"

namespace sabci::ui {

class ParticipantWindow : public QWidget {
  Q_OBJECT
 public:
  explicit ParticipantWindow(QWidget* parent = nullptr);
  StimulusView* stimulus() const { return view_; }
  // Full screen on screen `index` if there is more than one screen, else a normal window.
  void showOnScreen(int index);

 private:
  StimulusView* view_;
};

}  // namespace sabci::ui
