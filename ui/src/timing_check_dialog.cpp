#include "sabci/ui/timing_check_dialog.hpp"

#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPainter>
#include <QPushButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>

#include "job_worker.hpp"
#include <algorithm>
#include <cmath>

#include "sabci/ui/participant_window.hpp"

namespace sabci::ui {

LagHistogram::LagHistogram(QWidget* parent) : QWidget(parent) { setMinimumSize(280, 130); }

void LagHistogram::setLags(const QString& title, std::vector<double> lags_ms, double mean_ms) {
  title_ = title;
  lags_ = std::move(lags_ms);
  mean_ = mean_ms;
  update();
}

void LagHistogram::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), palette().base());
  p.setPen(palette().text().color());
  p.drawText(QRect(6, 2, width() - 12, 18), Qt::AlignLeft | Qt::AlignVCenter, title_);
  if (lags_.empty()) return;
  const auto [lo_it, hi_it] = std::minmax_element(lags_.begin(), lags_.end());
  const double lo = std::floor(*lo_it) - 2, hi = std::ceil(*hi_it) + 2;
  const int bins = std::max(1, static_cast<int>(hi - lo));
  std::vector<int> counts(static_cast<std::size_t>(bins), 0);
  for (double v : lags_) counts[static_cast<std::size_t>(std::clamp(static_cast<int>(v - lo), 0, bins - 1))]++;
  const int most = std::max(1, *std::max_element(counts.begin(), counts.end()));
  const QRectF area(30, 24, width() - 40, height() - 44);
  const double bw = area.width() / bins;
  for (int b = 0; b < bins; ++b) {
    const double h = area.height() * counts[static_cast<std::size_t>(b)] / most;
    if (h > 0) p.fillRect(QRectF(area.left() + b * bw + 0.5, area.bottom() - h, std::max(1.0, bw - 1), h), QColor(40, 110, 180));
  }
  p.setPen(QColor(200, 40, 40));
  const double mx = area.left() + (mean_ - lo) * bw;
  p.drawLine(QPointF(mx, area.top()), QPointF(mx, area.bottom()));
  p.setPen(palette().text().color());
  p.drawLine(area.bottomLeft(), area.bottomRight());
  for (int t = static_cast<int>(lo); t <= static_cast<int>(hi); ++t)
    if (t % 5 == 0) p.drawText(QPointF(area.left() + (t - lo) * bw - 8, area.bottom() + 14), QString::number(t));
  p.drawText(QPointF(area.right() - 20, area.bottom() + 14), "ms");
}

// The check's run, shown on the participant window (a real amplifier: its frames are the truth).
class TimingCheckDialog::Observer final : public study::RunObserver {
 public:
  explicit Observer(QPointer<ParticipantWindow> w) : w_(std::move(w)) {}
  void onEvent(const protocol::SessionEvent& e) override {
    QPointer<ParticipantWindow> w = w_;
    QMetaObject::invokeMethod(
        w, [w, e] { if (w) w->present(e, 1.0); }, Qt::QueuedConnection);
  }

 private:
  QPointer<ParticipantWindow> w_;
};

