#pragma once
// The camera (paper section 2.3): the raw view with the markers' outlines and centroids and the
// items found, and the warped 400 x 400 top view (1 px = 1 mm) with the robot-frame grid and
// the disk and targets labelled; fps, markers found and the homography's residual. The
// colour-calibration dialog opens on the frame shown.
#include <QImage>
#include <QRectF>
#include <QWidget>
#include <vector>

#include "sabci/ui/session_runner.hpp"

class QLabel;
class QPushButton;

namespace sabci::ui {

class CameraImage : public QWidget {
  Q_OBJECT
 public:
  enum class Kind { kRaw, kTop };
  explicit CameraImage(Kind k, QWidget* parent = nullptr);
  void setSnapshot(const CameraSnapshot& s) {
    snap_ = s;
    update();
  }
  const CameraSnapshot& snapshot() const { return snap_; }
  // Positions in mm beside the items and on the grid (the experimenter's); off for the participant.
  void setCoordinates(bool on) {
    coordinates_ = on;
    update();
  }
  // The last paint's labels and the image's place in the widget (labels stay inside it).
  const std::vector<QRectF>& labelRects() const { return labels_; }
  const std::vector<QString>& labelTexts() const { return texts_; }
  QRectF imageRect() const { return image_rect_; }

 protected:
  void paintEvent(QPaintEvent*) override;

 private:
  Kind kind_;
  CameraSnapshot snap_;
  bool coordinates_ = true;
  std::vector<QRectF> labels_;
  std::vector<QString> texts_;
  QRectF image_rect_;
};

class CameraView : public QWidget {
  Q_OBJECT
 public:
  explicit CameraView(QWidget* parent = nullptr);
  void showSnapshot(const CameraSnapshot& s);
  const CameraSnapshot& last() const { return last_; }
  QString statusText() const;
  int snapshots() const { return count_; }

 signals:
  void calibrateRequested();

 private:
  CameraImage *raw_, *top_;
  QLabel* status_;
  QPushButton* calibrate_;
  CameraSnapshot last_;
  int count_ = 0;
};

}  // namespace sabci::ui
