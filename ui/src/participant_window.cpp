#include "sabci/ui/participant_window.hpp"

#include <QGuiApplication>
#include <QScreen>
#include <QVBoxLayout>

namespace sabci::ui {

ParticipantWindow::ParticipantWindow(QWidget* parent) : QWidget(parent, Qt::Window), view_(new StimulusView(this)) {
  setWindowTitle(tr("sabci — participant"));
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(view_);
  resize(640, 480);
}

void ParticipantWindow::showOnScreen(int index) {
  const auto screens = QGuiApplication::screens();
  if (screens.size() > 1 && index >= 0 && index < screens.size()) {
    setScreen(screens[index]);
    setGeometry(screens[index]->geometry());
    showFullScreen();
  } else {
    show();  // one screen: the experimenter's; a preview window, not full screen
  }
}

}  // namespace sabci::ui
