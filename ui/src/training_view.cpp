#include "sabci/ui/training_view.hpp"

#include <algorithm>
#include <QCheckBox>
#include <QComboBox>
#include <QFileDialog>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QMouseEvent>
#include <QPainter>
#include <QProgressBar>
#include <QPushButton>
#include <QTableWidget>
#include <QTimer>
#include <QVBoxLayout>
#include <cmath>
#include <fstream>

#include "sabci/decode/model.hpp"

namespace sabci::ui {

namespace {

// The jet colour map of BCI2000's offline analysis, v in [0, 1].
QColor jet(double v) {
  v = std::clamp(v, 0.0, 1.0);
  auto ch = [](double x) { return static_cast<int>(255 * std::clamp(1.5 - std::abs(4 * x), 0.0, 1.0)); };
  return {ch(v - 0.75), ch(v - 0.5), ch(v - 0.25)};
}

}  // namespace

R2Heatmap::R2Heatmap(QWidget* parent) : QWidget(parent) {
  setMinimumSize(300, 260);
  setCursor(Qt::PointingHandCursor);
}

void R2Heatmap::setMap(const decode::R2Map& m, const QString& title) {
  map_ = m;
  title_ = title;
  features_.clear();
  update();
}

QRectF R2Heatmap::plot() const { return QRectF(40, 20, width() - 40 - 46, height() - 20 - 30); }

QRect R2Heatmap::cellRect(std::size_t c, std::size_t f) const {
  const QRectF pl = plot();
  const double cw = pl.width() / std::max<Eigen::Index>(1, map_.r2.cols()),
               ch = pl.height() / std::max<Eigen::Index>(1, map_.r2.rows());
  return QRectF(pl.left() + f * cw, pl.top() + c * ch, cw, ch).toRect();
}

void R2Heatmap::toggle(std::size_t c, std::size_t fi) {
  if (c >= map_.channels.size() || fi >= map_.freqs_hz.size()) return;
  const double f = map_.freqs_hz[fi];
  for (auto it = features_.begin(); it != features_.end(); ++it) {
    if (it->channel == c && f >= it->lo_hz && f <= it->hi_hz) {
      features_.erase(it);
      update();
      emit featuresChanged();
      return;
    }
  }
  // the same 4 Hz band as decode::selectFeatures
  features_.push_back({c, std::max(map_.freqs_hz.front(), f - 2.0), f + 2.0,
                       map_.r2(static_cast<Eigen::Index>(c), static_cast<Eigen::Index>(fi))});
  update();
  emit featuresChanged();
}

void R2Heatmap::mousePressEvent(QMouseEvent* e) {
  const QRectF pl = plot();
  if (map_.r2.size() == 0 || !pl.contains(e->position())) return;
  const auto fi = static_cast<std::size_t>((e->position().x() - pl.left()) / pl.width() * map_.r2.cols());
  const auto c = static_cast<std::size_t>((e->position().y() - pl.top()) / pl.height() * map_.r2.rows());
  toggle(c, fi);
}

void R2Heatmap::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), Qt::white);
  p.setPen(Qt::black);
  p.drawText(QRectF(0, 0, width(), 18), Qt::AlignCenter, title_.isEmpty() ? tr("r²") : title_);
  if (map_.r2.size() == 0) {
    p.setPen(Qt::gray);
    p.drawText(rect(), Qt::AlignCenter, tr("Load training runs"));
    return;
  }
  const double peak = std::max(1e-9, map_.r2.maxCoeff());
  const QRectF pl = plot();
  for (Eigen::Index c = 0; c < map_.r2.rows(); ++c)
    for (Eigen::Index f = 0; f < map_.r2.cols(); ++f) {
      const double v = map_.r2(c, f);
      p.fillRect(cellRect(static_cast<std::size_t>(c), static_cast<std::size_t>(f)),
                 std::isnan(v) ? QColor(Qt::gray) : jet(v / peak));
    }
  QFont small = font();
  small.setPointSizeF(std::max(6.0, small.pointSizeF() - 2));
  p.setFont(small);
  const double ch = pl.height() / map_.r2.rows();
  for (std::size_t c = 0; c < map_.channels.size(); ++c)
    p.drawText(QRectF(0, pl.top() + c * ch, pl.left() - 3, ch), Qt::AlignRight | Qt::AlignVCenter,
               QString::fromStdString(map_.channels[c]));
  for (std::size_t f = 0; f < map_.freqs_hz.size(); ++f) {
    if (std::fmod(map_.freqs_hz[f], 10.0) != 0.0) continue;
    const QRect r = cellRect(0, f);
    p.drawText(QPointF(r.center().x() - 6, pl.bottom() + 12), QString::number(map_.freqs_hz[f]));
  }
  p.drawText(QPointF(pl.center().x() - 6, pl.bottom() + 26), "Hz");
  // colour bar
  for (int y = 0; y < static_cast<int>(pl.height()); ++y)
    p.fillRect(QRectF(pl.right() + 6, pl.top() + y, 10, 1), jet(1.0 - y / pl.height()));
  p.drawText(QPointF(pl.right() + 18, pl.top() + 8), QString::number(peak, 'f', 2));
  p.drawText(QPointF(pl.right() + 18, pl.bottom()), "0");
  // chosen features: their cells outlined
  p.setPen(QPen(Qt::white, 2));
  p.setBrush(Qt::NoBrush);
  for (const auto& ft : features_) {
    std::size_t f0 = map_.freqs_hz.size(), f1 = 0;
    for (std::size_t f = 0; f < map_.freqs_hz.size(); ++f)
      if (map_.freqs_hz[f] >= ft.lo_hz && map_.freqs_hz[f] <= ft.hi_hz) {
        f0 = std::min(f0, f);
        f1 = std::max(f1, f);
      }
    if (f0 > f1) continue;
    p.drawRect(cellRect(ft.channel, f0).united(cellRect(ft.channel, f1)));
  }
}

