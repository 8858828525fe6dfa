#include "sabci/ui/participant_window.hpp"

#include <QEvent>
#include <QGuiApplication>
#include <QScreen>
#include <QSoundEffect>
#include <QTimer>
#include <QVBoxLayout>
#include <cmath>

namespace sabci::ui {

ParticipantWindow::ParticipantWindow(QWidget* parent)
    : QWidget(parent, Qt::Window), view_(new StimulusView(this)), beep_(new QSoundEffect(this)) {
  setWindowTitle(tr("sabci — participant"));
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(view_);
  resize(640, 480);
  beep_->setSource(QUrl("qrc:/sabci/sounds/beep.wav"));
  beep_->setVolume(0.8f);
  reset();
}

void ParticipantWindow::showOnScreen(int index) {
  const auto screens = QGuiApplication::screens();
  if (screens.size() > 1 && index >= 0 && index < screens.size()) {
    setScreen(screens[index]);
    setGeometry(screens[index]->geometry());
    showFullScreen();
  } else {
    QWidget::show();  // one screen: the experimenter's; a preview window, not full screen
  }
}

double ParticipantWindow::refreshHz() const {
  const QScreen* s = screen();
  const double hz = s ? s->refreshRate() : 60.0;
  return hz > 1 ? hz : 60.0;
}

void ParticipantWindow::reset() {
  ++generation_;
  pending_id_ = 0;
  view_->setCue(StimulusView::Cue::kBlack);
  view_->setAxis(QString());
}

void ParticipantWindow::present(const protocol::SessionEvent& e, double rate) {
  using Cue = StimulusView::Cue;
  if (e.type == EventType::kBaseline) {
    showCue(Cue::kBlack, e.id, e.onset_s, 0, rate);
  } else if (e.type == EventType::kCross) {
    showCue(Cue::kCross, e.id, e.onset_s, 0, rate);  // until the stimulus
  } else if (e.type == EventType::kBeep) {
    ++beeps_;
    if (rate > 0) beep_->play();
    emit statsChanged();
  } else if (e.type == EventType::kStimulus) {
    const Cue cue = !e.cue.cued()                       ? Cue::kImagine
                    : e.cue == MiClass::kLeftHand  ? Cue::kArrowLeft
                    : e.cue == MiClass::kRightHand ? Cue::kArrowRight
                                                   : Cue::kBlack;  // REST: the black screen
    showCue(cue, e.id, e.onset_s, e.duration_s, rate);
  } else if (e.type == EventType::kPause || e.type == EventType::kAbort) {
    showCue(Cue::kBlack, 0, e.onset_s, 0, rate);
  }
}

void ParticipantWindow::showCue(StimulusView::Cue cue, std::int64_t stamp_id, double onset_s, double duration_s,
                                double rate) {
  const std::uint64_t g = ++generation_;
  view_->setCue(cue);
  if (rate > 0 && stamp_id > 0) {
    pending_id_ = stamp_id;
    pending_onset_s_ = onset_s;
    pending_rate_ = rate;
    view_->update();  // a frame even when the cue is the one already shown
  }
  if (duration_s > 0 && rate > 0) {
    // back to black when the stimulus ends, unless another cue came first
    QTimer::singleShot(static_cast<int>(1000 * duration_s / rate), this, [this, g] {
      if (g == generation_) view_->setCue(StimulusView::Cue::kBlack);
    });
  }
}

bool ParticipantWindow::event(QEvent* e) {
  const bool handled = QWidget::event(e);
  // QWidget::event paints the dirty region and flushes the backing store on UpdateRequest: the
  // frame is now in the window system's hands.
  if (e->type() == QEvent::UpdateRequest && pending_id_ != 0) {
    const std::int64_t id = pending_id_;
    pending_id_ = 0;
    double latency_ms = 0;
    if (now_) {
      const double shown_s = now_();
      latency_ms = shown_s >= 0 ? 1000.0 * (shown_s - pending_onset_s_) / pending_rate_ : 0.0;  // wall ms
    }
    const double period_ms = 1000.0 / refreshHz();
    last_latency_ms_ = latency_ms;
    if (latency_ms > period_ms) dropped_ += static_cast<int>(std::floor(latency_ms / period_ms));
    ++stamped_;
    emit displayed(id, latency_ms);
    emit statsChanged();
  }
  return handled;
}

}  // namespace sabci::ui
