#pragma once
// Session set-up: participant, session, protocol (over protocols/), run, model, seed, speed,
// data folder, rig.
#include <QGroupBox>
#include <cstdint>

class QCheckBox;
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
  // The file dialog of the form's Open… button (and File > Open rig…): rigChosen() if one is picked.
  void chooseRig();
  QString rigPath() const { return rig_path_; }
  int run() const;            // 0: the next free run
  QString modelPath() const;  // empty: none (training runs)
  // An adaptive model (decode/adaptation.hpp) decides as trained: sabci-cli run --freeze-adaptation
  bool freezeAdaptation() const;
  void setFreezeAdaptation(bool on);
  void setModelPath(const QString& path);
  std::uint64_t seed() const;
  double rate() const;  // 0: as fast as possible (simulated time), 1: real time, > 1 faster
  bool setRate(double rate);  // false (nothing changed) unless one of the choices (0: as fast as possible)
  QString dataRoot() const;
  void setDataRoot(const QString& root);
  void setParticipant(const QString& p);
  void setEditable(bool on);  // off while a run is going
  bool selectProtocol(const QString& name);  // false (nothing changed) for a name not in the list
  // A protocol file from elsewhere (File > Open protocol…), added to the list and chosen.
  void addProtocolFile(const QString& path);
  // What the chosen protocol file holds, or its loading error (file:line: field: problem).
  QString protocolSummary() const;
  bool protocolValid() const { return protocol_ok_; }

 signals:
  void rigChosen(const QString& path);

 private:
  QLineEdit* participant_;
  QSpinBox* session_;
  QSpinBox* run_;
  QSpinBox* seed_;
  QCheckBox* freeze_;
  QComboBox* speed_;
  QLineEdit* model_;
  QLineEdit* root_;
  QString rig_path_;
  QComboBox* protocol_;
  QLabel* rig_;
  QLabel* summary_;
  bool protocol_ok_ = false;
  void showProtocol();
};

}  // namespace sabci::ui
