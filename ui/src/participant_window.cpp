#include "sabci/ui/participant_window.hpp"

#include <QEvent>
#include <QGuiApplication>
#include <QHBoxLayout>
#include <QPainter>
#include <QScreen>
#include <QSoundEffect>
#include <QTimer>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "sabci/ui/camera_view.hpp"
#include "sabci/ui/robot_view.hpp"

namespace sabci::ui {

AxisView::AxisView(QWidget* parent) : QWidget(parent) {
  setAttribute(Qt::WA_OpaquePaintEvent);
  setMinimumSize(160, 90);
}

void AxisView::setAxis(const QString& axis) {
  if (axis == axis_) return;
  axis_ = axis;
  update();
}

void AxisView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  p.fillRect(rect(), Qt::black);
  QFont f = font();
  f.setPixelSize(std::max(12, height() / 8));
  p.setFont(f);
  p.setPen(QColor(170, 170, 170));
  p.drawText(QRectF(0, height() * 0.06, width(), height() * 0.2), Qt::AlignCenter, tr("axis"));
  f.setPixelSize(std::max(16, static_cast<int>(height() * 0.5)));
  f.setBold(true);
  p.setFont(f);
  p.setPen(axis_.isEmpty() ? QColor(80, 80, 80) : QColor(90, 170, 255));
  p.drawText(QRectF(0, height() * 0.25, width(), height() * 0.7), Qt::AlignCenter,
             axis_.isEmpty() ? QStringLiteral("-") : axis_.toUpper());
}

ParticipantWindow::ParticipantWindow(QWidget* parent)
    : QWidget(parent, Qt::Window),
      view_(new StimulusView(this)),
      axis_(new AxisView),
      arm_(new ArmDrawing),
      robot_camera_(new CameraImage(CameraImage::Kind::kRaw)),
      warped_(new CameraImage(CameraImage::Kind::kTop)),
      side_(new QWidget),
      beep_(new QSoundEffect(this)) {
  setWindowTitle(tr("sabci — participant"));
  setAutoFillBackground(true);
  QPalette pal = palette();
  pal.setColor(QPalette::Window, Qt::black);
  setPalette(pal);
  auto* layout = new QHBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(6);
  layout->addWidget(view_, 1);
  auto* col = new QVBoxLayout(side_);
  col->setContentsMargins(0, 0, 0, 0);
  col->setSpacing(6);
  arm_->setAxisPanel(false);  // the axis has its own pane
  setCoordinates(false);      // the scene, not numbers, unless the protocol asks
  arm_->setMinimumSize(240, 160);
  robot_camera_->setMinimumSize(200, 150);
  warped_->setMinimumSize(200, 200);
  col->addWidget(axis_, 1);
  col->addWidget(arm_, 3);
  col->addWidget(robot_camera_, 3);
  col->addWidget(warped_, 1);
  layout->addWidget(side_, 1);
  resize(1024, 576);
  beep_->setSource(QUrl("qrc:/sabci/sounds/beep.wav"));
  beep_->setVolume(0.8f);
  reset();
}

void ParticipantWindow::setCoordinates(bool on) {
  arm_->setCoordinates(on);
  robot_camera_->setCoordinates(on);
  warped_->setCoordinates(on);
}

void ParticipantWindow::setPanes(const std::vector<protocol::ParticipantPane>& panes, bool robot_from_camera) {
  using P = protocol::ParticipantPane;
  panes_ = panes.empty() ? std::vector<P>{P::kStimulus} : panes;
  robot_from_camera_ = robot_from_camera;
  auto has = [&](P p) { return std::find(panes_.begin(), panes_.end(), p) != panes_.end(); };
  axis_->setVisible(has(P::kAxis));
  arm_->setVisible(has(P::kRobot) && !robot_from_camera);
  robot_camera_->setVisible(has(P::kRobot) && robot_from_camera);
  warped_->setVisible(has(P::kCamera));
  side_->setVisible(panes_.size() > 1);
  layout()->activate();
  setAxis(axis_->axis().isEmpty() ? view_->axis() : axis_->axis());
}

