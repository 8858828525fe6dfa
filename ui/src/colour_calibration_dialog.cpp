#include "sabci/ui/colour_calibration_dialog.hpp"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QGridLayout>
#include <QLabel>
#include <QMouseEvent>
#include <QPushButton>
#include <opencv2/imgproc.hpp>

#include "sabci/common/load_error.hpp"
#include "sabci/vision/colour_thresholds.hpp"

namespace sabci::ui {

ColourCalibrationDialog::ColourCalibrationDialog(const QImage& frame, const QString& rig_file, QWidget* parent)
    : QDialog(parent),
      frame_(frame.convertToFormat(QImage::Format_RGB888)),
      rig_file_(rig_file),
      colour_(new QComboBox),
      image_(new QLabel),
      mask_(new QLabel),
      range_(new QLabel),
      message_(new QLabel) {
  setWindowTitle(tr("Colour calibration"));
  cv::Mat rgb(frame_.height(), frame_.width(), CV_8UC3, const_cast<uchar*>(frame_.constBits()),
              static_cast<std::size_t>(frame_.bytesPerLine()));
  cv::cvtColor(rgb, bgr_, cv::COLOR_RGB2BGR);
  colour_->addItems({"cyan", "orange", "magenta", "yellow", "disk", "red", "green"});
  image_->setPixmap(QPixmap::fromImage(frame_));
  image_->setCursor(Qt::CrossCursor);
  image_->installEventFilter(this);
  auto* grid = new QGridLayout(this);
  grid->addWidget(new QLabel(tr("Colour:")), 0, 0);
  grid->addWidget(colour_, 0, 1);
  auto* clear = new QPushButton(tr("Clear samples"));
  grid->addWidget(clear, 0, 2);
  grid->addWidget(new QLabel(tr("Click pixels of the colour in the frame:")), 1, 0, 1, 2);
  grid->addWidget(new QLabel(tr("Mask of the thresholds:")), 1, 2);
  grid->addWidget(image_, 2, 0, 1, 2);
  grid->addWidget(mask_, 2, 2);
  range_->setWordWrap(true);
  grid->addWidget(range_, 3, 0, 1, 3);
  message_->setWordWrap(true);
  grid->addWidget(message_, 4, 0, 1, 3);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Save | QDialogButtonBox::Close);
  grid->addWidget(buttons, 5, 0, 1, 3);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  connect(buttons->button(QDialogButtonBox::Save), &QPushButton::clicked, this, [this] {
    if (save()) accept();
  });
  connect(colour_, &QComboBox::currentTextChanged, this, [this] { recompute(); });
  connect(clear, &QPushButton::clicked, this, [this] {
    samples_.erase(colour_->currentText().toStdString());
    computed_.erase(colour_->currentText().toStdString());
    recompute();
  });
  recompute();
}

void ColourCalibrationDialog::chooseColour(const QString& name) { colour_->setCurrentText(name); }

int ColourCalibrationDialog::samples(const QString& name) const {
  const auto it = samples_.find(name.toStdString());
  return it == samples_.end() ? 0 : static_cast<int>(it->second.size());
}

QString ColourCalibrationDialog::message() const { return message_->text(); }

void ColourCalibrationDialog::addSample(int x, int y) {
  auto& s = samples_[colour_->currentText().toStdString()];
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const int u = x + dx, v = y + dy;
      if (u >= 0 && v >= 0 && u < bgr_.cols && v < bgr_.rows) s.push_back(bgr_.at<cv::Vec3b>(v, u));
    }
  recompute();
}

bool ColourCalibrationDialog::eventFilter(QObject* o, QEvent* e) {
  if (o == image_ && e->type() == QEvent::MouseButtonPress) {
    const auto* m = static_cast<QMouseEvent*>(e);
    // the pixmap is drawn 1:1, centred in the label
    const QSize pm = frame_.size();
    const int ox = (image_->width() - pm.width()) / 2, oy = (image_->height() - pm.height()) / 2;
    addSample(static_cast<int>(m->position().x()) - ox, static_cast<int>(m->position().y()) - oy);
    return true;
  }
  return QDialog::eventFilter(o, e);
}

void ColourCalibrationDialog::recompute() {
  const std::string name = colour_->currentText().toStdString();
  const auto it = samples_.find(name);
  cv::Mat hsv;
  cv::cvtColor(bgr_, hsv, cv::COLOR_BGR2HSV);
  if (it == samples_.end() || it->second.empty()) {
    range_->setText(tr("%1: no samples yet").arg(QString::fromStdString(name)));
    mask_->setPixmap(QPixmap());
    mask_->setText(tr("(no mask)"));
    mask_->setMinimumSize(frame_.size() / 2);
    return;
  }
  const vision::HsvRange r = vision::rangeFromSamples(it->second);
  computed_[name] = rig::HsvThreshold{r.h_lo, r.h_hi, r.s_min, r.v_min};
  range_->setText(tr("%1: %2 samples -> H %3..%4%5, S >= %6, V >= %7")
                      .arg(QString::fromStdString(name))
                      .arg(it->second.size())
                      .arg(r.h_lo)
                      .arg(r.h_hi)
                      .arg(r.wraps() ? tr(" (wraps through red)") : QString())
                      .arg(r.s_min)
                      .arg(r.v_min));
  const cv::Mat m = vision::colourMask(hsv, r);
  QImage mask(m.data, m.cols, m.rows, static_cast<qsizetype>(m.step), QImage::Format_Grayscale8);
  mask_->setPixmap(QPixmap::fromImage(mask.scaled(frame_.size() / 2, Qt::KeepAspectRatio)));
}

bool ColourCalibrationDialog::save() {
  if (computed_.empty()) {
    message_->setText(tr("Nothing to save: click pixels of a colour first."));
    return false;
  }
  try {
    std::map<std::string, rig::HsvThreshold> all = rig::loadRig(rig_file_.toStdString()).colour_thresholds;
    for (const auto& [k, v] : computed_) all[k] = v;
    rig::saveColourThresholds(rig_file_.toStdString(), all);
    message_->setText(tr("Saved to %1 (the previous file is %1.bak).").arg(rig_file_));
    return true;
  } catch (const LoadError& e) {
    message_->setText(tr("Not saved: %1").arg(QString::fromStdString(e.what())));
    message_->setStyleSheet("color: #c62828");
    return false;
  }
}

}  // namespace sabci::ui
