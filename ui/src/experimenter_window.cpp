#include "sabci/ui/experimenter_window.hpp"

#include <QApplication>
#include <QFileInfo>
#include <QGroupBox>
#include <QMenuBar>
#include <QMessageBox>
#include <QSplitter>
#include <QStatusBar>
#include <QVBoxLayout>
#include <filesystem>

#include "sabci/common/load_error.hpp"
#include "sabci/common/log.hpp"
#include "sabci/common/paths.hpp"
#include "sabci/kinematics/arm_model.hpp"
#include "sabci/ui/device_status_panel.hpp"
#include "sabci/ui/log_view.hpp"
#include "sabci/ui/session_setup_form.hpp"

namespace sabci::ui {

ExperimenterWindow::ExperimenterWindow(QWidget* parent)
    : QMainWindow(parent), setup_(new SessionSetupForm), devices_(new DeviceStatusPanel), log_(new LogView) {
  setWindowTitle(tr("sabci — experimenter"));
  auto* left = new QWidget;
  auto* col = new QVBoxLayout(left);
  col->addWidget(setup_);
  col->addWidget(devices_);
  col->addStretch(1);
  left->setMinimumWidth(460);
  auto* log_box = new QGroupBox(tr("Log"));
  auto* log_layout = new QVBoxLayout(log_box);
  log_layout->addWidget(log_);
  auto* split = new QSplitter(Qt::Horizontal);
  split->addWidget(left);
  split->addWidget(log_box);
  split->setStretchFactor(0, 0);
  split->setStretchFactor(1, 1);
  setCentralWidget(split);
  resize(1100, 680);

  QMenu* file = menuBar()->addMenu(tr("&File"));
  file->addAction(tr("Open &rig…"), this, [this] { emit setup_->rigChosen(QString()); });
  file->addSeparator();
  file->addAction(tr("&Quit"), QKeySequence::Quit, qApp, &QApplication::quit);
  QMenu* help = menuBar()->addMenu(tr("&Help"));
  help->addAction(tr("&About sabci"), this, [this] {
    QMessageBox::about(this, tr("About sabci"),
                       tr("<b>sabci %1</b><p>Experiment console for a semi-autonomous motor-imagery BCI "
                          "driving a robot arm.</p>")
                           .arg(QString::fromStdString(paths::version())));
  });
  connect(setup_, &SessionSetupForm::rigChosen, this, [this](const QString& path) {
    if (!path.isEmpty()) loadRig(path);
  });
  statusBar()->showMessage(tr("sabci %1").arg(QString::fromStdString(paths::version())));
}

bool ExperimenterWindow::loadRig(const QString& path, bool quiet) {
  try {
    rig::Rig r = rig::loadRig(path.toStdString());
    rig_ = std::move(r);
    last_error_.clear();
    setup_->setRigPath(path);
    log::info("console", "rig '", rig_->name, "' loaded from ", path.toStdString());
    showDevices();
    statusBar()->showMessage(tr("Rig: %1").arg(QString::fromStdString(rig_->name)));
    return true;
  } catch (const LoadError& e) {
    last_error_ = QString::fromStdString(e.what());
    log::error("console", e.what());
    if (!rig_) devices_->setDevice(tr("Rig"), QFileInfo(path).fileName(), DeviceState::kError, last_error_);
    if (!quiet) {
      auto* box = new QMessageBox(QMessageBox::Critical, tr("Rig not loaded"), last_error_, QMessageBox::Ok, this);
      box->setAttribute(Qt::WA_DeleteOnClose);
      box->open();
    }
    return false;
  }
}

void ExperimenterWindow::showDevices() {
  const rig::Rig& r = *rig_;
  devices_->setDevice(tr("Rig"), QFileInfo(QString::fromStdString(r.file.string())).fileName(), DeviceState::kOk,
                      QString::fromStdString(r.name));
  auto describe = [&](const QString& device, const rig::DeviceSpec& d, const QString& sim_text) {
    if (d.isSimulated()) {
      devices_->setDevice(device, QString::fromStdString(d.text), DeviceState::kIdle, sim_text);
      return;
    }
    const bool is_path = d.kind == "file" || d.kind == "dynamixel" || (d.kind == "v4l2" && d.arg.find('/') == 0);
    std::error_code ec;
    if (is_path && !std::filesystem::exists(d.arg, ec)) {
      devices_->setDevice(device, QString::fromStdString(d.text), DeviceState::kError,
                          tr("%1 not found").arg(QString::fromStdString(d.arg)));
    } else {
      devices_->setDevice(device, QString::fromStdString(d.text), DeviceState::kIdle, tr("not connected"));
    }
  };
  describe(tr("EEG"), r.eeg,
           tr("simulated participant '%1', %2 channels").arg(QString::fromStdString(r.sim_profile)).arg(r.montage.size()));
  describe(tr("Robot"), r.robot, tr("simulated AX-18A servo bus, %1 servos").arg(r.servos.size()));
  describe(tr("Camera"), r.camera, tr("simulated table scene"));
  try {
    const auto arm = kinematics::ArmModel::fromUrdfFile(r.urdf);
    const auto& g = arm.cga();
    devices_->setDevice(tr("Arm model"), QString::fromStdString(r.urdf.filename().string()), DeviceState::kOk,
                        tr("%1: upper arm %2 mm, forearm %3 mm, reach %4 mm")
                            .arg(QString::fromStdString(arm.name()))
                            .arg(g.l3_mm, 0, 'f', 0)
                            .arg(g.l4_mm, 0, 'f', 0)
                            .arg(g.l3_mm + g.l4_mm, 0, 'f', 0));
  } catch (const LoadError& e) {
    devices_->setDevice(tr("Arm model"), QString::fromStdString(r.urdf.filename().string()), DeviceState::kError,
                        QString::fromStdString(e.what()));
    log::error("console", e.what());
  }
}

}  // namespace sabci::ui
