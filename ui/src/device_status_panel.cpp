#include "sabci/ui/device_status_panel.hpp"

#include <QGridLayout>
#include <QLabel>
#include <QPainter>
#include <QPixmap>

namespace sabci::ui {
namespace {

QPixmap light(DeviceState s) {
  const QColor c = s == DeviceState::kOk        ? QColor(46, 160, 67)
                   : s == DeviceState::kWarning ? QColor(230, 160, 0)
                   : s == DeviceState::kError   ? QColor(210, 40, 40)
                                                : QColor(150, 150, 150);
  QPixmap pm(16, 16);
  pm.fill(Qt::transparent);
  QPainter p(&pm);
  p.setRenderHint(QPainter::Antialiasing);
  p.setBrush(c);
  p.setPen(c.darker(140));
  p.drawEllipse(QRectF(1.5, 1.5, 13, 13));
  return pm;
}

}  // namespace

DeviceStatusPanel::DeviceStatusPanel(QWidget* parent) : QGroupBox(tr("Devices"), parent), grid_(new QGridLayout(this)) {
  grid_->setColumnStretch(2, 1);
}

void DeviceStatusPanel::setDevice(const QString& device, const QString& spec, DeviceState state,
                                  const QString& detail) {
  auto it = rows_.find(device);
  if (it == rows_.end()) {
    // Two lines a device, so that nothing is cut in a narrow column: the light, the name and the
    // device (a long path is clipped, with all of it in the tooltip); then what it says, wrapped.
    const int r = grid_->rowCount();
    Row row{new QLabel(this), new QLabel(this), new QLabel(this), state};
    auto* name = new QLabel("<b>" + device.toHtmlEscaped() + "</b>", this);
    row.spec->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
    row.spec->setMinimumWidth(40);
    row.detail->setWordWrap(true);
    row.detail->setTextInteractionFlags(Qt::TextSelectableByMouse);
    grid_->addWidget(row.light, r, 0);
    grid_->addWidget(name, r, 1);
    grid_->addWidget(row.spec, r, 2);
    grid_->addWidget(row.detail, r + 1, 1, 1, 2);
    it = rows_.insert(device, row);
  }
  it->state = state;
  it->light->setPixmap(light(state));
  it->spec->setText("<code>" + spec.toHtmlEscaped() + "</code>");
  it->spec->setToolTip(spec);
  it->detail->setText(detail);
  it->detail->setToolTip(detail);
  it->light->setToolTip(detail);
}

DeviceState DeviceStatusPanel::state(const QString& device) const {
  return rows_.contains(device) ? rows_[device].state : DeviceState::kIdle;
}

QString DeviceStatusPanel::detail(const QString& device) const {
  return rows_.contains(device) ? rows_[device].detail->text() : QString();
}

}  // namespace sabci::ui
