#include "sabci/ui/stimulus_view.hpp"

#include <QPainter>
#include <QPainterPath>

namespace sabci::ui {

StimulusView::StimulusView(QWidget* parent) : QWidget(parent) {
  setAttribute(Qt::WA_OpaquePaintEvent);
  setMinimumSize(320, 240);
}

void StimulusView::setCue(Cue cue) {
  if (cue == cue_) return;
  cue_ = cue;
  update();
}

void StimulusView::setAxis(const QString& axis) {
  if (axis == axis_) return;
  axis_ = axis;
  update();
}

void StimulusView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  p.fillRect(rect(), Qt::black);
  const QPointF c = rect().center();
  const double s = std::min(width(), height()) / 4.0;  // stimulus size: half the short side
  switch (cue_) {
    case Cue::kBlack:
      break;
    case Cue::kCross: {
      p.setPen(QPen(QColor(0, 200, 0), s / 6.0, Qt::SolidLine, Qt::FlatCap));
      p.drawLine(QPointF(c.x() - s, c.y()), QPointF(c.x() + s, c.y()));
      p.drawLine(QPointF(c.x(), c.y() - s), QPointF(c.x(), c.y() + s));
      break;
    }
    case Cue::kArrowLeft:
    case Cue::kArrowRight: {
      const double dir = cue_ == Cue::kArrowRight ? 1.0 : -1.0;
      QPainterPath arrow;
      arrow.moveTo(c.x() - dir * s, c.y() - s / 6);
      arrow.lineTo(c.x() + dir * s * 0.2, c.y() - s / 6);
      arrow.lineTo(c.x() + dir * s * 0.2, c.y() - s / 2);
      arrow.lineTo(c.x() + dir * s, c.y());
      arrow.lineTo(c.x() + dir * s * 0.2, c.y() + s / 2);
      arrow.lineTo(c.x() + dir * s * 0.2, c.y() + s / 6);
      arrow.lineTo(c.x() - dir * s, c.y() + s / 6);
      arrow.closeSubpath();
      p.fillPath(arrow, QColor(220, 0, 0));
      break;
    }
    case Cue::kImagine: {
      QFont f = font();
      f.setPixelSize(static_cast<int>(s / 2));
      f.setBold(true);
      p.setFont(f);
      p.setPen(Qt::white);
      p.drawText(rect(), Qt::AlignCenter, tr("Imagine"));
      break;
    }
  }
  if (!axis_.isEmpty()) {
    // the current axis, small and grey at the top so it does not compete with the cue
    QFont f = font();
    f.setPixelSize(std::max(12, static_cast<int>(s / 5)));
    p.setFont(f);
    p.setPen(QColor(150, 150, 150));
    p.drawText(QRectF(0, s / 8, width(), s / 3), Qt::AlignHCenter | Qt::AlignTop, tr("axis %1").arg(axis_.toUpper()));
  }
}

}  // namespace sabci::ui
