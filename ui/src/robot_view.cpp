#include "sabci/ui/robot_view.hpp"

#include <QHeaderView>
#include <QLabel>
#include <QPainter>
#include <QTableWidget>
#include <QVBoxLayout>
#include <cmath>

#include "labels.hpp"
#include "sabci/robot/protocol1.hpp"

namespace sabci::ui {

ArmDrawing::ArmDrawing(QWidget* parent) : QWidget(parent) { setMinimumSize(300, 200); }  // fits a 1366 x 768 laptop's view column

void ArmDrawing::setModel(std::shared_ptr<const kinematics::ArmModel> m) {
  model_ = std::move(m);
  trace_.clear();
  if (model_) q_ = model_->toUrdf(model_->toTable2({0, 0, 0}));
  update();
}

void ArmDrawing::setJoints(const kinematics::ArmAngles& q) {
  q_ = q;
  if (model_) {
    trace_.push_back(model_->effector(q_));
    while (trace_.size() > 400) trace_.pop_front();
  }
  update();
}

Eigen::Vector3d ArmDrawing::effector() const { return model_ ? model_->effector(q_) : Eigen::Vector3d::Zero(); }

void ArmDrawing::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  p.fillRect(rect(), Qt::white);
  labels_.clear();
  texts_.clear();
  boxes_.clear();
  const int axis_w = axis_panel_ ? 110 : 0;
  const double w = (width() - axis_w) / 2.0, h = height();
  // the current axis, large
  if (axis_panel_) {
    QFont f = font();
    f.setPixelSize(60);
    f.setBold(true);
    p.setFont(f);
    p.setPen(axis_.isEmpty() ? QColor(210, 210, 210) : QColor(20, 90, 170));
    p.drawText(QRectF(width() - axis_w, 10, axis_w, 80), Qt::AlignCenter, axis_.isEmpty() ? "-" : axis_.toUpper());
    f.setPixelSize(11);
    f.setBold(false);
    p.setFont(f);
    p.setPen(Qt::darkGray);
    p.drawText(QRectF(width() - axis_w, 88, axis_w, 16), Qt::AlignCenter, tr("current axis"));
    if (stopped_) {
      p.setPen(QColor(200, 0, 0));
      f.setBold(true);
      f.setPixelSize(14);
      p.setFont(f);
      p.drawText(QRectF(width() - axis_w, 110, axis_w, 40), Qt::AlignCenter, tr("E-STOP"));
    }
  }
  if (!model_) {
    p.setPen(Qt::gray);
    p.drawText(rect(), Qt::AlignCenter, tr("No arm: start a run that uses the robot"));
    return;
  }
  const auto& g = model_->cga();
  const double reach = g.la_mm + g.l3_mm + g.l4_mm;
  const auto frames = model_->frames(q_);
  std::vector<Eigen::Vector3d> pts;
  pts.push_back(Eigen::Vector3d::Zero());
  for (const auto& f : frames) pts.push_back(f.translation());
  const Eigen::Vector3d e = model_->effector(q_);