TrainingView::TrainingView(QWidget* parent)
    : QWidget(parent),
      inputs_(new QLineEdit),
      load_(new QPushButton(tr("Load"))),
      auto_(new QPushButton(tr("Auto-select"))),
      train_(new QPushButton(tr("Train"))),
      save_(new QPushButton(tr("Save model…"))),
      open_(new QPushButton(tr("Open model…"))),
      pipeline_(new QComboBox),
      gate_(new QCheckBox(tr("Artefact gate"))),
      transfer_(new QCheckBox(tr("Transfer across sessions"))),
      progress_(new QProgressBar),
      status_(new QLabel),
      cv_label_(new QLabel),
      confusion_(new QTableWidget) {
  auto* v = new QVBoxLayout(this);
  auto* top = new QHBoxLayout;
  inputs_->setPlaceholderText(tr("training runs: session folders or recordings, separated by ';'"));
  auto* browse = new QPushButton(tr("Add folder…"));
  top->addWidget(new QLabel(tr("Inputs")));
  top->addWidget(inputs_, 1);
  top->addWidget(browse);
  top->addWidget(load_);
  gate_->setChecked(true);
  gate_->setToolTip(tr("EEG channels only (never EOG, EMG), the EOG regressed out of the EEG, and the trials the "
                       "Riemannian potato rejects left out; online, a rejected epoch decides nothing (docs/decoding.md)"));
  top->addWidget(gate_);
  transfer_->setToolTip(tr("Each input is a session (a session folder), re-centred by its own reference; the model "
                           "re-centres each new session's stream and decides from its first trial, so a new day needs "
                           "few or no training runs. Not the paper pipeline (docs/decoding.md, \"Fewer training runs\")"));
  top->addWidget(transfer_);
  v->addLayout(top);
  auto* maps = new QHBoxLayout;
  for (auto& m : maps_) {
    m = new R2Heatmap;
    maps->addWidget(m);
    connect(m, &R2Heatmap::featuresChanged, this, [this] { status_->setText(status()); });
  }
  v->addLayout(maps, 1);
  auto* actions = new QHBoxLayout;
  pipeline_->addItem(tr("paper: chosen features"), "paper");
  pipeline_->addItem(tr("paper: Table III procedure"), "paper-table3");
  pipeline_->addItem(tr("paper: Table III, one feature set per session"), "paper-table3-session");
  for (const auto& n : decode::pipelineNames())
    if (n != "paper") pipeline_->addItem(QString::fromStdString(n), QString::fromStdString(n));
  pipeline_->addItem(tr("best of all pipelines"), "best");
  pipeline_->setToolTip(tr("What Train fits; with 'best of all' (every pipeline but acm, whose nested CV is slow) the "
                           "pipeline with the best CV accuracy is kept"));
  actions->addWidget(auto_);
  actions->addWidget(pipeline_);
  for (auto* b : {train_, save_, open_}) actions->addWidget(b);
  actions->addWidget(progress_, 1);
  v->addLayout(actions);
  auto* results = new QHBoxLayout;
  status_->setWordWrap(true);
  auto* left = new QVBoxLayout;
  left->addWidget(status_);
  left->addWidget(cv_label_);
  left->addStretch(1);
  results->addLayout(left, 1);
  confusion_->setMaximumHeight(140);
  confusion_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  results->addWidget(confusion_, 1);
  v->addLayout(results);
  progress_->setRange(0, 1);
  progress_->setValue(0);
  connect(browse, &QPushButton::clicked, this, [this] {
    const QString d = QFileDialog::getExistingDirectory(this, tr("Training runs (a session folder)"));
    if (!d.isEmpty()) setInputs(inputs() << d);
  });
  connect(load_, &QPushButton::clicked, this, &TrainingView::load);
  connect(gate_, &QCheckBox::toggled, this, [this] {
    if (epochs_) load();  // the epochs are the gate's
  });
  connect(auto_, &QPushButton::clicked, this, &TrainingView::autoSelect);
  connect(train_, &QPushButton::clicked, this, &TrainingView::train);
  connect(save_, &QPushButton::clicked, this, [this] {
    const QString f = QFileDialog::getSaveFileName(this, tr("Save model"), "model.json", tr("Model (*.json)"));
    if (!f.isEmpty()) saveModel(f);
  });
  connect(open_, &QPushButton::clicked, this, [this] {
    const QString f = QFileDialog::getOpenFileName(this, tr("Open model"), QString(), tr("Model (*.json)"));
    if (!f.isEmpty()) loadModel(f);
  });
  setBusy(false, tr("Choose training runs and Load."));
}

