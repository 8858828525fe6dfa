#include "sabci/ui/session_setup_form.hpp"

#include <QComboBox>
#include <algorithm>
#include <QDir>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QRegularExpressionValidator>
#include <QSpinBox>

#include "sabci/common/load_error.hpp"
#include "sabci/common/paths.hpp"
#include "sabci/protocol/protocol.hpp"

namespace sabci::ui {

SessionSetupForm::SessionSetupForm(QWidget* parent)
    : QGroupBox(tr("Session"), parent),
      participant_(new QLineEdit("01", this)),
      session_(new QSpinBox(this)),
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

  auto* rig_row = new QWidget(this);
  auto* h = new QHBoxLayout(rig_row);
  h->setContentsMargins(0, 0, 0, 0);
  rig_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  auto* open = new QPushButton(tr("Open…"), rig_row);
  h->addWidget(rig_, 1);
  h->addWidget(open);
  form->addRow(tr("Rig"), rig_row);
  connect(open, &QPushButton::clicked, this, [this] {
    const QString f = QFileDialog::getOpenFileName(
        this, tr("Open rig"), QString::fromStdString((paths::resourcesDir() / "rigs").string()), tr("Rig (*.yaml)"));
    if (!f.isEmpty()) emit rigChosen(f);
  });
}

void SessionSetupForm::showProtocol() {
  try {
    const protocol::Protocol p = protocol::loadProtocol(protocolPath().toStdString());
    QStringList parts;
    for (const auto& [c, n] : p.classes) parts << QString("%1 %2").arg(QString::fromStdString(c)).arg(n);
    const char* bci = p.bci == protocol::Bci::kProcessControl ? "process control"
                      : p.bci == protocol::Bci::kGoalSelection ? "goal selection" : "both BCIs";
    summary_->setText(tr("%1 stimuli (%2), %3 runs per session, %4 s baseline, %5 s stimuli; %6")
                          .arg(p.stimulusCount())
                          .arg(parts.join(", "))
                          .arg(p.runs_per_session)
                          .arg(p.baseline_s)
                          .arg(p.stimulus_s)
                          .arg(bci));
    summary_->setStyleSheet(QString());
    protocol_ok_ = true;
  } catch (const LoadError& e) {
    summary_->setText(QString::fromStdString(e.what()));
    summary_->setStyleSheet("color: #c62828");
    protocol_ok_ = false;
  }
}

void SessionSetupForm::selectProtocol(const QString& name) {
  const int i = protocol_->findText(name);
  if (i >= 0) protocol_->setCurrentIndex(i);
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
void SessionSetupForm::setRigPath(const QString& path) {
  rig_->setText(QFileInfo(path).fileName());
  rig_->setToolTip(path);
}

}  // namespace sabci::ui
