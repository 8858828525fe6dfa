#pragma once
// Device status at a glance: one row per device with a traffic light, what the rig names and
// what the device says now.
#include <QGroupBox>
#include <QMap>

class QGridLayout;
class QLabel;

namespace sabci::ui {

enum class DeviceState { kIdle, kOk, kWarning, kError };

class DeviceStatusPanel : public QGroupBox {
  Q_OBJECT
 public:
  explicit DeviceStatusPanel(QWidget* parent = nullptr);
  void setDevice(const QString& device, const QString& spec, DeviceState state, const QString& detail);
  DeviceState state(const QString& device) const;
  QString detail(const QString& device) const;

 private:
  struct Row {
    QLabel* light;
    QLabel* spec;
    QLabel* detail;
    DeviceState state;
  };
  QGridLayout* grid_;
  QMap<QString, Row> rows_;
};

}  // namespace sabci::ui
