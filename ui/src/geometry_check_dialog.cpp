#include "sabci/ui/geometry_check_dialog.hpp"

#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QStringList>
#include <QTableWidget>
#include <QVBoxLayout>

#include "sabci/station/station.hpp"
#include "sabci/time/clock.hpp"

namespace sabci::ui {

namespace {
QString xyz(const Eigen::Vector3d& v) { return QString("%1, %2, %3").arg(v.x(), 0, 'f', 1).arg(v.y(), 0, 'f', 1).arg(v.z(), 0, 'f', 1); }
}  // namespace

GeometryCheckDialog::GeometryCheckDialog(rig::Rig rig, QWidget* parent)
    : QDialog(parent),
      rig_(std::move(rig)),
      table_(new QTableWidget(0, kColumns)),
      status_(new QLabel),
      run_(new QPushButton(tr("Move the arm and check"))),
      stop_(new QPushButton(tr("Stop (hold the arm)"))) {
  setWindowTitle(tr("Arm geometry check"));
  auto* v = new QVBoxLayout(this);
  auto* intro = new QLabel(tr("The arm moves to home, the paper's target 20 mm above the table and the table corners it "
                              "reaches. Clear the table. At each pose measure the tool point (mm, robot frame: origin "
                              "on J0's axis, y ahead, z up; the table at z = -49) and type it in <i>measured</i>: a "
                              "difference of more than a few mm means the URDF's lengths are not this arm's "
                              "(HACKING.md, Measuring the arm)."));
  intro->setWordWrap(true);
  v->addWidget(intro);
  table_->setHorizontalHeaderLabels({tr("pose"), tr("target mm"), tr("predicted mm (FK of the read-back angles)"),
                                     tr("tracking mm"), tr("measured mm"), tr("difference mm")});
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  v->addWidget(table_, 1);
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(status_, 1);
  buttons->addWidget(run_);
  buttons->addWidget(stop_);
  v->addLayout(buttons);
  stop_->setEnabled(false);
  status_->setText(tr("Rig %1, arm %2").arg(QString::fromStdString(rig_.name), QString::fromStdString(rig_.urdf.string())));
  connect(run_, &QPushButton::clicked, this, &GeometryCheckDialog::start);
  connect(stop_, &QPushButton::clicked, this, &GeometryCheckDialog::stop);
  connect(table_, &QTableWidget::cellChanged, this, [this](int row, int col) {
    if (!updating_ && col == kMeasured) updateDifference(row);
  });
  resize(900, 380);
}

GeometryCheckDialog::~GeometryCheckDialog() {
  stop();
  if (worker_.joinable()) worker_.join();
}

void GeometryCheckDialog::start() {
  if (worker_.joinable()) {
    if (stop_->isEnabled()) return;  // running
    worker_.join();
  }
  run_->setEnabled(false);
  stop_->setEnabled(true);
  status_->setText(tr("Opening the rig's arm and moving…"));
  worker_ = std::thread([this] {
    Result<std::vector<robot::GeometryReading>> r = std::vector<robot::GeometryReading>{};
    try {
      time::SystemClock clock;
      station::StationOptions o;
      o.need_robot = true;
      auto st = station::Station::open(rig_, clock, o);
      if (!st) {
        r = st.error();
      } else {
        const kinematics::CgaIk ik((*st)->model());
        arm_.store(&(*st)->arm());
        r = robot::checkGeometry((*st)->arm(), ik, robot::geometryPoses(ik));
        arm_.store(nullptr);
      }
    } catch (const std::exception& e) {  // a bad file the rig names
      arm_.store(nullptr);
      r = makeError(ErrorCode::kBadInput, e.what());
    }
    QMetaObject::invokeMethod(this, [this, r] { show(r); }, Qt::QueuedConnection);
  });
}

void GeometryCheckDialog::stop() {
  if (robot::Arm* a = arm_.load()) a->requestStop();
}

void GeometryCheckDialog::show(const Result<std::vector<robot::GeometryReading>>& r) {
  run_->setEnabled(true);
  stop_->setEnabled(false);
  if (!r) {
    status_->setText(tr("Not checked: %1 (the arm is held)").arg(QString::fromStdString(r.error().message)));
    emit checked(false);
    return;
  }
  readings_ = *r;
  updating_ = true;
  table_->setRowCount(static_cast<int>(readings_.size()));
  for (int i = 0; i < static_cast<int>(readings_.size()); ++i) {
    const auto& g = readings_[static_cast<std::size_t>(i)];
    const QString cells[] = {QString::fromStdString(g.pose.name), xyz(g.pose.target_mm), xyz(g.predicted_mm),
                             QString::number(g.tracking_mm, 'f', 1)};
    for (int c = 0; c < 4; ++c) {
      auto* item = new QTableWidgetItem(cells[c]);
      item->setFlags(item->flags() & ~Qt::ItemIsEditable);
      table_->setItem(i, c, item);
    }
    table_->setItem(i, kMeasured, new QTableWidgetItem);
    auto* diff = new QTableWidgetItem;
    diff->setFlags(diff->flags() & ~Qt::ItemIsEditable);
    table_->setItem(i, kDifference, diff);
  }
  updating_ = false;
  status_->setText(tr("%1 poses visited, the arm is home. Measure each pose (repeat the check to revisit).").arg(readings_.size()));
  emit checked(true);
}

void GeometryCheckDialog::updateDifference(int row) {
  if (row < 0 || row >= static_cast<int>(readings_.size())) return;
  const QStringList parts = table_->item(row, kMeasured)->text().split(',', Qt::SkipEmptyParts);
  QString text;
  if (parts.size() == 3) {
    Eigen::Vector3d m;
    bool ok = true;
    for (int k = 0; k < 3 && ok; ++k) m(k) = parts[k].trimmed().toDouble(&ok);
    if (ok) text = QString::number((m - readings_[static_cast<std::size_t>(row)].predicted_mm).norm(), 'f', 1);
    else text = tr("x, y, z in mm");
  } else if (!parts.isEmpty()) {
    text = tr("x, y, z in mm");
  }
  updating_ = true;
  table_->item(row, kDifference)->setText(text);
  updating_ = false;
}

void GeometryCheckDialog::setMeasured(int row, const QString& v) {
  if (auto* i = table_->item(row, kMeasured)) i->setText(v);
}

QString GeometryCheckDialog::status() const { return status_->text(); }
int GeometryCheckDialog::rows() const { return table_->rowCount(); }
QString GeometryCheckDialog::cell(int row, int column) const {
  const auto* i = table_->item(row, column);
  return i ? i->text() : QString();
}

}  // namespace sabci::ui
