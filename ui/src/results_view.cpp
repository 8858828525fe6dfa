#include "sabci/ui/results_view.hpp"

#include <QBarCategoryAxis>
#include <QBarSeries>
#include <QBarSet>
#include <QChart>
#include <QChartView>
#include <QComboBox>
#include <QDesktopServices>
#include <QFile>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineSeries>
#include <QPushButton>
#include <QScatterSeries>
#include <QTextStream>
#include <QUrl>
#include <QVBoxLayout>
#include <QValueAxis>
#include <map>
#include <optional>
#include <set>

#include "sabci/analysis/report.hpp"

namespace sabci::ui {

namespace {

// A CSV the report wrote: header -> column, one map per row.
std::vector<std::map<QString, QString>> readCsv(const QString& file) {
  std::vector<std::map<QString, QString>> rows;
  QFile f(file);
  if (!f.open(QIODevice::ReadOnly | QIODevice::Text)) return rows;
  QTextStream in(&f);
  const QStringList header = in.readLine().split(',');
  while (!in.atEnd()) {
    const QStringList cells = in.readLine().split(',');
    std::map<QString, QString> row;
    for (int i = 0; i < header.size() && i < cells.size(); ++i) row[header[i]] = cells[i];
    rows.push_back(row);
  }
  return rows;
}

QChartView* chartView(const QString& title) {
  auto* chart = new QChart;
  chart->setTitle(title);
  chart->legend()->setAlignment(Qt::AlignBottom);
  auto* v = new QChartView(chart);
  v->setRenderHint(QPainter::Antialiasing);
  v->setMinimumSize(320, 240);
  return v;
}

}  // namespace

ResultsView::ResultsView(QWidget* parent)
    : QWidget(parent),
      run_(new QLabel(tr("No run finished yet in this console session."))),
      analysis_(new QLabel),
      analyse_(new QPushButton(tr("Analyse study"))),
      open_(new QPushButton(tr("Open HTML report"))),
      channel_(new QComboBox),
      use_(new QComboBox),
      performance_(chartView(tr("Performance per session (Figures 13-14)"))),
      amplitude_(chartView(tr("P300 amplitude over trials (Figure 15)"))),
      latency_(chartView(tr("P300 latency over trials (Figure 16)"))) {
  auto* v = new QVBoxLayout(this);
  run_->setWordWrap(true);
  run_->setTextFormat(Qt::RichText);
  v->addWidget(run_);
  auto* bar = new QHBoxLayout;
  bar->addWidget(analyse_);
  bar->addWidget(open_);
  bar->addWidget(new QLabel(tr("Participant, BCI")));
  bar->addWidget(use_);
  use_->setToolTip(tr("A participant who used both BCIs has each apart: that BCI's runs and uncued task only"));
  bar->addWidget(new QLabel(tr("P300 channel")));
  bar->addWidget(channel_);
  analysis_->setWordWrap(true);
  bar->addWidget(analysis_, 1);
  v->addLayout(bar);
  auto* grid = new QGridLayout;
  grid->addWidget(performance_, 0, 0, 1, 2);
  grid->addWidget(amplitude_, 1, 0);
  grid->addWidget(latency_, 1, 1);
  v->addLayout(grid, 1);
  open_->setEnabled(false);
  connect(analyse_, &QPushButton::clicked, this, &ResultsView::analyse);
  connect(open_, &QPushButton::clicked, this, [this] { QDesktopServices::openUrl(QUrl::fromLocalFile(index_)); });
  connect(channel_, &QComboBox::currentTextChanged, this, [this] { showP300(); });
  connect(use_, &QComboBox::currentIndexChanged, this, [this] {
    showPerformance();
    showP300();
  });
}

ResultsView::~ResultsView() {
  if (worker_.joinable()) worker_.join();
}

void ResultsView::showRun(const study::RunOutcome& o) {
  const auto& p = o.performance;
  QString text = tr("<b>Run %1 of %2</b> (%3)%4: ")
                     .arg(o.run)
                     .arg(QString::fromStdString(o.protocol), QString::fromUtf8(name(o.bci).data(), static_cast<qsizetype>(name(o.bci).size())))
                     .arg(o.aborted ? tr(", aborted") : QString());
  if (p.defined())
    text += tr("<b>%1 %</b> — %2 of %3 stimuli (%4)")
                .arg(p.percent(), 0, 'f', 1)
                .arg(p.hits)
                .arg(p.stimuli)
                .arg(QString::fromStdString(p.measure));
  else
    text += tr("no performance (%1)").arg(QString::fromStdString(p.measure.empty() ? "not classified" : p.measure));
  text += tr("<br>Recorded in %1").arg(QString::fromStdString(o.files.eeg.parent_path().parent_path().string()));
  run_->setText(text);
  run_shown_ = true;
}

QString ResultsView::runText() const { return run_->text(); }
QString ResultsView::analysisText() const { return analysis_->text(); }

void ResultsView::analyse() {
  if (busy_ || root_.isEmpty()) return;
  if (worker_.joinable()) worker_.join();
  busy_ = true;
  analyse_->setEnabled(false);
  analysis_->setText(tr("Analysing %1…").arg(root_));
  const std::string root = root_.toStdString();
  const QString out = root_ + "/derivatives/sabci";
  worker_ = std::thread([this, root, out] {
    auto r = analysis::writeReport(root, out.toStdString());
    const QString error = r ? QString() : QString::fromStdString(r.error().message);
    const QString index = r ? QString::fromStdString(r->index.string()) : QString();
    const int runs = r ? r->runs : 0;
    QMetaObject::invokeMethod(
        this,
        [this, error, index, runs, out] {
          busy_ = false;
          analyse_->setEnabled(true);
          if (!error.isEmpty()) {
            analysis_->setText(tr("Not analysed: %1").arg(error));
            emit analysed(false);
            return;
          }
          index_ = index;
          open_->setEnabled(true);
          analysis_->setText(tr("%1 runs analysed; report in %2").arg(runs).arg(out));
          if (!run_shown_)
            run_->setText(tr("No run finished in this console session; the analysis below covers every run recorded in %1.")
                              .arg(root_));
          showReport(out);
          emit analysed(true);
        },
        Qt::QueuedConnection);
  });
}

// "01, goal selection" of a row's subject and BCI name (performance_sessions.csv's bci column)
static QString useLabel(const QString& subject, const QString& bci) {
  const auto b = parseBci(bci.toStdString());
  const std::string_view t = b ? text(*b) : std::string_view("?");
  return subject + ", " + QString::fromUtf8(t.data(), static_cast<qsizetype>(t.size()));
}

QStringList ResultsView::uses() const {
  QStringList out;
  for (int i = 0; i < use_->count(); ++i) out << use_->itemText(i);
  return out;
}

bool ResultsView::selectUse(const QString& label) {
  const int i = use_->findText(label);
  if (i < 0) return false;
  use_->setCurrentIndex(i);
  return true;
}

void ResultsView::showReport(const QString& dir) {
  report_dir_ = dir;
  const QString keep_use = use_->currentText();
  std::set<std::pair<QString, QString>> uses;  // (subject, bci)
  for (const auto& r : readCsv(dir + "/performance_sessions.csv"))
    if (r.count("bci")) uses.insert({r.at("subject"), r.at("bci")});
  use_->blockSignals(true);
  use_->clear();
  for (const auto& [subject, bci] : uses) use_->addItem(useLabel(subject, bci), QStringList{subject, bci});
  if (use_->findText(keep_use) >= 0) use_->setCurrentText(keep_use);
  use_->blockSignals(false);
  showPerformance();
  // P300 channels
  const QString keep = channel_->currentText();
  std::set<QString> channels;
  for (const auto& r : readCsv(dir + "/p300.csv")) channels.insert(r.at("channel"));
  channel_->blockSignals(true);
  channel_->clear();
  for (const auto& c : channels) channel_->addItem(c);
  // the channel the report compares at (the first participant's lowest one-way latency p)
  const auto chosen = readCsv(dir + "/comparison_channels.csv");
  const QString best = chosen.empty() || !chosen.front().count("channel") ? QString() : chosen.front().at("channel");
  channel_->setCurrentText(channels.count(keep)   ? keep
                           : channels.count(best) ? best
                           : channels.count("Pz") ? "Pz"
                                                  : (channels.empty() ? "" : *channels.begin()));
  channel_->blockSignals(false);
  showP300();
}

void ResultsView::showPerformance() {
  // Figures 13-14 of the chosen participant and BCI: mean per session and kind; the SD in the tooltip
  const QStringList who = use_->currentData().toStringList();
  std::vector<std::map<QString, QString>> rows;
  for (const auto& r : readCsv(report_dir_ + "/performance_sessions.csv"))
    if (who.size() == 2 && r.count("bci") && r.at("subject") == who[0] && r.at("bci") == who[1]) rows.push_back(r);
  std::set<int> sessions;
  for (const auto& r : rows) sessions.insert(r.at("session").toInt());
  QStringList categories;
  for (int s : sessions) categories << tr("session %1").arg(s);
  auto* chart = performance_->chart();
  chart->setTitle(tr("Performance per session, %1 (Figures 13-14)").arg(use_->currentText()));
  chart->removeAllSeries();
  for (auto* a : chart->axes()) chart->removeAxis(a);
  auto* series = new QBarSeries;
  bars_ = 0;
  for (const char* kind : {"training", "cued", "uncued"}) {
    auto* set = new QBarSet(kind);
    for (int s : sessions) {
      double mean = 0;
      for (const auto& r : rows)
        if (r.at("kind") == kind && r.at("session").toInt() == s) {
          mean = r.at("mean_percent").toDouble();
          ++bars_;
        }
      *set << mean;
    }
    series->append(set);
  }
  series->setLabelsVisible(true);
  series->setLabelsFormat("@value");
  series->setLabelsPrecision(3);
  chart->addSeries(series);
  auto* x = new QBarCategoryAxis;
  x->append(categories);
  auto* y = new QValueAxis;
  y->setRange(0, 100);
  y->setTitleText(tr("performance (%)"));
  chart->addAxis(x, Qt::AlignBottom);
  chart->addAxis(y, Qt::AlignLeft);
  series->attachAxis(x);
  series->attachAxis(y);
  QStringList sd;
  for (const auto& r : rows)
    sd << QString("s%1 %2: %3 ± %4 (%5 runs)")
              .arg(r.at("session"), r.at("kind"))
              .arg(r.at("mean_percent").toDouble(), 0, 'f', 1)
              .arg(r.at("sd_percent").toDouble(), 0, 'f', 1)
              .arg(r.at("runs"));
  performance_->setToolTip(sd.join("\n"));
}

std::map<QString, int> ResultsView::p300Lines() const {
  std::map<QString, int> out;
  for (auto* s : amplitude_->chart()->series())
    if (auto* line = qobject_cast<QLineSeries*>(s)) out[line->name()] = static_cast<int>(line->count());
  return out;
}

void ResultsView::showP300() {
  // the chosen participant's uncued task(s) of the chosen BCI: one line per session (and task)
  const QStringList who = use_->currentData().toStringList();
  const auto bci = who.size() == 2 ? parseBci(who[1].toStdString()) : std::nullopt;
  std::vector<std::map<QString, QString>> rows;
  std::set<QString> tasks;
  for (const auto& r : readCsv(report_dir_ + "/p300.csv"))
    if (bci && r.count("task") && r.at("subject") == who[0] && taskBci(r.at("task").toStdString()) == *bci) {
      rows.push_back(r);
      tasks.insert(r.at("task"));
    }
  const QString ch = channel_->currentText();
  for (auto [view, column, unit] :
       {std::tuple{amplitude_, "amplitude_uv", "amplitude (µV)"}, std::tuple{latency_, "latency_ms", "latency (ms)"}}) {
    auto* chart = view->chart();
    chart->removeAllSeries();
    for (auto* a : chart->axes()) chart->removeAxis(a);
    std::map<QString, QLineSeries*> by_session;
    double lo = 1e300, hi = -1e300;
    int max_trial = 1;
    for (const auto& r : rows) {
      if (r.at("channel") != ch) continue;
      const QString key = tasks.size() > 1 ? tr("%1, session %2")
                                                 .arg(QString::fromStdString(taskText(r.at("task").toStdString())),
                                                      r.at("session"))
                                           : tr("session %1").arg(r.at("session"));
      auto*& s = by_session[key];
      if (!s) {
        s = new QLineSeries;
        s->setName(key);
        s->setPointsVisible(true);
      }
      const double v = r.at(column).toDouble();
      const int t = r.at("trial").toInt();
      s->append(t, v);
      lo = std::min(lo, v);
      hi = std::max(hi, v);
      max_trial = std::max(max_trial, t);
    }
    auto* x = new QValueAxis;
    x->setTitleText(tr("trial (run)"));
    x->setRange(0, max_trial + 1);
    x->setTickCount(max_trial + 2);
    x->setLabelFormat("%d");
    auto* y = new QValueAxis;
    y->setTitleText(unit);
    if (lo <= hi) y->setRange(lo - 0.1 * (hi - lo + 1), hi + 0.1 * (hi - lo + 1));
    chart->addAxis(x, Qt::AlignBottom);
    chart->addAxis(y, Qt::AlignLeft);
    for (auto& [k, s] : by_session) {
      chart->addSeries(s);
      s->attachAxis(x);
      s->attachAxis(y);
    }
    chart->setTitle(QString("%1, %2 at %3")
                        .arg(column == std::string("amplitude_uv") ? tr("Figure 15: P300 amplitude")
                                                                   : tr("Figure 16: P300 latency"),
                             rows.empty() ? tr("no uncued runs") : use_->currentText(), ch.isEmpty() ? "-" : ch));
  }
}

}  // namespace sabci::ui