void ParticipantWindow::setAxis(const QString& axis) {
  const bool pane = std::find(panes_.begin(), panes_.end(), protocol::ParticipantPane::kAxis) != panes_.end();
  axis_->setAxis(axis);
  view_->setAxis(pane ? QString() : axis);  // one place shows it
}

void ParticipantWindow::showSnapshot(const CameraSnapshot& s) {
  if (robot_camera_->isVisible()) robot_camera_->setSnapshot(s);
  if (warped_->isVisible()) warped_->setSnapshot(s);
}

QImage ParticipantWindow::thumbnail(int width) const {
  const QSize full = size();
  if (full.isEmpty() || width <= 0) return {};
  const int height = std::max(1, full.height() * width / full.width());
  QImage img(width, height, QImage::Format_RGB32);
  img.fill(Qt::black);
  QPainter p(&img);
  p.scale(double(width) / full.width(), double(height) / full.height());
  const_cast<ParticipantWindow*>(this)->render(&p, QPoint(), QRegion(), QWidget::DrawChildren);
  return img;
}

void ParticipantWindow::showOnScreen(int index) {
  const auto screens = QGuiApplication::screens();
  if (screens.size() > 1 && index >= 0 && index < screens.size()) {
    setScreen(screens[index]);
    setGeometry(screens[index]->geometry());
    showFullScreen();
  } else {
    // One screen, the experimenter's: a preview window, not full screen, in the top right
    // corner (over the views, never over the set-up, run controls and stop on the left).
    const QScreen* s = screens.isEmpty() ? nullptr : screens.front();
    if (s) {
      const QRect a = s->availableGeometry();
      const int w = std::min(a.width(), std::max(640, a.width() / 2)), h = std::min(a.height(), std::max(400, a.height() / 2));
      resize(w, h);
      move(a.right() - w + 1, a.top());
    }
    QWidget::show();
  }
}

double ParticipantWindow::refreshHz() const {
  const QScreen* s = screen();
  const double hz = s ? s->refreshRate() : 60.0;
  return hz > 1 ? hz : 60.0;
}

void ParticipantWindow::setPhotodiodePatch(const std::optional<rig::PhotodiodePatch>& patch) {
  patch_spec_ = patch;
  if (!patch) {
    if (patch_) patch_->hide();
    return;
  }
  if (!patch_) {
    patch_ = new QWidget(this);
    patch_->setObjectName("photodiodePatch");
    patch_->setAutoFillBackground(true);
  }
  lightPatch(false);
  placePatch();
  patch_->show();
  patch_->raise();
}

void ParticipantWindow::placePatch() {
  if (!patch_ || !patch_spec_) return;
  const int s = patch_spec_->size_px;
  const bool right = patch_spec_->corner == rig::Corner::kTopRight || patch_spec_->corner == rig::Corner::kBottomRight;
  const bool bottom = patch_spec_->corner == rig::Corner::kBottomLeft || patch_spec_->corner == rig::Corner::kBottomRight;
  patch_->setGeometry(right ? width() - s : 0, bottom ? height() - s : 0, s, s);
  patch_->raise();
}

void ParticipantWindow::lightPatch(bool on) {
  patch_lit_ = on;
  if (!patch_) return;
  QPalette pal = patch_->palette();
  pal.setColor(QPalette::Window, on ? Qt::white : Qt::black);
  patch_->setPalette(pal);
  patch_->update();
}

void ParticipantWindow::resizeEvent(QResizeEvent* e) {
  QWidget::resizeEvent(e);
  placePatch();
}

void ParticipantWindow::reset() {
  ++generation_;
  pending_id_ = 0;
  lightPatch(false);
  view_->setCue(StimulusView::Cue::kBlack);
  setAxis(QString());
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
    if (patch_spec_ && patch_) {  // white on this frame (flushed with the cue), black after its frames
      lightPatch(true);
      const std::uint64_t g = ++patch_generation_;
      const int ms = static_cast<int>(std::ceil(1000.0 * patch_spec_->frames / refreshHz()));
      QTimer::singleShot(std::max(ms, 1), this, [this, g] {
        if (g == patch_generation_) lightPatch(false);
      });
    }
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
