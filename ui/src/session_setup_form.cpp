#include "sabci/ui/session_setup_form.hpp"

#include "vocabulary_text.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QRegularExpressionValidator>
#include <QSpinBox>
#include <algorithm>
#include <cmath>

#include "sabci/common/load_error.hpp"
#include "sabci/common/paths.hpp"
#include "sabci/protocol/protocol.hpp"

namespace sabci::ui {

SessionSetupForm::SessionSetupForm(QWidget* parent)
    : QGroupBox(tr("Session"), parent),
      participant_(new QLineEdit("01", this)),
      session_(new QSpinBox(this)),
      run_(new QSpinBox(this)),
      seed_(new QSpinBox(this)),
      speed_(new QComboBox(this)),
      model_(new QLineEdit(this)),
      root_(new QLineEdit(this)),
      protocol_(new QComboBox(this)),
      rig_(new QLabel(this)),
      summary_(new QLabel(this)) {
  auto* form = new QFormLayout(this);
  // BIDS labels are alphanumeric (sub-<label>).
  participant_->setValidator(new QRegularExpressionValidator(QRegularExpression("[A-Za-z0-9]+"), this));
  participant_->setToolTip(tr("Participant label, recorded as sub-<label>"));
  session_->setRange(1, 99);
  form->addRow(tr("Participant"), participant_);
  form->addRow(tr("Session"), session_);

  // The paper's protocols in study order first (training, then cued before uncued), then others.
  const QDir dir(QString::fromStdString(paths::protocolsDir().string()));
  const QStringList study{"training", "process-cued", "process-uncued", "goal-cued", "goal-uncued"};
  QFileInfoList files = dir.entryInfoList({"*.yaml"}, QDir::Files, QDir::Name);
  std::stable_sort(files.begin(), files.end(), [&](const QFileInfo& a, const QFileInfo& b) {
    auto rank = [&](const QFileInfo& f) {
      const auto i = study.indexOf(f.completeBaseName());
      return i < 0 ? study.size() : i;
    };
    return rank(a) < rank(b);
  });
  for (const QFileInfo& f : files) protocol_->addItem(f.completeBaseName(), f.absoluteFilePath());
  form->addRow(tr("Protocol"), protocol_);
  summary_->setWordWrap(true);
  form->addRow(QString(), summary_);
  connect(protocol_, &QComboBox::currentIndexChanged, this, [this] { showProtocol(); });
  showProtocol();
  run_->setRange(0, 99);
  run_->setSpecialValueText(tr("next free"));
  form->addRow(tr("Run"), run_);
  auto fileRow = [this](QLineEdit* edit, const QString& title, bool folder) {
    auto* row = new QWidget(this);
    auto* h = new QHBoxLayout(row);
    h->setContentsMargins(0, 0, 0, 0);
    auto* b = new QPushButton(tr("…"), row);
    b->setFixedWidth(32);
    h->addWidget(edit, 1);
    h->addWidget(b);
    connect(b, &QPushButton::clicked, this, [this, edit, title, folder] {
      const QString f = folder ? QFileDialog::getExistingDirectory(this, title, edit->text())
                               : QFileDialog::getOpenFileName(this, title, edit->text(), tr("Model (*.json)"));
      if (!f.isEmpty()) edit->setText(f);
    });
    return row;
  };
  model_->setPlaceholderText(tr("none (training runs)"));
  form->addRow(tr("Model"), fileRow(model_, tr("Model"), false));
  freeze_ = new QCheckBox(tr("Freeze adaptation"), this);
  freeze_->setToolTip(tr("An adaptive model (sabci-cli train --adaptive) decides as it was trained: no bias follows "
                         "the participant during the run (docs/decoding.md)"));
  form->addRow(QString(), freeze_);
  seed_->setRange(0, 1000000);
  seed_->setValue(1);
  seed_->setToolTip(tr("Seeds the run's plan and the simulated devices (with participant, session and run)"));
  form->addRow(tr("Seed"), seed_);
  speed_->addItem(tr("real time"), 1.0);
  speed_->addItem(tr("2 x (rehearsal)"), 2.0);
  speed_->addItem(tr("5 x (rehearsal)"), 5.0);
  speed_->addItem(tr("10 x (rehearsal)"), 10.0);
  speed_->addItem(tr("as fast as possible (simulated time)"), 0.0);
  speed_->setToolTip(tr("Faster than real time only on a fully simulated rig"));
  form->addRow(tr("Speed"), speed_);
  root_->setText(QDir::homePath() + "/sabci-data");
  form->addRow(tr("Data folder"), fileRow(root_, tr("Data folder (BIDS root)"), true));

  auto* rig_row = new QWidget(this);
  auto* h = new QHBoxLayout(rig_row);
  h->setContentsMargins(0, 0, 0, 0);
  rig_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  auto* open = new QPushButton(tr("Open…"), rig_row);
  h->addWidget(rig_, 1);
  h->addWidget(open);
  form->addRow(tr("Rig"), rig_row);
  connect(open, &QPushButton::clicked, this, &SessionSetupForm::chooseRig);
}

void SessionSetupForm::showProtocol() {
  try {
    const protocol::Protocol p = protocol::loadProtocol(protocolPath().toStdString());
    QStringList parts;
    for (const auto& [c, n] : p.classes) parts << QString("%1 %2").arg(nameText(c)).arg(n);
    const std::string bci = p.bci == Bci::kAny ? std::string("training (no BCI)") : std::string(text(p.bci));
    summary_->setText(tr("%1 stimuli (%2), %3 runs per session, %4 s baseline, %5 s stimuli; %6")
                          .arg(p.stimulusCount())
                          .arg(parts.join(", "))
                          .arg(p.runs_per_session)
                          .arg(p.baseline_s)
                          .arg(p.stimulus_s)
                          .arg(QString::fromStdString(bci)));
    summary_->setStyleSheet(QString());
    protocol_ok_ = true;
  } catch (const LoadError& e) {
    summary_->setText(QString::fromStdString(e.what()));
    summary_->setStyleSheet("color: #c62828");
    protocol_ok_ = false;
  }
}

bool SessionSetupForm::selectProtocol(const QString& name) {
  const int i = protocol_->findText(name);
  if (i < 0) return false;
  protocol_->setCurrentIndex(i);
  return true;
}


void SessionSetupForm::chooseRig() {
  const QString f = QFileDialog::getOpenFileName(
      this, tr("Open rig"), QString::fromStdString((paths::resourcesDir() / "rigs").string()), tr("Rig (*.yaml)"));
  if (!f.isEmpty()) emit rigChosen(f);
}

void SessionSetupForm::addProtocolFile(const QString& path) {
  const QFileInfo f(path);
  int i = protocol_->findData(f.absoluteFilePath());
  if (i < 0) {
    protocol_->addItem(f.fileName(), f.absoluteFilePath());
    i = protocol_->count() - 1;
  }
  protocol_->setCurrentIndex(i);
  showProtocol();
}

QString SessionSetupForm::protocolSummary() const { return summary_->text(); }

QString SessionSetupForm::participant() const { return participant_->text(); }
int SessionSetupForm::session() const { return session_->value(); }
QString SessionSetupForm::protocolPath() const { return protocol_->currentData().toString(); }
QStringList SessionSetupForm::protocolNames() const {
  QStringList names;
  for (int i = 0; i < protocol_->count(); ++i) names << protocol_->itemText(i);
  return names;
}
int SessionSetupForm::run() const { return run_->value(); }
QString SessionSetupForm::modelPath() const { return model_->text().trimmed(); }
void SessionSetupForm::setModelPath(const QString& path) { model_->setText(path); }
std::uint64_t SessionSetupForm::seed() const { return static_cast<std::uint64_t>(seed_->value()); }
bool SessionSetupForm::freezeAdaptation() const { return freeze_->isChecked(); }
void SessionSetupForm::setFreezeAdaptation(bool on) { freeze_->setChecked(on); }

double SessionSetupForm::rate() const { return speed_->currentData().toDouble(); }
bool SessionSetupForm::setRate(double rate) {
  for (int i = 0; i < speed_->count(); ++i)
    if (speed_->itemData(i).toDouble() == rate) {
      speed_->setCurrentIndex(i);
      return true;
    }
  return false;
}
QString SessionSetupForm::dataRoot() const { return root_->text().trimmed(); }
void SessionSetupForm::setDataRoot(const QString& root) { root_->setText(root); }
void SessionSetupForm::setParticipant(const QString& p) { participant_->setText(p); }
void SessionSetupForm::setEditable(bool on) {
  for (QWidget* w :
       std::initializer_list<QWidget*>{participant_, session_, protocol_, run_, seed_, speed_, model_, root_})
    w->setEnabled(on);
}

void SessionSetupForm::setRigPath(const QString& path) {
  rig_path_ = path;
  rig_->setText(QFileInfo(path).fileName());
  rig_->setToolTip(path);
}

}  // namespace sabci::ui