TrainingView::~TrainingView() {
  if (job_) job_->abort();
  if (worker_.joinable()) worker_.join();
  if (job_) jobs_->release(job_.get());
}

void TrainingView::setInputs(const QStringList& in) { inputs_->setText(in.join(";")); }
QStringList TrainingView::inputs() const { return inputs_->text().split(';', Qt::SkipEmptyParts); }

void TrainingView::setBusy(bool b, const QString& what) {
  busy_ = b;
  for (auto* w : {load_, auto_, train_}) w->setEnabled(!b);
  auto_->setEnabled(!b && epochs_);
  train_->setEnabled(!b && epochs_);
  save_->setEnabled(!b && model_);
  if (!b) progress_->setRange(0, 1);
  status_->setText(what);
}

void TrainingView::load() {
  if (busy_) return;
  if (worker_.joinable()) worker_.join();
  std::vector<std::string> in;
  for (const QString& s : inputs()) in.push_back(s.trimmed().toStdString());
  setBusy(true, tr("Loading and computing the r² maps…"));
  progress_->setRange(0, 0);  // busy
  const bool gate = gate_->isChecked();
  gate_html_.clear();
  worker_ = std::thread([this, in, gate] {
    // a session folder: its training runs, as sabci-cli train (study::TrainingConfig::runs)
    auto l = decode::loadEpochs(in, decode::kDefaultEventMap, 0.5, 3.5, {}, study::TrainingConfig{}.runs, {}, gate);
    std::shared_ptr<decode::LoadedEpochs> e;
    std::vector<decode::R2Map> maps;
    QString error;
    if (l) {
      e = std::make_shared<decode::LoadedEpochs>(std::move(*l));
      const int k = static_cast<int>(e->epochs.classes.size());
      for (int a = 0; a < k && maps.size() < 3; ++a)
        for (int b = a + 1; b < k && maps.size() < 3; ++b) maps.push_back(decode::r2Map(e->epochs, a, b));
    } else {
      error = QString::fromStdString(l.error().message);
    }
    QMetaObject::invokeMethod(
        this,
        [this, e, maps, error] {
          if (!e) {
            setBusy(false, tr("Not loaded: %1").arg(error));
            emit loaded(false);
            return;
          }
          epochs_ = e;
          classes_ = e->epochs.classes;
          pairs_.clear();
          const int k = static_cast<int>(classes_.size());
          for (int a = 0; a < k; ++a)
            for (int b = a + 1; b < k; ++b) pairs_.push_back({a, b});
          for (std::size_t i = 0; i < maps_.size(); ++i) {
            if (i < maps.size())
              maps_[i]->setMap(maps[i],
                               QString("r² %1 vs %2")
                                   .arg(QString::fromStdString(classes_[static_cast<std::size_t>(pairs_[i].first)]),
                                        QString::fromStdString(classes_[static_cast<std::size_t>(pairs_[i].second)])));
            else
              maps_[i]->setMap({}, QString());
          }
          setBusy(false, QString());
          status_->setText(status());
          emit loaded(true);
        },
        Qt::QueuedConnection);
  });
}

