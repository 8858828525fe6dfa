#pragma once
// Session set-up: participant, session, protocol (over protocols/), rig.
#include <QGroupBox>

class QComboBox;
class QLabel;
class QLineEdit;
class QSpinBox;

namespace sabci::ui {

class SessionSetupForm : public QGroupBox {
  Q_OBJECT
 public:
  explicit SessionSetupForm(QWidget* parent = nullptr);
  QString participant() const;
  int session() const;
  QString protocolPath() const;  // absolute path of the chosen protocol file
  QStringList protocolNames() const;
  void setRigPath(const QString& path);
  void selectProtocol(const QString& name);
  // What the chosen protocol file holds, or its loading error (file:line: field: problem).
  QString protocolSummary() const;
  bool protocolValid() const { return protocol_ok_; }

 signals:
  void rigChosen(const QString& path);

 private:
  QLineEdit* participant_;
  QSpinBox* session_;
  QComboBox* protocol_;
  QLabel* rig_;
  QLabel* summary_;
  bool protocol_ok_ = false;
  void showProtocol();
};

}  // namespace sabci::ui