TimingCheckDialog::TimingCheckDialog(QString rig_file, rig::Rig rig, QString root, std::shared_ptr<study::JobSlot> jobs,
                                     ParticipantWindow* participant, QWidget* parent)
    : QDialog(parent),
      rig_file_(std::move(rig_file)),
      rig_(std::move(rig)),
      root_(std::move(root)),
      table_(new QTableWidget(0, kColumns)),
      status_(new QLabel),
      run_(new QPushButton(tr("Flash, beep and measure"))),
      stop_(new QPushButton(tr("Stop"))),
      measure_(new QPushButton(tr("Measure a recording…"))),
      flashes_(new QSpinBox),
      histograms_{new LagHistogram, new LagHistogram},
      jobs_(jobs ? std::move(jobs) : std::make_shared<study::JobSlot>()),
      participant_(participant) {
  setWindowTitle(tr("Timing check"));
  auto* v = new QVBoxLayout(this);
  auto* intro = new QLabel(tr("Before the study: the participant screen flashes its photodiode patch and the speakers "
                              "beep; the amplifier's sensor channels are measured. <b>Pass</b>: the stimulus's jitter "
                              "within one frame, the beep's within 2 ms (the rig's <tt>sensors.check</tt>), nothing "
                              "missed or extra. The lags go into the study's data folder; a rig may require a passed "
                              "check from today before it runs a protocol."));
  intro->setWordWrap(true);
  v->addWidget(intro);
  table_->setHorizontalHeaderLabels(
      {tr("event"), tr("sensor"), tr("lag ms"), tr("jitter (SD) ms"), tr("limit ms"), tr("p95 ms"), tr("missed"), tr("extra")});
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setMaximumHeight(110);
  v->addWidget(table_);
  auto* plots = new QHBoxLayout;
  for (auto* h : histograms_) plots->addWidget(h, 1);
  v->addLayout(plots, 1);
  status_->setWordWrap(true);
  v->addWidget(status_);
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(new QLabel(tr("flashes")));
  flashes_->setRange(4, 200);
  flashes_->setSingleStep(2);
  flashes_->setValue(rig_.sensors.check.flashes);
  buttons->addWidget(flashes_);
  buttons->addStretch(1);
  buttons->addWidget(measure_);
  buttons->addWidget(run_);
  buttons->addWidget(stop_);
  v->addLayout(buttons);
  stop_->setEnabled(false);
  const bool sensors = rig_.sensors.any();
  run_->setEnabled(sensors);
  status_->setText(sensors ? tr("Rig %1: photodiode %2, audio %3; results into %4")
                                 .arg(QString::fromStdString(rig_.name),
                                      rig_.sensors.photodiode ? QString::fromStdString(rig_.sensors.photodiode->channel) : tr("none"),
                                      rig_.sensors.audio ? QString::fromStdString(rig_.sensors.audio->channel) : tr("none"), root_)
                           : tr("Rig %1 names no photodiode or audio channel (sensors:): nothing to measure")
                                 .arg(QString::fromStdString(rig_.name)));
  connect(run_, &QPushButton::clicked, this, &TimingCheckDialog::start);
  connect(stop_, &QPushButton::clicked, this, &TimingCheckDialog::stop);
  connect(measure_, &QPushButton::clicked, this, &TimingCheckDialog::chooseRecording);
  resize(760, 520);
}

TimingCheckDialog::~TimingCheckDialog() {
  stop();
  if (worker_.joinable()) worker_.join();
  if (job_) jobs_->release(job_.get());
}

void TimingCheckDialog::setFlashes(int n) { flashes_->setValue(n); }