void TrainingView::autoSelect() {
  for (auto* m : maps_)
    if (m->map().r2.size()) m->setFeatures(decode::selectFeatures(m->map(), 4));
  status_->setText(status());
}

QString TrainingView::status() const {
  if (!epochs_) return tr("Nothing loaded.");
  QStringList counts;
  const auto n = epochs_->epochs.countPerClass();
  for (std::size_t i = 0; i < classes_.size(); ++i)
    counts << QString("%1 %2").arg(QString::fromStdString(classes_[i])).arg(i < n.size() ? n[i] : 0);
  QStringList chosen;
  for (auto* m : maps_) chosen << QString::number(m->features().size());
  QString gate = tr("artefact gate off: every channel");
  if (epochs_->epochs.gate.on) {
    QStringList eog;
    if (epochs_->epochs.gate.eog)
      for (const auto& c : epochs_->epochs.gate.eog->eog) eog << QString::fromStdString(c);
    gate = eog.isEmpty() ? tr("artefact gate on: %1 EEG channels").arg(epochs_->epochs.channels.size())
                         : tr("artefact gate on: %1 EEG channels, %2 regressed out").arg(epochs_->epochs.channels.size()).arg(eog.join(", "));
  }
  QString text = tr("%1 trials (%2) from %3 recordings; %4; features chosen per pair: %5 (none: the top 4 of each training fold)")
                     .arg(epochs_->epochs.size())
                     .arg(counts.join(", "))
                     .arg(epochs_->files.size())
                     .arg(gate)
                     .arg(chosen.join(" / "));
  if (!gate_html_.isEmpty()) text += ". " + gate_html_;
  return text;
}

QString TrainingView::runsText(const std::vector<decode::RunAccuracy>& runs) {
  const auto [mean, sd] = decode::meanSdOfRuns(runs);
  return tr("The paper's training accuracy (the classifier re-run on each of %1 recorded runs): %2 % ± %3")
      .arg(runs.size())
      .arg(100 * mean, 0, 'f', 1)
      .arg(100 * sd, 0, 'f', 1);
}

void TrainingView::setPipeline(const QString& choice) {
  const int i = pipeline_->findData(choice);
  if (i >= 0) pipeline_->setCurrentIndex(i);
}
QString TrainingView::pipeline() const { return pipeline_->currentData().toString(); }

std::vector<study::TrainingCandidate> TrainingView::candidates() const {
  decode::PipelineOptions o;
  for (std::size_t i = 0; i < pairs_.size() && i < maps_.size(); ++i)
    if (!maps_[i]->features().empty()) o.chosen_features[pairs_[i]] = maps_[i]->features();
  const QString choice = pipeline();
  // the console's choices in the CLI's words: paper-table3 = --pipeline paper --paper-procedure,
  // paper-table3-session = the same with --feature-set per-session
  const bool per_session = choice == "paper-table3-session";
  const bool table3 = choice == "paper-table3" || per_session;
  if (table3) o.chosen_features.clear();
  if (per_session) o.paper_feature_set = decode::PipelineOptions::FeatureSet::kPerSession;
  auto c = study::trainingCandidates(table3 ? std::string("paper") : choice.toStdString(), o, table3);
  if (!c) return {};
  // with transfer, "best of all" leaves out paper (it does not transfer); a paper choice stays, so
  // the training says why it refuses
  if (transfer_->isChecked() && choice == "best")
    c->erase(std::remove_if(c->begin(), c->end(), [](const auto& x) { return x.pipeline == "paper"; }), c->end());
  return *c;
}

nlohmann::json TrainingView::provenance() const {
  if (!model_ || !model_->contains("provenance")) return nlohmann::json();
  return (*model_)["provenance"];
}

