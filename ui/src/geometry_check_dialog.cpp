#include "sabci/ui/geometry_check_dialog.hpp"

#include <QCheckBox>
#include <QHBoxLayout>
#include <QShortcut>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QStringList>
#include <QTableWidget>
#include <QVBoxLayout>

#include "job_worker.hpp"

namespace sabci::ui {

namespace {
QString xyz(const Eigen::Vector3d& v) { return QString("%1, %2, %3").arg(v.x(), 0, 'f', 1).arg(v.y(), 0, 'f', 1).arg(v.z(), 0, 'f', 1); }
}  // namespace

// Told on the job's thread; hands each reading to the GUI thread.
class GeometryCheckDialog::Observer final : public study::GeometryObserver {
 public:
  explicit Observer(GeometryCheckDialog* d) : d_(d) {}
  void onPose(const robot::GeometryReading& g, std::size_t index, std::size_t) override {
    QMetaObject::invokeMethod(d_, [d = d_, g, index] { d->addRow(g, static_cast<int>(index)); }, Qt::QueuedConnection);
  }

 private:
  GeometryCheckDialog* d_;
};

GeometryCheckDialog::GeometryCheckDialog(rig::Rig rig, std::shared_ptr<study::JobSlot> jobs, QWidget* parent)
    : QDialog(parent),
      rig_(std::move(rig)),
      table_(new QTableWidget(0, kColumns)),
      status_(new QLabel),
      run_(new QPushButton(tr("Move the arm and check"))),
      stop_(new QPushButton(tr("STOP (Esc / Space): hold the arm"))),
      next_(new QPushButton(tr("Next pose"))),
      step_(new QCheckBox(tr("Wait at each pose"))),
      jobs_(jobs ? std::move(jobs) : std::make_shared<study::JobSlot>()),
      observer_(std::make_unique<Observer>(this)) {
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
  status_->setWordWrap(true);
  v->addWidget(status_);
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(step_);
  buttons->addStretch(1);
  buttons->addWidget(run_);
  buttons->addWidget(next_);
  buttons->addWidget(stop_);
  v->addLayout(buttons);
  stop_->setEnabled(false);
  next_->setEnabled(false);
  stop_->setStyleSheet("QPushButton { background: #c62828; color: white; font-weight: bold; padding: 6px 12px; }"
                       "QPushButton:disabled { background: #d9a0a0; }");
  stop_->setFocusPolicy(Qt::NoFocus);
  step_->setToolTip(tr("The arm stays at each pose until Next pose: measure the tool point while it is there"));
  status_->setText(tr("Rig %1, arm %2").arg(QString::fromStdString(rig_.name), QString::fromStdString(rig_.urdf.string())));
  connect(run_, &QPushButton::clicked, this, &GeometryCheckDialog::start);
  connect(stop_, &QPushButton::clicked, this, &GeometryCheckDialog::stop);
  connect(next_, &QPushButton::clicked, this, &GeometryCheckDialog::nextPose);
  connect(table_, &QTableWidget::cellChanged, this, [this](int row, int col) {
    if (!updating_ && col == kMeasured) updateDifference(row);
  });
  // Space as the stop here too (Esc is reject()): a modal dialog blocks the main window's keys
  auto* space = new QShortcut(QKeySequence(Qt::Key_Space), this);
  space->setContext(Qt::WindowShortcut);
  connect(space, &QShortcut::activated, this, &GeometryCheckDialog::stop);
  resize(900, 420);
}

GeometryCheckDialog::~GeometryCheckDialog() {
  stop();
  if (worker_.joinable()) worker_.join();
  if (job_) jobs_->release(job_.get());
}

void GeometryCheckDialog::setStepByStep(bool on) { step_->setChecked(on); }

void GeometryCheckDialog::start() {
  if (job_) return;  // running
  if (worker_.joinable()) worker_.join();
  study::GeometryCheckConfig c;
  c.rig = rig_;
  c.step = step_->isChecked();
  std::shared_ptr<study::GeometryCheck> job;
  try {
    auto opened = study::GeometryCheck::open(c);  // plans every pose; no device yet
    if (!opened) {
      status_->setText(tr("Not checked: %1").arg(QString::fromStdString(opened.error().message)));
      emit checked(false);
      return;
    }
    job = std::move(*opened);
  } catch (const std::exception& e) {  // a bad file the rig names
    status_->setText(tr("Not checked: %1").arg(QString::fromStdString(e.what())));
    emit checked(false);
    return;
  }
  if (!jobs_->take(job)) {
    status_->setText(tr("Not checked: another job is going (%1)")
                         .arg(QString::fromUtf8(study::jobKindName(jobs_->current()->kind()))));
    emit checked(false);
    return;
  }
  job->addObserver(observer_.get());
  if (test_observer_) job->addObserver(test_observer_);
  job_ = job;
  readings_.clear();
  updating_ = true;
  table_->setRowCount(0);
  updating_ = false;
  run_->setEnabled(false);
  stop_->setEnabled(true);
  step_->setEnabled(false);
  status_->setText(tr("Opening the rig's arm and moving…"));
  worker_ = startOnWorker<std::vector<robot::GeometryReading>>(
      this, job, [this](const Result<std::vector<robot::GeometryReading>>& r) { showResult(r); },
      [](study::GeometryCheck& j) { j.emergencyStop(); });
}

void GeometryCheckDialog::stop() {
  if (!job_) return;
  job_->emergencyStop();  // held here, on this thread, before this returns
  next_->setEnabled(false);
  status_->setText(tr("EMERGENCY STOP: the arm is held where it is."));
}

void GeometryCheckDialog::nextPose() {
  if (!job_) return;
  next_->setEnabled(false);
  job_->next();
}

void GeometryCheckDialog::reject() {
  if (job_) {
    stop();
    return;
  }
  QDialog::reject();
}

void GeometryCheckDialog::addRow(const robot::GeometryReading& g, int index) {
  if (index != static_cast<int>(readings_.size())) return;
  readings_.push_back(g);
  updating_ = true;
  table_->setRowCount(index + 1);
  const QString cells[] = {QString::fromStdString(g.pose.name), xyz(g.pose.target_mm), xyz(g.predicted_mm),
                           QString::number(g.tracking_mm, 'f', 1)};
  for (int c = 0; c < 4; ++c) {
    auto* item = new QTableWidgetItem(cells[c]);
    item->setFlags(item->flags() & ~Qt::ItemIsEditable);
    table_->setItem(index, c, item);
  }
  table_->setItem(index, kMeasured, new QTableWidgetItem);
  auto* diff = new QTableWidgetItem;
  diff->setFlags(diff->flags() & ~Qt::ItemIsEditable);
  table_->setItem(index, kDifference, diff);
  updating_ = false;
  table_->setCurrentCell(index, kMeasured);
  if (job_ && step_->isChecked()) {
    next_->setEnabled(true);
    status_->setText(tr("At %1: measure the tool point and type it in 'measured', then Next pose.")
                         .arg(QString::fromStdString(g.pose.name)));
  } else {
    status_->setText(tr("At %1 (%2 of %3).").arg(QString::fromStdString(g.pose.name)).arg(index + 1).arg(job_ ? job_->poses().size() : 0));
  }
  emit poseReached(index);
}

void GeometryCheckDialog::showResult(const Result<std::vector<robot::GeometryReading>>& r) {
  if (worker_.joinable()) worker_.join();
  if (job_) jobs_->release(job_.get());
  job_.reset();
  run_->setEnabled(true);
  stop_->setEnabled(false);
  next_->setEnabled(false);
  step_->setEnabled(true);
  if (!r) {
    status_->setText(tr("Not checked: %1 (the arm is held)").arg(QString::fromStdString(r.error().message)));
    emit checked(false);
    return;
  }
  for (std::size_t i = readings_.size(); i < r->size(); ++i) addRow((*r)[i], static_cast<int>(i));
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
