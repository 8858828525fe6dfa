#pragma once
// With SABCI_SCREENSHOTS=DIR set, GUI tests save the views they have just driven as DIR/NAME.png
// (how docs/screenshots are made: see HACKING.md). Without it, nothing is written.
#include <QDir>
#include <QWidget>

inline void saveScreenshot(QWidget* w, const QString& name) {
  const QByteArray dir = qgetenv("SABCI_SCREENSHOTS");
  if (dir.isEmpty() || !w) return;
  QDir().mkpath(QString::fromLocal8Bit(dir));
  w->grab().save(QString::fromLocal8Bit(dir) + "/" + name + ".png");
}