void TrainingView::train() {
  if (busy_ || !epochs_) return;
  if (worker_.joinable()) worker_.join();
  study::TrainingConfig config;
  config.epochs = epochs_;
  for (const QString& in : inputs()) config.inputs.push_back(in.trimmed().toStdString());  // the sessions, for transfer
  config.transfer = transfer_->isChecked();
  config.candidates = candidates();
  auto opened = study::Training::open(config);
  if (!opened) {
    status_->setText(tr("Not trained: %1").arg(QString::fromStdString(opened.error().message)));
    emit trained(false);
    return;
  }
  std::shared_ptr<study::Training> job = std::move(*opened);
  if (!jobs_->take(job)) {
    status_->setText(tr("Not trained: a %1 is going").arg(QString::fromUtf8(study::jobKindName(jobs_->current()->kind()))));
    emit trained(false);
    return;
  }
  job_ = job;
  const int n = static_cast<int>(config.candidates.size());
  setBusy(true, tr("Training and cross-validating (%1 x %2-fold, %n pipeline(s))…", nullptr, n)
                    .arg(config.repeats)
                    .arg(config.folds));
  const int total = job->jobProgress().total;
  progress_->setRange(0, std::max(1, total));
  progress_->setValue(0);
  // the bar follows the job's snapshots, redrawn on the GUI thread (not one signal per fold)
  auto* timer = new QTimer(this);
  timer->setInterval(100);
  connect(timer, &QTimer::timeout, this, [this, job] {
    const study::JobProgress p = job->jobProgress();
    progress_->setValue(p.done);
    progress_->setFormat(QString("%p% — %1").arg(QString::fromStdString(p.step)));
  });
  timer->start();
  worker_ = std::thread([this, job, timer] {
    Result<study::TrainingOutcome> r = makeError(ErrorCode::kAborted, "not run");
    try {
      r = job->start();
    } catch (const std::exception& e) {  // no exception crosses the thread
      r = makeError(ErrorCode::kBadInput, e.what());
    }
    auto out = std::make_shared<Result<study::TrainingOutcome>>(std::move(r));
    QMetaObject::invokeMethod(
        this,
        [this, out, job, timer] {
          timer->deleteLater();
          jobs_->release(job.get());
          job_.reset();
          progress_->setFormat("%p%");
          if (!*out) {
            setBusy(false, tr("Not trained: %1").arg(QString::fromStdString(out->error().message)));
            emit trained(false);
            return;
          }
          const study::TrainingOutcome& o = **out;
          const std::size_t best = o.best;
          const decode::TrainedModel& t = o.chosen();
          cv_ = t.cv;
          model_ = t.model;
          trained_pipeline_ = QString::fromStdString(o.candidates[best].pipeline);
          candidates_html_.clear();
          if (o.trained.size() > 1) {
            QStringList rows;
            for (std::size_t i = 0; i < o.trained.size(); ++i)
              rows << QString("%1%2 %3 %</b>")
                          .arg(i == best ? "<b>&#9656; " : "<b style='font-weight:normal'>")
                          .arg(QString::fromStdString(o.candidates[i].label()))
                          .arg(100 * o.trained[i].cv.mean_accuracy, 0, 'f', 1);
            candidates_html_ = tr("Pipelines (CV accuracy): %1").arg(rows.join(", "));
          }
          runs_html_ = runsText(t.runs);
          gate_html_ = o.epochs->epochs.gate.on
                           ? tr("Artefact gate: %1 of %2 trials rejected").arg(o.rejected.size()).arg(o.loaded)
                           : tr("Artefact gate off");
          if (o.epochs->epochs.recentre.on)
            gate_html_ += tr(". Transfer: each of the %n input(s) re-centred by its own reference", nullptr,
                             static_cast<int>(inputs().size()));
          // what was trained on every trial: the features of each pair
          for (std::size_t i = 0; i < pairs_.size() && i < maps_.size(); ++i) {
            maps_[i]->setFeatures({});
            for (const auto& [pair, features] : t.features)
              if (pair == pairs_[i]) maps_[i]->setFeatures(features);
          }
          setBusy(false, status());
          showCv();
          emit trained(true);
        },
        Qt::QueuedConnection);
  });
}

