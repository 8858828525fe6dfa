#include "sabci/ui/camera_view.hpp"

#include <Eigen/LU>
#include <QHBoxLayout>
#include <QLabel>
#include <QPainter>
#include <QPushButton>
#include <QVBoxLayout>

#include "labels.hpp"

namespace sabci::ui {

namespace {

QColor itemColour(const QString& name) {
  if (name == "red") return {230, 30, 30};
  if (name == "green") return {0, 170, 60};
  return {40, 90, 255};
}

}  // namespace

CameraImage::CameraImage(Kind k, QWidget* parent) : QWidget(parent), kind_(k) {
  setMinimumSize(k == Kind::kRaw ? 320 : 240, 240);
}

void CameraImage::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  p.fillRect(rect(), QColor(30, 30, 30));
  const QImage& img = kind_ == Kind::kRaw ? snap_.raw : snap_.top;
  if (img.isNull()) {
    p.setPen(Qt::lightGray);
    p.drawText(rect(), Qt::AlignCenter,
               kind_ == Kind::kRaw ? tr("No camera: start a run that uses the robot") : tr("No top view"));
    return;
  }
  const double s = std::min(width() / double(img.width()), height() / double(img.height()));
  const QRectF target((width() - img.width() * s) / 2, (height() - img.height() * s) / 2, img.width() * s,
                      img.height() * s);
  p.drawImage(target, img);
  image_rect_ = target;
  labels_.clear();
  texts_.clear();
  auto at = [&](double u, double v) { return QPointF(target.left() + u * s, target.top() + v * s); };
  const auto& L = snap_.located;
  struct Item {
    QString name;
    const vision::ItemDetection* d;
  };
  const Item items[] = {{"disk", &L.disk}, {"red", &L.red}, {"green", &L.green}};
  QFont f = font();
  f.setBold(true);
  p.setFont(f);
  Labels labels(p, target);
  const QColor plate(0, 0, 0, 170);  // dark plates: legible on the white table and on a dark scene
  auto label = [&](const QPointF& c, double radius, const QString& text, const QColor& ink) {
    labels_.push_back(labels.draw(c, radius, text, ink, plate));
    texts_.push_back(text);
  };
  if (kind_ == Kind::kRaw) {
    for (const auto& [colour, m] : L.markers) {
      QPolygonF poly;
      for (const auto& c : m.corners_px) poly << at(c.x(), c.y());
      p.setPen(QPen(Qt::white, 2));
      p.drawPolygon(poly);
      const QPointF c = at(m.centroid_px.x(), m.centroid_px.y());
      p.setPen(QPen(Qt::black, 2));
      p.drawLine(c + QPointF(-5, 0), c + QPointF(5, 0));
      p.drawLine(c + QPointF(0, -5), c + QPointF(0, 5));
    }
    std::vector<std::pair<QPointF, QString>> item_labels;
    if (L.ok) {
      // items back into the image through the inverse homography (table mm -> image px)
      const Eigen::Matrix3d Hi = L.homography.inverse();
      for (const auto& it : items) {
        if (!it.d->found) continue;
        const Eigen::Vector3d q = Hi * Eigen::Vector3d(it.d->table_mm.x(), it.d->table_mm.y(), 1.0);
        const QPointF c = at(q.x() / q.z(), q.y() / q.z());
        p.setPen(QPen(itemColour(it.name).lighter(130), 2));
        p.drawEllipse(c, 9, 9);
        p.drawLine(c + QPointF(-4, 0), c + QPointF(4, 0));
        p.drawLine(c + QPointF(0, -4), c + QPointF(0, 4));
        item_labels.push_back({c, it.name});
      }
    }
    // the items first (they matter more), then the markers, each clear of the others
    for (const auto& [c, name] : item_labels) label(c, 10, name, itemColour(name).lighter(170));
    for (const auto& [colour, m] : L.markers)
      label(at(m.centroid_px.x(), m.centroid_px.y()), 8, QString::fromStdString(vision::colourName(colour)), Qt::white);
  } else {
    // robot-frame grid every 50 mm: x = u - 200, y = 400 - v; its numbers on plates (the table is white)
    p.setPen(QPen(QColor(120, 120, 120, 140), 1));
    for (int x = -200; x <= 200; x += 50) p.drawLine(at(x + 200, 0), at(x + 200, 400));
    for (int y = 0; y <= 400; y += 50) p.drawLine(at(0, 400 - y), at(400, 400 - y));
    p.setPen(QPen(QColor(255, 220, 0), 2));
    p.drawEllipse(at(200, 400), 5, 5);  // the robot's base
    for (const auto& it : items) {
      if (!it.d->found) continue;
      const QPointF c = at(it.d->table_mm.x(), it.d->table_mm.y());
      p.setPen(QPen(Qt::white, 2));
      p.drawEllipse(c, 20 * s, 20 * s);
      p.setPen(QPen(Qt::black, 1));
      p.drawEllipse(c, 20 * s + 1.5, 20 * s + 1.5);
    }
    for (const auto& it : items) {
      if (!it.d->found) continue;
      QString text = it.name;
      if (it.name.toStdString() == L.left_target) text += tr(" (left)");
      if (it.name.toStdString() == L.right_target) text += tr(" (right)");
      if (coordinates_)
        text += QString(" [%1, %2]").arg(it.d->robot_mm.x(), 0, 'f', 0).arg(it.d->robot_mm.y(), 0, 'f', 0);
      label(at(it.d->table_mm.x(), it.d->table_mm.y()), 20 * s, text, itemColour(it.name).lighter(170));
    }
    if (coordinates_) {
      QFont g = font();
      g.setPointSizeF(std::max(6.0, g.pointSizeF() - 2));
      p.setFont(g);
      for (int x = -200; x <= 200; x += 100) label(at(x + 200, 392), 0, QString::number(x), Qt::white);
      for (int y = 100; y <= 300; y += 100) label(at(8, 400 - y), 0, QString::number(y), Qt::white);
    }
  }
}

CameraView::CameraView(QWidget* parent)
    : QWidget(parent),
      raw_(new CameraImage(CameraImage::Kind::kRaw)),
      top_(new CameraImage(CameraImage::Kind::kTop)),
      status_(new QLabel(tr("Camera idle"))),
      calibrate_(new QPushButton(tr("Colour calibration…"))) {
  auto* v = new QVBoxLayout(this);
  v->setContentsMargins(0, 0, 0, 0);
  auto* h = new QHBoxLayout;
  h->addWidget(raw_, 4);
  h->addWidget(top_, 3);
  v->addLayout(h, 1);
  auto* bottom = new QHBoxLayout;
  status_->setWordWrap(true);
  bottom->addWidget(status_, 1);
  bottom->addWidget(calibrate_);
  v->addLayout(bottom);
  connect(calibrate_, &QPushButton::clicked, this, &CameraView::calibrateRequested);
}

void CameraView::showSnapshot(const CameraSnapshot& s) {
  last_ = s;
  ++count_;
  raw_->setSnapshot(s);
  top_->setSnapshot(s);
  status_->setText(statusText());
}

QString CameraView::statusText() const {
  const auto& L = last_.located;
  if (last_.raw.isNull()) return tr("Camera idle");
  QString t = tr("%1 fps, %2 of 4 markers").arg(last_.fps, 0, 'f', 1).arg(L.markers.size());
  if (L.ok)
    t += tr(", homography residual %1 px%2").arg(L.reprojection_error_px, 0, 'f', 2).arg(L.stale ? tr(" (stale)") : "");
  else
    t += tr(", %1").arg(QString::fromStdString(L.error));
  return t;
}

}  // namespace sabci::ui