  // view k: 0 top (x right, y up), 1 side (y right, z up)
  for (int k = 0; k < 2; ++k) {
    const QRectF box(k * w + 8, 22, w - 16, h - 30);
    boxes_.push_back(box);
    p.setPen(QColor(200, 200, 200));
    p.drawRect(box);
    p.setPen(Qt::black);
    p.drawText(QPointF(box.left(), 16), k == 0 ? tr("top view (x, y) mm") : tr("side view (y, z) mm"));
    // equal scale on both axes; the bounds (top: x, y; side: y, z) centred in the box
    const double h0 = k == 0 ? -reach : -0.45 * reach, h1 = reach;
    const double v0 = k == 0 ? -60.0 : -90.0, v1 = k == 0 ? reach : reach + 60.0;
    const double s = std::min(box.width() / (h1 - h0), box.height() / (v1 - v0));
    const QPointF origin(box.center().x() - (h0 + h1) / 2 * s, box.center().y() + (v0 + v1) / 2 * s);
    auto map = [&](const Eigen::Vector3d& v) {
      return k == 0 ? QPointF(origin.x() + v.x() * s, origin.y() - v.y() * s)
                    : QPointF(origin.x() + v.y() * s, origin.y() - v.z() * s);
    };
    p.save();
    p.setClipRect(box);
    // workspace: the reach about the base axis (top) / about the shoulder (side); the table
    p.setPen(QPen(QColor(170, 200, 170), 1, Qt::DashLine));
    if (k == 0) {
      p.drawEllipse(origin, reach * s, reach * s);
      p.setPen(QColor(235, 235, 235));
      for (int gx = -300; gx <= 300; gx += 50) p.drawLine(map({double(gx), -50, 0}), map({double(gx), 400, 0}));
      for (int gy = -50; gy <= 400; gy += 50) p.drawLine(map({-300, double(gy), 0}), map({300, double(gy), 0}));
    } else {
      const QPointF shoulder = map(pts.size() > 3 ? pts[3] : Eigen::Vector3d(0, g.la_mm, g.lb_mm));
      p.drawEllipse(shoulder, (g.l3_mm + g.l4_mm) * s, (g.l3_mm + g.l4_mm) * s);
      p.setPen(QPen(QColor(140, 110, 80), 2));
      const double table_z = -49.0;
      p.drawLine(map({0, -100, table_z}), map({0, 500, table_z}));
    }
    // items the camera found (on the table)
    for (const auto& [name, xy] : items_) {
      const QPointF c = map({xy.x(), xy.y(), -49.0});
      const QColor col = name == "red"     ? QColor(220, 40, 40)
                         : name == "green" ? QColor(40, 160, 60)
                                           : QColor(30, 60, 200);
      p.setPen(col);
      p.setBrush(QColor(col.red(), col.green(), col.blue(), 90));
      p.drawEllipse(c, 20 * s, k == 0 ? 20 * s : 3);
      p.setBrush(Qt::NoBrush);
    }
    // the effector's trace, home and target
    p.setPen(QPen(QColor(120, 160, 230), 1));
    for (std::size_t i = 1; i < trace_.size(); ++i) p.drawLine(map(trace_[i - 1]), map(trace_[i]));
    p.setPen(QPen(Qt::darkGray, 1));
    const QPointF hm = map(home_);
    p.drawLine(hm + QPointF(-5, -5), hm + QPointF(5, 5));
    p.drawLine(hm + QPointF(-5, 5), hm + QPointF(5, -5));
    if (target_) {
      const QPointF t = map(*target_);
      p.setPen(QPen(QColor(230, 120, 0), 2));
      p.drawEllipse(t, 8, 8);
      p.drawLine(t + QPointF(-12, 0), t + QPointF(12, 0));
      p.drawLine(t + QPointF(0, -12), t + QPointF(0, 12));
    }
    // the arm
    p.setPen(QPen(QColor(60, 60, 60), 5, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
    for (std::size_t i = 1; i < pts.size(); ++i) p.drawLine(map(pts[i - 1]), map(pts[i]));
    p.setPen(Qt::NoPen);
    p.setBrush(QColor(90, 90, 90));
    for (const auto& v : pts) p.drawEllipse(map(v), 4, 4);
    p.setBrush(stopped_ ? QColor(220, 0, 0) : QColor(20, 110, 220));
    p.drawEllipse(map(e), 6, 6);
    p.setBrush(Qt::NoBrush);
    // the items' names, clear of each other, of the effector's position and of the box's edge, on light plates
    Labels labels(p, box.adjusted(2, 2, -2, -2));
    // the effector's position: one decimal where it fits the box, else whole millimetres
    QString e_text = QString("E = [%1, %2, %3] mm").arg(e.x(), 0, 'f', 1).arg(e.y(), 0, 'f', 1).arg(e.z(), 0, 'f', 1);
    if (QFontMetricsF(p.font()).horizontalAdvance(e_text) > box.width() - 8)
      e_text = QString("E [%1, %2, %3] mm").arg(e.x(), 0, 'f', 0).arg(e.y(), 0, 'f', 0).arg(e.z(), 0, 'f', 0);
    const QFontMetricsF fm(p.font());
    const QRectF e_rect(box.left() + 4, box.bottom() - 4 - fm.ascent(), fm.horizontalAdvance(e_text), fm.height());
    if (coordinates_) labels.reserve(e_rect);
    for (const auto& [name, xy] : items_) {
      const QPointF c = map({xy.x(), xy.y(), -49.0});
      const QColor col = name == "red" ? QColor(170, 20, 20) : name == "green" ? QColor(20, 120, 40) : QColor(20, 40, 160);
      labels_.push_back(labels.draw(c, k == 0 ? 20 * s : 4, name, col, QColor(255, 255, 255, 210)));
      texts_.push_back(name);
    }
    p.restore();
    if (coordinates_) {
      p.setPen(Qt::black);
      labels_.push_back(e_rect);
      texts_.push_back(e_text);
      p.drawText(QPointF(box.left() + 4, box.bottom() - 4), e_text);
    }
  }
}

RobotView::RobotView(QWidget* parent)
    : QWidget(parent), drawing_(new ArmDrawing), servos_(new QTableWidget(9, 0)), counters_(new QLabel) {
  auto* v = new QVBoxLayout(this);
  v->setContentsMargins(0, 0, 0, 0);
  v->addWidget(drawing_, 3);
  // one column per servo, one row per figure: five servos fit a laptop's view column (ten figures
  // side by side did not)
  servos_->setVerticalHeaderLabels({tr("joint"), tr("position"), tr("goal"), tr("load %"), tr("temp °C"), tr("voltage V"),
                                    tr("torque"), tr("moving"), tr("errors")});
  const QStringList full{tr("joint"), tr("present position (0-1023)"), tr("goal position (0-1023)"),
                         tr("present load, % of the maximum"), tr("temperature, °C"), tr("voltage, V"),
                         tr("torque enabled"), tr("moving"), tr("error bits of the last status packet")};
  for (int r = 0; r < full.size(); ++r) servos_->verticalHeaderItem(r)->setToolTip(full[r]);
  servos_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  servos_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  servos_->horizontalHeader()->setMinimumSectionSize(36);
  servos_->verticalHeader()->setDefaultSectionSize(18);
  servos_->verticalHeader()->setSectionResizeMode(QHeaderView::Fixed);
  servos_->setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  servos_->horizontalHeader()->setFixedHeight(servos_->fontMetrics().height() + 8);
  servos_->setFixedHeight(servos_->horizontalHeader()->height() + 9 * 18 + 2 * servos_->frameWidth() + 2);
  v->addWidget(servos_);
  counters_->setWordWrap(true);
  v->addWidget(counters_);
}

void RobotView::showServos(const std::vector<robot::ServoState>& states, const robot::BusCounters& c, bool stop) {
  if (servos_->columnCount() != static_cast<int>(states.size())) {
    servos_->setColumnCount(static_cast<int>(states.size()));
    QStringList ids;
    for (const auto& s : states) ids << tr("ID %1").arg(s.id);
    servos_->setHorizontalHeaderLabels(ids);
  }
  for (int col = 0; col < static_cast<int>(states.size()); ++col) {
    const auto& s = states[static_cast<std::size_t>(col)];
    const QString errors = QString::fromStdString(robot::protocol1::describeErrors(s.error));
    const QStringList cells{QString::fromStdString(s.joint),
                            QString::number(s.position),
                            QString::number(s.goal),
                            QString::number(s.load / 10.0, 'f', 1),
                            QString::number(s.temperature_c),
                            QString::number(s.voltage_dv / 10.0, 'f', 1),
                            s.torque ? tr("on") : tr("off"),
                            s.moving ? tr("yes") : tr("no"),
                            errors.isEmpty() ? tr("none") : errors};
    for (int row = 0; row < cells.size(); ++row) {
      QTableWidgetItem* item = servos_->item(row, col);
      if (!item) {
        item = new QTableWidgetItem;
        item->setTextAlignment(Qt::AlignCenter);
        servos_->setItem(row, col, item);
      }
      if (item->text() != cells[row]) {
        item->setText(cells[row]);
        item->setToolTip(cells[row]);
      }
      if (row == 8) item->setForeground(errors.isEmpty() ? QColor(0, 0, 0) : QColor(200, 0, 0));
    }
  }
  drawing_->setStopped(stop);
  counters_->setText(tr("Bus: %1 requests, %2 replies, %3 timeouts, %4 retries, %5 bad packets, %6 servo errors%7")
                         .arg(c.requests)
                         .arg(c.replies)
                         .arg(c.timeouts)
                         .arg(c.retries)
                         .arg(c.checksum_errors)
                         .arg(c.servo_errors)
                         .arg(stop ? tr(" — EMERGENCY STOP engaged") : QString()));
}

int RobotView::servoRows() const { return servos_->columnCount(); }

}  // namespace sabci::ui