void TrainingView::showCv() {
  if (!cv_) {
    cv_label_->clear();
    confusion_->clear();
    return;
  }
  QString auc;
  if (std::isfinite(cv_->mean_auc)) auc = tr(", ROC-AUC %1 ± %2").arg(cv_->mean_auc, 0, 'f', 3).arg(cv_->sd_auc, 0, 'f', 3);
  QStringList lines;
  lines << tr("<b>%1: cross-validated accuracy %2 % ± %3</b> (%4 x %5-fold%6)")
               .arg(trained_pipeline_.isEmpty() ? tr("model") : trained_pipeline_)
               .arg(100 * cv_->mean_accuracy, 0, 'f', 1)
               .arg(100 * cv_->sd_accuracy, 0, 'f', 1)
               .arg(cv_->repeats)
               .arg(cv_->folds)
               .arg(auc);
  if (!runs_html_.isEmpty()) lines << runs_html_;
  if (!candidates_html_.isEmpty()) lines << candidates_html_;
  cv_label_->setWordWrap(true);
  cv_label_->setText(lines.join("<br>"));
  const int n = static_cast<int>(cv_->confusion.size());
  confusion_->setRowCount(n);
  confusion_->setColumnCount(n + 1);
  QStringList names;
  for (const auto& c : classes_) names << QString::fromStdString(c);
  confusion_->setVerticalHeaderLabels(names);
  confusion_->setHorizontalHeaderLabels(QStringList(names) << "NONE");
  for (int r = 0; r < n; ++r)
    for (int c = 0; c <= n; ++c) {
      const auto& row = cv_->confusion[static_cast<std::size_t>(r)];
      auto* item = new QTableWidgetItem(
          QString::number(c < static_cast<int>(row.size()) ? row[static_cast<std::size_t>(c)] : 0));
      if (r == c) item->setBackground(QColor(210, 240, 210));
      confusion_->setItem(r, c, item);
    }
}

QString TrainingView::confusionCell(int row, int col) const {
  const auto* i = confusion_->item(row, col);
  return i ? i->text() : QString();
}

bool TrainingView::saveModel(const QString& file) {
  if (!model_) return false;
  std::ofstream f(file.toStdString());
  f << model_->dump(2) << "\n";
  if (!f) {
    status_->setText(tr("Cannot write %1").arg(file));
    return false;
  }
  status_->setText(tr("Model saved to %1; the next runs use it.").arg(file));
  emit modelSaved(file);
  return true;
}

bool TrainingView::loadModel(const QString& file) {
  const auto m = decode::loadModel(file.toStdString());
  if (!m) {
    status_->setText(tr("Not a model: %1").arg(QString::fromStdString(m.error().message)));
    return false;
  }
  model_ = decode::modelJson(*m);
  cv_ = m->cv;
  trained_pipeline_ = QString::fromStdString(m->pipeline());
  candidates_html_.clear();
  runs_html_.clear();
  if (!m->training_runs.empty()) runs_html_ = runsText(m->training_runs);
  classes_ = m->layout.classes;
  // mark the model's features on the maps loaded (by channel name)
  const auto& clf = *m->classifier;
  for (std::size_t i = 0; i < clf.pairs().size() && i < maps_.size(); ++i) {
    std::vector<decode::Feature> f;
    const auto& channels = maps_[i]->map().channels;
    for (auto ft : clf.pipeline(i).features()) {
      const auto it = std::find(channels.begin(), channels.end(), m->layout.channels[ft.channel]);
      if (it == channels.end()) continue;
      ft.channel = static_cast<std::size_t>(it - channels.begin());
      f.push_back(ft);
    }
    maps_[i]->setFeatures(f);
  }
  showCv();
  setBusy(false, tr("Model %1: %2 pairs, %3 trials")
                     .arg(file)
                     .arg(clf.pairs().size())
                     .arg(m->provenance.is_object() ? m->provenance.value("n_trials", 0) : 0));
  return true;
}

}  // namespace sabci::ui

namespace sabci::ui {
void TrainingView::setArtefactGate(bool on) { gate_->setChecked(on); }
bool TrainingView::artefactGate() const { return gate_->isChecked(); }
QString TrainingView::shownStatus() const { return status_->text(); }
void TrainingView::setTransfer(bool on) { transfer_->setChecked(on); }
bool TrainingView::transfer() const { return transfer_->isChecked(); }
}  // namespace sabci::ui
