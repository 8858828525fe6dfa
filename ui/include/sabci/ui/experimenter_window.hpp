#pragma once
// The experimenter's main window: session set-up, device status and the session log.
#include <QMainWindow>
#include <memory>
#include <optional>

#include "sabci/rig/rig.hpp"

namespace sabci::ui {

class DeviceStatusPanel;
class LogView;
class SessionSetupForm;

class ExperimenterWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit ExperimenterWindow(QWidget* parent = nullptr);
  // Loads a rig; on a bad file the error is shown (log, device panel, dialog unless
  // `quiet`), and the rig in use, if any, stays as it was. Returns whether it loaded.
  bool loadRig(const QString& path, bool quiet = false);
  const std::optional<rig::Rig>& rig() const { return rig_; }
  QString lastError() const { return last_error_; }
  SessionSetupForm* setupForm() const { return setup_; }
  DeviceStatusPanel* devices() const { return devices_; }

 private:
  void showDevices();
  SessionSetupForm* setup_;
  DeviceStatusPanel* devices_;
  LogView* log_;
  std::optional<rig::Rig> rig_;
  QString last_error_;
};

}  // namespace sabci::ui
