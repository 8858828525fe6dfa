#include "sabci/ui/montage_check_dialog.hpp"

#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>

#include "job_worker.hpp"

#include "sabci/eeg/montage.hpp"

namespace sabci::ui {

MontageCheckDialog::MontageCheckDialog(rig::Rig rig, std::shared_ptr<study::JobSlot> jobs, QWidget* parent)
    : QDialog(parent),
      rig_(std::move(rig)),
      table_(new QTableWidget(0, kColumns)),
      status_(new QLabel),
      run_(new QPushButton(tr("Read the EEG and check"))),
      stop_(new QPushButton(tr("Stop"))),
      seconds_(new QSpinBox),
      jobs_(jobs ? std::move(jobs) : std::make_shared<study::JobSlot>()) {
  setWindowTitle(tr("Montage check"));
  auto* v = new QVBoxLayout(this);
  auto* intro = new QLabel(tr("Before the session, with the participant at rest: the rig's EEG is read for a few seconds "
                              "and every channel judged. <b>No go</b>: an EEG channel is flat, railing, full of mains or "
                              "far from the montage's size; fix its electrode and check again. EOG channels are judged "
                              "flat and railing only (their size is the eyes')."));
  intro->setWordWrap(true);
  v->addWidget(intro);
  table_->setHorizontalHeaderLabels({tr("channel"), tr("type"), tr("quality"), tr("RMS µV"), tr("mains µV"), tr("why")});
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  v->addWidget(table_, 1);
  status_->setWordWrap(true);
  v->addWidget(status_);
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(new QLabel(tr("seconds")));
  seconds_->setRange(1, 600);
  seconds_->setValue(10);
  buttons->addWidget(seconds_);
  buttons->addStretch(1);
  buttons->addWidget(run_);
  buttons->addWidget(stop_);
  v->addLayout(buttons);
  stop_->setEnabled(false);
  status_->setText(tr("Rig %1, EEG %2").arg(QString::fromStdString(rig_.name), QString::fromStdString(rig_.eeg.text)));
  connect(run_, &QPushButton::clicked, this, &MontageCheckDialog::start);
  connect(stop_, &QPushButton::clicked, this, &MontageCheckDialog::stop);
  resize(720, 560);
}

MontageCheckDialog::~MontageCheckDialog() {
  stop();
  if (worker_.joinable()) worker_.join();
  if (job_) jobs_->release(job_.get());
}

void MontageCheckDialog::setSeconds(int s) { seconds_->setValue(s); }

void MontageCheckDialog::start() {
  if (job_) return;
  if (worker_.joinable()) worker_.join();
  study::MontageCheckConfig c;
  c.rig = rig_;
  c.seconds = seconds_->value();
  std::shared_ptr<study::MontageCheck> job;
  try {
    auto opened = study::MontageCheck::open(c);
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
  job_ = job;
  run_->setEnabled(false);
  stop_->setEnabled(true);
  seconds_->setEnabled(false);
  status_->setText(tr("Reading %1 s of EEG…").arg(seconds_->value()));
  worker_ = startOnWorker<study::MontageCheckOutcome>(this, job, [this](const Result<study::MontageCheckOutcome>& r) { showResult(r); });
}

void MontageCheckDialog::stop() {
  if (job_) job_->abort();
}

void MontageCheckDialog::reject() {
  if (job_) {
    stop();
    return;
  }
  QDialog::reject();
}

void MontageCheckDialog::showResult(const Result<study::MontageCheckOutcome>& r) {
  if (worker_.joinable()) worker_.join();
  if (job_) jobs_->release(job_.get());
  job_.reset();
  run_->setEnabled(true);
  stop_->setEnabled(false);
  seconds_->setEnabled(true);
  if (!r) {
    status_->setText(tr("Not checked: %1").arg(QString::fromStdString(r.error().message)));
    emit checked(false);
    return;
  }
  const auto& o = *r;
  table_->setRowCount(static_cast<int>(o.labels.size()));
  for (std::size_t c = 0; c < o.labels.size(); ++c) {
    const auto& q = o.check.channels[c];
    const QStringList cells{QString::fromStdString(o.labels[c]),
                            QString::fromUtf8(eeg::montage::kindName(eeg::montage::kindOf(o.labels[c]))),
                            QString::fromUtf8(eeg::qualityName(q.quality)),
                            QString::number(q.rms_uv, 'f', 1),
                            QString::number(q.line_uv, 'f', 2),
                            QString::fromStdString(q.reason)};
    const QColor bg = q.quality == eeg::Quality::kGood ? QColor() : q.quality == eeg::Quality::kFair ? QColor("#ffe08a") : QColor("#f4a6a6");
    for (int k = 0; k < kColumns; ++k) {
      auto* item = new QTableWidgetItem(cells[k]);
      if (bg.isValid()) item->setBackground(bg);
      table_->setItem(static_cast<int>(c), k, item);
    }
  }
  status_->setText(QString("<b style='color:%1'>%2</b> — %3 s of %4")
                       .arg(o.check.go ? "#2e7d32" : "#c62828")
                       .arg(QString::fromStdString(o.check.summary).toHtmlEscaped())
                       .arg(o.seconds, 0, 'f', 1)
                       .arg(QString::fromStdString(o.source).toHtmlEscaped()));
  emit checked(o.check.go);
}

QString MontageCheckDialog::status() const { return status_->text(); }
int MontageCheckDialog::rows() const { return table_->rowCount(); }
QString MontageCheckDialog::cell(int row, int column) const {
  const auto* i = table_->item(row, column);
  return i ? i->text() : QString();
}

}  // namespace sabci::ui