void TimingCheckDialog::start() {
  if (job_) return;
  if (worker_.joinable()) worker_.join();
  study::TimingCheckConfig c;
  c.rig_file = rig_file_.toStdString();
  c.root = root_.toStdString();
  c.flashes = flashes_->value() / 2 * 2;
  const bool real = !rig_.eeg.isSimulated();
  c.speed = real ? study::Speed::kRealTime : study::Speed::kMax;
  c.expect_displayed = real && participant_;  // the window's frames; a simulated rig flips its own
  std::shared_ptr<study::TimingCheck> job;
  try {
    auto opened = study::TimingCheck::open(c);
    if (!opened) {
      status_->setText(tr("Not checked: %1").arg(QString::fromStdString(opened.error().message)));
      emit checked(false);
      return;
    }
    job = std::move(*opened);
  } catch (const std::exception& e) {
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
  if (c.expect_displayed) {
    participant_->setPhotodiodePatch(rig_.sensors.patch);
    observer_ = std::make_unique<Observer>(participant_);
    job->run().addObserver(observer_.get());
    study::TimingCheck* raw = job.get();
    displayed_ = connect(participant_, &ParticipantWindow::displayed, this, [raw, this](std::int64_t id, double) {
      if (job_.get() == raw) raw->run().reportDisplayed(id);
    });
  }
  job_ = job;
  run_->setEnabled(false);
  stop_->setEnabled(true);
  flashes_->setEnabled(false);
  status_->setText(tr("Flashing and beeping %1 times…").arg(c.flashes));
  worker_ = startOnWorker<study::TimingCheckOutcome>(this, job, [this](const Result<study::TimingCheckOutcome>& r) { showResult(r); });
}

void TimingCheckDialog::stop() {
  if (job_) job_->abort();
}

void TimingCheckDialog::reject() {
  if (job_) {
    stop();
    return;
  }
  QDialog::reject();
}

void TimingCheckDialog::showResult(const Result<study::TimingCheckOutcome>& r) {
  if (worker_.joinable()) worker_.join();
  disconnect(displayed_);
  if (job_) jobs_->release(job_.get());
  job_.reset();
  observer_.reset();
  run_->setEnabled(true);
  stop_->setEnabled(false);
  flashes_->setEnabled(true);
  if (!r) {
    status_->setText(tr("Not checked: %1").arg(QString::fromStdString(r.error().message)));
    emit checked(false);
    return;
  }
  const auto& o = *r;
  showTiming(o.timing, o.display_limit_ms, o.audio_limit_ms);
  QString why;
  for (const auto& f : o.failures) why += "<br>" + QString::fromStdString(f).toHtmlEscaped();
  status_->setText(QString("<b style='color:%1'>%2</b> — %3, %4%5<br>%6")
                       .arg(o.passed ? "#2e7d32" : "#c62828", o.passed ? tr("PASS") : tr("FAIL"),
                            QString::fromStdString(o.rig).toHtmlEscaped(), QString::fromStdString(o.date), why,
                            QString::fromStdString(o.verdict_file.string()).toHtmlEscaped()));
  emit checked(o.passed);
}

void TimingCheckDialog::chooseRecording() {
  const QString f = QFileDialog::getOpenFileName(this, tr("A run's recording"), root_, tr("Recordings (*_eeg.bdf *.xdf *.edf *.bdf)"));
  if (!f.isEmpty()) measure(f);
}

bool TimingCheckDialog::measure(const QString& eeg_file) {
  auto t = analysis::measureRecording(eeg_file.toStdString());
  if (!t) {
    status_->setText(tr("Not measured: %1").arg(QString::fromStdString(t.error().message).toHtmlEscaped()));
    return false;
  }
  const double display = rig_.sensors.check.display_jitter_ms.value_or(1000.0 / rig_.sensors.simulated.refresh_hz);
  showTiming(*t, display, rig_.sensors.check.audio_jitter_ms);
  QString loop;
  if (t->loop.defined())
    loop = tr("<br>The loop to the arm: epoch end → decision %1 ms, decision → first goal byte %2 ms, first goal byte → "
              "first movement %3 ms (means of %4 moves)")
               .arg(t->loop.epoch_to_decision.mean, 0, 'f', 2)
               .arg(t->loop.decision_to_wire.mean, 0, 'f', 2)
               .arg(t->loop.wire_to_motion.mean, 0, 'f', 2)
               .arg(t->loop.moves);
  status_->setText(tr("%1 (sensors from %2)%3")
                       .arg(QFileInfo(eeg_file).fileName().toHtmlEscaped(),
                            QString::fromStdString(t->sensors_from.empty() ? "none" : t->sensors_from).toHtmlEscaped(), loop));
  return true;
}

void TimingCheckDialog::showTiming(const analysis::RecordingTiming& timing, double display_limit_ms, double audio_limit_ms) {
  table_->setRowCount(static_cast<int>(timing.events.size()));
  for (auto* h : histograms_) h->setLags(QString(), {}, 0);
  for (std::size_t k = 0; k < timing.events.size(); ++k) {
    const auto& e = timing.events[k];
    const double limit = e.event_type == "beep" ? audio_limit_ms : display_limit_ms;
    const bool bad = e.lag.n < 2 || e.lag.sd > limit || e.missed > 0 || e.extra > 0;
    const QStringList cells{QString::fromStdString(e.event_type),
                            QString::fromStdString(e.sensor + " " + e.channel),
                            QString::number(e.lag.mean, 'f', 2) + (e.from_displayed ? tr(" (from the frame)") : tr(" (from the onset)")),
                            QString::number(e.lag.sd, 'f', 2),
                            QString::number(limit, 'f', 2),
                            QString::number(e.lag.p95, 'f', 2),
                            QString::number(e.missed),
                            QString::number(e.extra)};
    for (int c = 0; c < kColumns; ++c) {
      auto* item = new QTableWidgetItem(cells[c]);
      if (bad) item->setBackground(QColor("#f4a6a6"));
      table_->setItem(static_cast<int>(k), c, item);
    }
    if (k < 2)
      histograms_[k]->setLags(tr("%1: %2 ms ± %3").arg(QString::fromStdString(e.event_type)).arg(e.lag.mean, 0, 'f', 1).arg(e.lag.sd, 0, 'f', 2),
                              e.lags_ms, e.lag.mean);
  }
}

QString TimingCheckDialog::status() const { return status_->text(); }
int TimingCheckDialog::rows() const { return table_->rowCount(); }
QString TimingCheckDialog::cell(int row, int column) const {
  const auto* i = table_->item(row, column);
  return i ? i->text() : QString();
}

}  // namespace sabci::ui
