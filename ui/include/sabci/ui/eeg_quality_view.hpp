#pragma once
// Per-channel EEG signal quality as traffic lights (core: eeg::channelQuality over the last
// second of each channel): green good, amber fair, red bad, with RMS and line noise on hover.
#include <QWidget>
#include <vector>

#include "sabci/eeg/signal_quality.hpp"

class QGridLayout;
class QLabel;

namespace sabci::ui {

class EegQualityView : public QWidget {
  Q_OBJECT
 public:
  explicit EegQualityView(QWidget* parent = nullptr);
  void showQuality(const std::vector<std::string>& labels, const std::vector<eeg::ChannelQuality>& q);
  int count(eeg::Quality q) const;
  QString tip(int channel) const;

 private:
  QGridLayout* grid_;
  std::vector<QLabel*> cells_;
  std::vector<eeg::ChannelQuality> q_;
};

}  // namespace sabci::ui
