#pragma once
// Colour calibration (paper section 2.3's segmentation by colour): on a camera frame, choose a
// colour, click pixels of it; its HSV thresholds are computed from the samples (core:
// vision::rangeFromSamples) and its mask is previewed; Save writes the thresholds of every
// colour calibrated into the rig file (rig::saveColourThresholds: the rest of the file is kept,
// the old one saved as .bak).
#include <QDialog>
#include <QImage>
#include <map>
#include <opencv2/core.hpp>
#include <vector>

#include "sabci/rig/rig.hpp"

class QComboBox;
class QLabel;

namespace sabci::ui {

class ColourCalibrationDialog : public QDialog {
  Q_OBJECT
 public:
  ColourCalibrationDialog(const QImage& frame, const QString& rig_file, QWidget* parent = nullptr);
  // Frame pixel (x, y), 3 x 3 around it, as a sample of the chosen colour.
  void addSample(int x, int y);
  void chooseColour(const QString& rig_name);  // cyan, orange, magenta, yellow, disk, red, green
  std::map<std::string, rig::HsvThreshold> thresholds() const { return computed_; }
  int samples(const QString& rig_name) const;
  QString message() const;
  bool save();  // false with message() on error; the rig file is then unchanged

 protected:
  bool eventFilter(QObject* o, QEvent* e) override;

 private:
  void recompute();
  QImage frame_;
  cv::Mat bgr_;
  QString rig_file_;
  QComboBox* colour_;
  QLabel *image_, *mask_, *range_, *message_;
  std::map<std::string, std::vector<cv::Vec3b>> samples_;
  std::map<std::string, rig::HsvThreshold> computed_;
};

}  // namespace sabci::ui
