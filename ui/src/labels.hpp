#pragma once
// Labels for the drawn views (camera, top view, robot): each placed beside its anchor where it
// stays inside the picture and clear of the labels placed before it (right, left, above, below,
// then the diagonals; failing all, the least overlapping one moved inside), on a plate of its own
// so that it reads on a white table as on a dark camera image.
#include <QColor>
#include <algorithm>
#include <QFontMetricsF>
#include <QPainter>
#include <QRectF>
#include <QString>
#include <optional>
#include <vector>

namespace sabci::ui {

class Labels {
 public:
  // `bounds`: what the labels must stay inside (the image shown, the view's box).
  Labels(QPainter& p, const QRectF& bounds) : p_(p), bounds_(bounds) {}

  // Places `text` beside a mark of `radius` px at `anchor` and draws it: `ink` on a plate of `plate`.
  QRectF draw(const QPointF& anchor, double radius, const QString& text, const QColor& ink, const QColor& plate) {
    const QRectF r = place(anchor, radius, text);
    p_.save();
    p_.setPen(Qt::NoPen);
    p_.setBrush(plate);
    p_.drawRoundedRect(r, 3, 3);
    p_.setPen(ink);
    p_.drawText(r, Qt::AlignCenter, text);
    p_.restore();
    return r;
  }

  // Where `text` goes (kept for the labels after it), without drawing.
  QRectF place(const QPointF& anchor, double radius, const QString& text) {
    const QFontMetricsF fm(p_.font());
    const QSizeF size(fm.horizontalAdvance(text) + 2 * kPad, fm.height() + 2 * kPad);
    // beside the mark first, then further out ring by ring (a crowded corner pushes labels away)
    std::optional<QRectF> best;
    double best_cost = 1e300;
    for (int ring = 0; ring < 6 && best_cost > 0; ++ring) {
      const double gap = radius + 3 + ring * (size.height() + 2), d = gap * 0.7;
      const QPointF c = anchor;
      const QRectF candidates[] = {
          {QPointF(c.x() + gap, c.y() - size.height() / 2), size},                 // right
          {QPointF(c.x() - gap - size.width(), c.y() - size.height() / 2), size},  // left
          {QPointF(c.x() - size.width() / 2, c.y() - gap - size.height()), size},  // above
          {QPointF(c.x() - size.width() / 2, c.y() + gap), size},                  // below
          {QPointF(c.x() + d, c.y() - d - size.height()), size},                   // the diagonals
          {QPointF(c.x() - d - size.width(), c.y() - d - size.height()), size},
          {QPointF(c.x() + d, c.y() + d), size},
          {QPointF(c.x() - d - size.width(), c.y() + d), size},
      };
      for (const QRectF& r : candidates) {
        const QRectF inside = r & bounds_;
        double cost = r.width() * r.height() - inside.width() * inside.height();  // area outside the picture
        for (const QRectF& o : placed_) {
          const QRectF x = r & o;
          cost += x.width() * x.height();
        }
        cost += ring;  // nearer is better when both are free of others
        if (cost < best_cost) best_cost = cost, best = r;
        if (cost <= ring) {
          best_cost = 0;
          break;
        }
      }
    }
    QRectF r = *best;
    // inside the picture at least, if no place was free
    r.moveLeft(std::clamp(r.left(), bounds_.left(), std::max(bounds_.left(), bounds_.right() - r.width())));
    r.moveTop(std::clamp(r.top(), bounds_.top(), std::max(bounds_.top(), bounds_.bottom() - r.height())));
    placed_.push_back(r);
    return r;
  }

  // An area labels keep clear of (a text drawn otherwise, a legend).
  void reserve(const QRectF& r) { placed_.push_back(r); }
  const std::vector<QRectF>& placed() const { return placed_; }

 private:
  static constexpr double kPad = 2;
  QPainter& p_;
  QRectF bounds_;
  std::vector<QRectF> placed_;
};

}  // namespace sabci::ui
